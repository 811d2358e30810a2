# SPDX-License-Identifier: Apache-2.0
# Estimators driftlab did not build: plugins (shared libraries, dlopen) and
# programs over the pipe protocol, each behind a CheckedEstimator.
find_package(nlohmann_json 3 REQUIRED)
add_library(driftlab_external STATIC
  yaml_param_reader.cpp
  plugin_library.cpp
  checked_estimator.cpp
  estimator_call_watch.cpp
  child_process.cpp
  pipe_protocol.cpp
  process_estimator.cpp
)
target_link_libraries(driftlab_external PUBLIC driftlab_config ${CMAKE_DL_LIBS} PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(driftlab_external PRIVATE DRIFTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           DRIFTLAB_BUILD_PYTHON_DIR="${PROJECT_BINARY_DIR}/tools/python")
