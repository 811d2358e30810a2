// SPDX-License-Identifier: Apache-2.0
#include "sim/render/osmesa_library.h"

#include <dlfcn.h>

#include <stdexcept>
#include <string>

namespace driftlab {

namespace {

template <typename Function>
void fetch(void* library, const char* name, Function** out) {
  void* symbol = ::dlsym(library, name);
  if (!symbol) throw std::runtime_error(std::string("OSMesa: libOSMesa has no ") + name + "; snapshots need Mesa's libosmesa6");
  *out = reinterpret_cast<Function*>(symbol);
}

OsmesaLibrary load() {
  // The soname Debian's libosmesa6 installs, then the development link.
  void* library = ::dlopen("libOSMesa.so.8", RTLD_NOW | RTLD_LOCAL);
  if (!library) library = ::dlopen("libOSMesa.so", RTLD_NOW | RTLD_LOCAL);
  if (!library) {
    const char* why = ::dlerror();
    throw std::runtime_error(std::string("OSMesa: cannot load libOSMesa.so.8 (") + (why ? why : "not found") +
                             "); snapshots need Mesa's libosmesa6");
  }
  OsmesaLibrary gl{};
  fetch(library, "OSMesaCreateContextExt", &gl.CreateContextExt);
  fetch(library, "OSMesaMakeCurrent", &gl.MakeCurrent);
  fetch(library, "OSMesaDestroyContext", &gl.DestroyContext);
  fetch(library, "glBegin", &gl.Begin);
  fetch(library, "glEnd", &gl.End);
  fetch(library, "glVertex2d", &gl.Vertex2d);
  fetch(library, "glColor4ub", &gl.Color4ub);
  fetch(library, "glLineWidth", &gl.LineWidth);
  fetch(library, "glPointSize", &gl.PointSize);
  fetch(library, "glLineStipple", &gl.LineStipple);
  fetch(library, "glEnable", &gl.Enable);
  fetch(library, "glDisable", &gl.Disable);
  fetch(library, "glBlendFunc", &gl.BlendFunc);
  fetch(library, "glMatrixMode", &gl.MatrixMode);
  fetch(library, "glLoadIdentity", &gl.LoadIdentity);
  fetch(library, "glOrtho", &gl.Ortho);
  fetch(library, "glViewport", &gl.Viewport);
  fetch(library, "glClearColor", &gl.ClearColor);
  fetch(library, "glClear", &gl.Clear);
  fetch(library, "glFinish", &gl.Finish);
  return gl;  // the library stays loaded: its context outlives any one renderer
}

}  // namespace

const OsmesaLibrary& osmesa_library() {
  static const OsmesaLibrary library = load();
  return library;
}

}  // namespace driftlab
