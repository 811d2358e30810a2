# SPDX-License-Identifier: Apache-2.0
find_package(yaml-cpp REQUIRED)
add_library(driftlab_config STATIC
  config_error.cpp
  yaml_reader.cpp
  scenario_overrides.cpp
  model_parameters.cpp
  json_text.cpp
)
target_include_directories(driftlab_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(driftlab_config PUBLIC driftlab_estimators yaml-cpp)
