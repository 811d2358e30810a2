# SPDX-License-Identifier: Apache-2.0
# sim/ is cut along the data flow, one folder and one library per layer, each
# linking only the layers below it (tests/layer_dependencies.py checks the
# includes and the links):
#   config   YAML reading with positions, --set overrides, typed errors, JSON text
#   model    world and robot descriptions, their sensors, the 2-D map (no Bullet)
#   external estimators driftlab did not build: plugins, programs over a pipe
#   estimator_types  each type a config names: its settings reader and factory, and their registry
#   session  the estimation session: setup, estimators, records, scores, hashes, run folder
#   logs     log readers, replay and fit: recorded logs feeding the session
#   physics  the Bullet world, robot body, motors, encoders, sonar ring, controller, script
#   render   off-screen snapshots (OSMesa, PNG, FreeType)
#   run      a simulated run: the scenario, physics feeding the session
#   sweep    many runs on worker processes, their folders, aggregates and gates
# estimator_types, session and logs link neither Bullet nor OSMesa: a replay runs without them.
find_package(PkgConfig REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# The headers nearly every file of sim/ and tools/ parses (Eigen, yaml-cpp,
# JSON, the standard library's), precompiled once for all their layers: they
# were a sixth to a half of each file's compile, twice over in CI. Layers
# that never include yaml-cpp or JSON see their declarations, not their code:
# what a layer may include is still tests/layer_dependencies.py's to say.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/sim_headers.cpp "// the precompiled headers' own unit\n")
add_library(driftlab_sim_headers OBJECT ${CMAKE_CURRENT_BINARY_DIR}/sim_headers.cpp)
target_link_libraries(driftlab_sim_headers PRIVATE driftlab_estimators yaml-cpp nlohmann_json::nlohmann_json)
target_precompile_headers(driftlab_sim_headers PRIVATE
  <Eigen/Core> <Eigen/Dense> <yaml-cpp/yaml.h> <nlohmann/json.hpp>
  <algorithm> <cmath> <cstdint> <filesystem> <fstream> <functional> <map> <memory> <optional> <sstream> <string> <vector>)
function(driftlab_use_sim_headers target)
  target_precompile_headers(${target} REUSE_FROM driftlab_sim_headers)
endfunction()

add_subdirectory(config)
add_subdirectory(model)
add_subdirectory(external)
add_subdirectory(estimator_types)
add_subdirectory(session)
add_subdirectory(logs)
add_subdirectory(physics)
add_subdirectory(render)
add_subdirectory(run)
add_subdirectory(sweep)

foreach(layer config model external estimator_types session logs physics render run sweep)
  driftlab_use_sim_headers(driftlab_${layer})
endforeach()

# Every layer, for the test binaries and the command line.
add_library(driftlab_sim INTERFACE)
target_link_libraries(driftlab_sim INTERFACE driftlab_sweep driftlab_run driftlab_render driftlab_logs)

# What each layer links, all the way down, for the dependency test.
function(driftlab_link_closure target out)
  set(seen "")
  set(queue ${target})
  while(queue)
    list(POP_FRONT queue item)
    if(item IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${item})
    if(TARGET ${item})
      get_target_property(links ${item} LINK_LIBRARIES)
      get_target_property(interface ${item} INTERFACE_LINK_LIBRARIES)
      foreach(link ${links} ${interface})
        if(link AND NOT link MATCHES "NOTFOUND$" AND NOT link MATCHES "^\\$<")
          list(APPEND queue ${link})
        endif()
      endforeach()
    endif()
  endwhile()
  list(REMOVE_ITEM seen ${target})
  set(${out} "${seen}" PARENT_SCOPE)
endfunction()
set(closures "")
foreach(layer config model external estimator_types session logs physics render run sweep)
  driftlab_link_closure(driftlab_${layer} closure)
  string(APPEND closures "driftlab_${layer}: ${closure}\n")
endforeach()
file(WRITE ${PROJECT_BINARY_DIR}/layer_links.txt "${closures}")
