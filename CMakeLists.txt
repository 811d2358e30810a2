# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.16)
project(driftlab VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Determinism: no -ffast-math anywhere; contraction of a*b+c into FMA would
# make results depend on the instruction set the compiler picks.
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off)

# LLVM's linker where the compiler can use it (tools/dev.sh installs lld):
# it links the command line and the 50-odd programs and plugins 3-4 times faster
# than the GNU linker, a minute or two of each `.ci/run`; the code is the same.
if(CMAKE_VERSION VERSION_GREATER_EQUAL 3.18)
  include(CheckLinkerFlag)
  check_linker_flag(CXX "-fuse-ld=lld" DRIFTLAB_LINKER_LLD)
  if(DRIFTLAB_LINKER_LLD)
    add_link_options(-fuse-ld=lld)
  endif()
endif()

option(DRIFTLAB_BUILD_TESTS "Build the GoogleTest suite" ON)
# AddressSanitizer and UndefinedBehaviorSanitizer for everything built here.
# ctest then runs with tests/lsan.supp, which silences the allocations Mesa's
# OSMesa driver keeps for the life of the process.
option(DRIFTLAB_SANITIZE "Build with -fsanitize=address,undefined" OFF)
# The libraries are optimized a little (-O1, as the sanitizers' authors
# advise: Eigen at -O0 runs tens of times slower); tests/ compiles at -O0,
# where -O1 would triple the build of gtest's macros and gain little.
if(DRIFTLAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -O1)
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

# The Python module `driftlab` (tools/python/, pybind11): driftlab's libraries
# linked into a Python extension, so everything is compiled -fPIC, the
# programs too, so that the precompiled headers the libraries and programs
# share stay valid for both (-fno-semantic-interposition: calls within the
# libraries stay direct, as in an executable). Not under the sanitizers: an
# instrumented extension cannot be loaded into Debian's uninstrumented python3.
if(DRIFTLAB_SANITIZE OR DRIFTLAB_FUZZ)
  set(python_default OFF)
else()
  set(python_default ON)
endif()
option(DRIFTLAB_BUILD_PYTHON "Build the Python module (needs pybind11-dev, python3-dev, python3-numpy)" ${python_default})
if(DRIFTLAB_BUILD_PYTHON)
  add_compile_options(-fPIC -fno-semantic-interposition)
endif()

include(GNUInstallDirs)
# Where the Python client module installs, relative to the prefix: Debian's
# python3 imports from lib/python3/dist-packages under /usr with no
# PYTHONPATH; under any other prefix driftlab puts that folder on its
# programs' PYTHONPATH (sim/config/install_layout.h).
set(DRIFTLAB_INSTALL_PYTHONDIR "lib/python3/dist-packages" CACHE STRING
    "Where the Python client module goes, relative to the install prefix")

# Modules in dependency order: estimators (Eigen only) <- sim <- tools.
add_subdirectory(estimators)
add_subdirectory(sim)
add_subdirectory(tools)

# What `cmake --install build --prefix P` installs, in three components, one
# Debian package each (cmake/debian_packages.cmake, `bash tools/dev.sh package`):
#   cli     (driftlab): the command line, its plot script, bash completion and
#           manual page, the bench's helpers, and share/driftlab/ with the
#           robots, worlds, scenarios, examples and Slurm scripts, which names
#           find (`driftlab run office_global`, `world: office`: sim/config/shipped_data.h);
#   sdk     (libdriftlab-dev): the estimators' library and its plugin-facing headers
#           (estimators/CMakeLists.txt), the CMake package (P/lib/cmake/driftlab) whose
#           driftlab::estimators and driftlab::plugin are all a plugin links, and the
#           Gaussian-pose plugin's source to start from;
#   python  (python3-driftlab): the pipe protocol's Python client module.
include(CMakePackageConfigHelpers)
install(TARGETS driftlab EXPORT driftlabTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)
install(TARGETS driftlab_estimators driftlab_plugin EXPORT driftlabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT sdk)
install(FILES tools/driftlab_estimator.py DESTINATION ${DRIFTLAB_INSTALL_PYTHONDIR} COMPONENT python)
install(FILES LICENSE CITATION.cff DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT cli)
install(DIRECTORY robots worlds scenarios examples DESTINATION ${CMAKE_INSTALL_DATADIR}/driftlab USE_SOURCE_PERMISSIONS
        COMPONENT cli)
install(PROGRAMS tools/slurm/submit.sh tools/slurm/local_cluster.sh tools/slurm/sweep.sbatch tools/slurm/merge.sbatch
        DESTINATION ${CMAKE_INSTALL_DATADIR}/driftlab/slurm COMPONENT cli)
# In a folder of driftlab's own, not ldconfig's: a module to dlopen, not a library to link.
install(TARGETS driftlab_gaussian_plugin LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/driftlab/plugins COMPONENT cli)
install(TARGETS driftlab_pipe_null_client RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/driftlab COMPONENT cli)
set(plugin_template ${CMAKE_INSTALL_DATADIR}/doc/libdriftlab-dev/examples/gaussian_plugin)
install(FILES tools/plugins/gaussian_pose_plugin.cpp tools/plugins/gaussian_plugin.yaml DESTINATION ${plugin_template}
        COMPONENT sdk)
install(FILES tools/plugins/CMakeLists.standalone.txt DESTINATION ${plugin_template} RENAME CMakeLists.txt COMPONENT sdk)
install(EXPORT driftlabTargets NAMESPACE driftlab:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/driftlab COMPONENT sdk)
configure_package_config_file(cmake/driftlabConfig.cmake.in ${PROJECT_BINARY_DIR}/driftlabConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/driftlab
                              PATH_VARS DRIFTLAB_INSTALL_PYTHONDIR)
# 0.x: a minor version may change the plugin interface, so only 0.2.* satisfies 0.2.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/driftlabConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/driftlabConfig.cmake ${PROJECT_BINARY_DIR}/driftlabConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/driftlab COMPONENT sdk)
include(cmake/debian_packages.cmake)

if(DRIFTLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
