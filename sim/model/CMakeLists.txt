# SPDX-License-Identifier: Apache-2.0
find_package(urdfdom REQUIRED)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
add_library(driftlab_model STATIC
  world_artifacts.cpp
  world_description.cpp
  world_map.cpp
  png_codec.cpp
  map_image.cpp
  map_server_map.cpp
  robot_description.cpp
)
target_link_libraries(driftlab_model PUBLIC driftlab_config PRIVATE urdfdom::urdfdom_model PkgConfig::TINYXML PkgConfig::PNG)
