# SPDX-License-Identifier: Apache-2.0
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
add_library(driftlab_render STATIC
  text_rasterizer.cpp
  snapshot_renderer.cpp
  run_snapshot.cpp
)
target_link_libraries(driftlab_render PUBLIC driftlab_session PRIVATE PkgConfig::OSMESA PkgConfig::FREETYPE)
