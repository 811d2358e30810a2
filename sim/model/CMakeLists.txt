# SPDX-License-Identifier: Apache-2.0
find_package(urdfdom REQUIRED)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
add_library(driftlab_model STATIC
  world_artifacts.cpp
  world_description.cpp
  world_map.cpp
  robot_description.cpp
)
target_link_libraries(driftlab_model PUBLIC driftlab_config PRIVATE urdfdom::urdfdom_model PkgConfig::TINYXML)
