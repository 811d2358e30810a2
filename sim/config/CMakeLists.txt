# SPDX-License-Identifier: Apache-2.0
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_library(driftlab_config STATIC
  config_error.cpp
  yaml_reader.cpp
  scenario_overrides.cpp
  model_parameters.cpp
  json_text.cpp
  xml_text.cpp
  build_info.cpp
  nearest_name.cpp
  shipped_data.cpp
  install_layout.cpp
  available_cores.cpp
  clock_ns.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/build_revision.cpp
)
# The revision is looked up at every build, not only when CMake configures:
# a result must not name a commit it was not built from.
add_custom_target(driftlab_build_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/build_revision.cpp
          -P ${PROJECT_SOURCE_DIR}/cmake/build_revision.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/build_revision.cpp
  VERBATIM)
add_dependencies(driftlab_config driftlab_build_revision)
target_compile_definitions(driftlab_config PRIVATE DRIFTLAB_VERSION="${PROJECT_VERSION}"
                                                  DRIFTLAB_SOURCE_TREE="${PROJECT_SOURCE_DIR}")  # install_layout: a build's own data
# install_layout: where an installed driftlab finds its files, relative to its prefix.
set_source_files_properties(install_layout.cpp PROPERTIES COMPILE_DEFINITIONS
  "DRIFTLAB_INSTALL_DATADIR=\"${CMAKE_INSTALL_DATADIR}\";DRIFTLAB_INSTALL_LIBDIR=\"${CMAKE_INSTALL_LIBDIR}\";DRIFTLAB_INSTALL_LIBEXECDIR=\"${CMAKE_INSTALL_LIBEXECDIR}\";DRIFTLAB_INSTALL_PYTHONDIR=\"${DRIFTLAB_INSTALL_PYTHONDIR}\"")
target_include_directories(driftlab_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(driftlab_config PUBLIC driftlab_estimators yaml-cpp nlohmann_json::nlohmann_json)
