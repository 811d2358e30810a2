# SPDX-License-Identifier: Apache-2.0
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
add_library(driftlab_render STATIC
  text_rasterizer.cpp
  osmesa_library.cpp
  snapshot_renderer.cpp
  run_snapshot.cpp
)
# OSMesa's headers only: the library is loaded when the first snapshot is drawn (osmesa_library.h).
target_include_directories(driftlab_render PRIVATE ${OSMESA_INCLUDE_DIRS})
target_link_libraries(driftlab_render PUBLIC driftlab_session ${CMAKE_DL_LIBS} PRIVATE PkgConfig::FREETYPE)
