# SPDX-License-Identifier: Apache-2.0
# The Python module `driftlab`: the package's Python (driftlab/) around the
# extension _driftlab, which links the commands' library. Built into
# <build>/tools/python/ beside a copy of driftlab_estimator.py, so that
# PYTHONPATH=<build>/tools/python imports it from the build tree; installed
# (component python, the python3-driftlab package) where Debian's python3
# imports from. Against Debian's python3 (with NumPy) before any other.
find_program(DRIFTLAB_MODULE_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(DRIFTLAB_MODULE_PYTHON AND NOT Python_EXECUTABLE)
  set(Python_EXECUTABLE ${DRIFTLAB_MODULE_PYTHON})
endif()
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 REQUIRED CONFIG)
# For the python3-driftlab package's Depends (cmake/debian_packages.cmake).
set(DRIFTLAB_MODULE_PYTHON_VERSION "${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}" CACHE INTERNAL "")

set(package_dir ${PROJECT_BINARY_DIR}/tools/python/driftlab)
# NO_EXTRAS: no link-time optimization over the whole of driftlab, which
# would cost CI minutes for a module whose time goes into the same libraries.
pybind11_add_module(_driftlab MODULE NO_EXTRAS driftlab_module.cpp python_estimator.cpp)
target_link_libraries(_driftlab PRIVATE driftlab_commands)
driftlab_use_sim_headers(_driftlab)
set_target_properties(_driftlab PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
set(package_files __init__.py _bench.py _errors.py _results.py _driftlab.pyi py.typed)
foreach(file ${package_files})
  configure_file(driftlab/${file} ${package_dir}/${file} COPYONLY)
endforeach()
configure_file(${PROJECT_SOURCE_DIR}/tools/driftlab_estimator.py ${PROJECT_BINARY_DIR}/tools/python/driftlab_estimator.py COPYONLY)
add_dependencies(driftlab _driftlab)

list(TRANSFORM package_files PREPEND driftlab/)
install(FILES ${package_files} DESTINATION ${DRIFTLAB_INSTALL_PYTHONDIR}/driftlab COMPONENT python)
install(TARGETS _driftlab LIBRARY DESTINATION ${DRIFTLAB_INSTALL_PYTHONDIR}/driftlab COMPONENT python)
