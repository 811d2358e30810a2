// SPDX-License-Identifier: Apache-2.0
// OSMesa, the off-screen GL the snapshots are drawn with, loaded on first
// use (dlopen) instead of at the process's start: it brings LLVM with it,
// 0.04 s of every start, which a run or replay that draws nothing (most of
// a sweep's, every score) need not pay. The GL calls the renderer makes,
// fetched once from the library.
#pragma once

#include <GL/gl.h>
#include <GL/osmesa.h>

namespace driftlab {

struct OsmesaLibrary {
  OSMesaContext (*CreateContextExt)(GLenum format, GLint depth_bits, GLint stencil_bits, GLint accum_bits,
                                    OSMesaContext share_list);
  GLboolean (*MakeCurrent)(OSMesaContext context, void* buffer, GLenum type, GLsizei width, GLsizei height);
  void (*DestroyContext)(OSMesaContext context);
  void (*Begin)(GLenum mode);
  void (*End)();
  void (*Vertex2d)(GLdouble x, GLdouble y);
  void (*Color4ub)(GLubyte r, GLubyte g, GLubyte b, GLubyte a);
  void (*LineWidth)(GLfloat width);
  void (*PointSize)(GLfloat size);
  void (*LineStipple)(GLint factor, GLushort pattern);
  void (*Enable)(GLenum capability);
  void (*Disable)(GLenum capability);
  void (*BlendFunc)(GLenum source, GLenum destination);
  void (*MatrixMode)(GLenum mode);
  void (*LoadIdentity)();
  void (*Ortho)(GLdouble left, GLdouble right, GLdouble bottom, GLdouble top, GLdouble near_value, GLdouble far_value);
  void (*Viewport)(GLint x, GLint y, GLsizei width, GLsizei height);
  void (*ClearColor)(GLfloat r, GLfloat g, GLfloat b, GLfloat a);
  void (*Clear)(GLbitfield mask);
  void (*Finish)();
};

// The library, loaded the first time it is asked for (thread-safe), and kept
// for the life of the process. Throws std::runtime_error, naming the library
// and what the loader said, when it or one of its functions is not there.
const OsmesaLibrary& osmesa_library();

}  // namespace driftlab
