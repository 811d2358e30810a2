# SPDX-License-Identifier: Apache-2.0
# An estimator driftlab does not ship, as a plugin built against an installed
# driftlab alone:
#   cmake -S examples/ekf_plugin -B examples/ekf_plugin/build -DCMAKE_PREFIX_PATH=<driftlab prefix>
#   cmake --build examples/ekf_plugin/build
#   driftlab run examples/ekf_plugin/corridor_ekf.yaml
cmake_minimum_required(VERSION 3.16)
project(driftlab_sonar_ekf LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(driftlab 0.2 REQUIRED)

add_library(sonar_ekf MODULE sonar_ekf.cpp)
target_link_libraries(sonar_ekf PRIVATE driftlab::plugin)
# Only the entry point need be seen from outside.
set_target_properties(sonar_ekf PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
