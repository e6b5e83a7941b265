#pragma once
// The OpenGL headers the GUI's own GL calls use (functions resolved through GLVND's libOpenGL,
// which dispatches to whichever context — GLX or EGL — is current).

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>
