# SPDX-License-Identifier: Apache-2.0
# Three Debian packages from the install's components (CMakeLists.txt), built
# by CPack: `bash tools/dev.sh package`, or `cpack -G DEB` in a build folder.
#   driftlab          (cli)    the command line and the data it ships
#   libdriftlab-dev   (sdk)    what a plugin builds against
#   python3-driftlab  (python) the Python module driftlab and the pipe protocol's client module
# Installed under /usr. The version is the project's, as a native package's
# (0.2.0): these are driftlab's own packages, not Debian's. Each package's
# Depends come from its binaries (dpkg-shlibdeps) and the lines below.
set(DRIFTLAB_PACKAGE_MAINTAINER "The driftlab developers <driftlab@packages.invalid>" CACHE STRING
    "The Maintainer field of the Debian packages: who builds them")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME driftlab)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "The driftlab developers")
set(CPACK_PACKAGE_CONTACT "${DRIFTLAB_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR}/packages)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL cli sdk python)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_STRIP_FILES ON)
# xz, as Debian's own packages; the three together are under 2 MB.
set(CPACK_DEBIAN_COMPRESSION_TYPE xz)

set(CPACK_DEBIAN_CLI_PACKAGE_NAME driftlab)
# The snapshots' labels are set in DejaVu Sans (sim/render/text_rasterizer.cpp);
# `driftlab plot` runs Debian's python3 with matplotlib.
# libosmesa6: loaded when a snapshot is drawn (dlopen), so dpkg-shlibdeps does not see it.
set(CPACK_DEBIAN_CLI_PACKAGE_DEPENDS "fonts-dejavu-core, libosmesa6")
set(CPACK_DEBIAN_CLI_PACKAGE_RECOMMENDS "python3, python3-matplotlib, python3-driftlab")
set(CPACK_DEBIAN_CLI_PACKAGE_SUGGESTS "libdriftlab-dev, slurm-client")
set(CPACK_COMPONENT_CLI_DESCRIPTION "test bed that scores differential-drive pose estimators
driftlab simulates a differential-drive robot (Pioneer-class, in URDF) in a
Bullet world whose wheels slip, with noisy integer wheel encoders and a ring
of ray-cast sonars or a laser. It runs pose estimators on what the robot
senses - dead reckoning, the Gaussian pose, the sampled pose and Markov
localization of K. Konolige's notes on robot motion, plugins, or programs of
yours over a pipe - scores every estimate against ground truth, and turns
the scenario's thresholds into an exit code for continuous integration.
It also scores estimates recorded elsewhere, in ROS 1 and ROS 2 bags, MCAP
and TUM files.
.
This package holds the command line, its manual page and bash completion,
and the shipped robots, worlds, scenarios and examples, found by name.")

# The first paragraph of the SDK's and the client's long descriptions.
set(driftlab_in_short "driftlab scores differential-drive pose estimators against a simulated
robot's ground truth and turns the result into an exit code for continuous
integration.
.")

set(CPACK_DEBIAN_SDK_PACKAGE_NAME libdriftlab-dev)
set(CPACK_DEBIAN_SDK_PACKAGE_SECTION libdevel)
# The CMake package names driftlab::driftlab, the command line, so it needs that very build.
set(CPACK_DEBIAN_SDK_PACKAGE_DEPENDS "driftlab (= ${PROJECT_VERSION}), libeigen3-dev (>= 3.3)")
set(CPACK_COMPONENT_SDK_DESCRIPTION "test bed that scores pose estimators - plugin SDK
${driftlab_in_short}
This package holds what an estimator plugin builds against: the estimators'
static library and headers (Eigen only), the CMake package
(find_package(driftlab), driftlab::plugin), and the Gaussian-pose plugin's
source as a starting point.")

set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-driftlab)
set(CPACK_DEBIAN_PYTHON_PACKAGE_SECTION python)
if(DRIFTLAB_BUILD_PYTHON)
  # The extension is built for one Python (cpython-311 in Debian 12): that one, and NumPy.
  set(python_abi ${DRIFTLAB_MODULE_PYTHON_VERSION})
  string(REGEX REPLACE "^3\\." "" python_minor ${python_abi})
  math(EXPR python_next "${python_minor} + 1")
  set(CPACK_DEBIAN_PYTHON_PACKAGE_SHLIBDEPS ON)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS "python3 (>= ${python_abi}), python3 (<< 3.${python_next}), python3-numpy, libosmesa6")
else()
  set(CPACK_DEBIAN_PYTHON_PACKAGE_ARCHITECTURE all)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_SHLIBDEPS OFF)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS "python3:any")
endif()
set(CPACK_COMPONENT_PYTHON_DESCRIPTION "test bed that scores pose estimators - Python module
${driftlab_in_short}
This package holds the Python module driftlab, which loads, runs, sweeps
and replays scenarios in-process, with results as NumPy arrays and
estimators written as Python classes run in the interpreter; and the module
driftlab_estimator, which speaks driftlab's pipe protocol, so that the same
classes run under the command line as programs of their own.")

# Each package's copyright and changelog, as Debian's policy asks.
configure_file(${CMAKE_CURRENT_LIST_DIR}/debian/changelog.in ${PROJECT_BINARY_DIR}/debian/changelog @ONLY)
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/debian/changelog.gz
                   COMMAND gzip -9nc ${PROJECT_BINARY_DIR}/debian/changelog > ${PROJECT_BINARY_DIR}/debian/changelog.gz
                   DEPENDS ${PROJECT_BINARY_DIR}/debian/changelog VERBATIM)
add_custom_target(driftlab_debian_changelog ALL DEPENDS ${PROJECT_BINARY_DIR}/debian/changelog.gz)
foreach(component cli sdk python)
  string(TOUPPER ${component} upper)
  install(FILES ${CMAKE_CURRENT_LIST_DIR}/debian/copyright ${PROJECT_BINARY_DIR}/debian/changelog.gz
          DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/${CPACK_DEBIAN_${upper}_PACKAGE_NAME} COMPONENT ${component})
endforeach()

include(CPack)
