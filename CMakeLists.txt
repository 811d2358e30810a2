cmake_minimum_required(VERSION 3.16)
project(driftlab VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Determinism: no -ffast-math anywhere; contraction of a*b+c into FMA would
# make results depend on the instruction set the compiler picks.
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off)

option(DRIFTLAB_BUILD_TESTS "Build the GoogleTest suite" ON)
# AddressSanitizer and UndefinedBehaviorSanitizer for everything built here.
# ctest then runs with tests/lsan.supp, which silences the allocations Mesa's
# OSMesa driver keeps for the life of the process.
option(DRIFTLAB_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(DRIFTLAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# libFuzzer targets of the loaders (tests/fuzz/): clang instruments everything
# for coverage and checks it with ASan and UBSan; `bash tools/dev.sh fuzz` runs them.
option(DRIFTLAB_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(DRIFTLAB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DRIFTLAB_FUZZ needs clang (CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Modules in dependency order: estimators (Eigen only) <- sim <- tools.
add_subdirectory(estimators)
add_subdirectory(sim)
add_subdirectory(tools)

if(DRIFTLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
