// The OpenGL entry points egompc uses (and Dear ImGui's OpenGL3 backend uses), as function
// pointers resolved at run time from the current context's GetProcAddress: OSMesa, EGL or GLFW.
// Calling gl* symbols linked from one library while another context is current does not work,
// so nothing here links against libGL. Included by our code and force-included when compiling
// imgui_impl_opengl3.cpp with IMGUI_IMPL_OPENGL_LOADER_CUSTOM.
#pragma once

#include <GL/glcorearb.h>  // types, enums and PFNGL*PROC typedefs; no prototypes

extern "C" {
extern PFNGLACTIVETEXTUREPROC egompc_glActiveTexture;
extern PFNGLATTACHSHADERPROC egompc_glAttachShader;
extern PFNGLBINDBUFFERPROC egompc_glBindBuffer;
extern PFNGLBINDSAMPLERPROC egompc_glBindSampler;
extern PFNGLBINDTEXTUREPROC egompc_glBindTexture;
extern PFNGLBINDVERTEXARRAYPROC egompc_glBindVertexArray;
extern PFNGLBLENDEQUATIONPROC egompc_glBlendEquation;
extern PFNGLBLENDEQUATIONSEPARATEPROC egompc_glBlendEquationSeparate;
extern PFNGLBLENDFUNCPROC egompc_glBlendFunc;
extern PFNGLBLENDFUNCSEPARATEPROC egompc_glBlendFuncSeparate;
extern PFNGLBUFFERDATAPROC egompc_glBufferData;
extern PFNGLBUFFERSUBDATAPROC egompc_glBufferSubData;
extern PFNGLCLIPCONTROLPROC egompc_glClipControl;
extern PFNGLCOMPILESHADERPROC egompc_glCompileShader;
extern PFNGLCREATEPROGRAMPROC egompc_glCreateProgram;
extern PFNGLCREATESHADERPROC egompc_glCreateShader;
extern PFNGLDELETEBUFFERSPROC egompc_glDeleteBuffers;
extern PFNGLDELETEPROGRAMPROC egompc_glDeleteProgram;
extern PFNGLDELETESHADERPROC egompc_glDeleteShader;
extern PFNGLDELETETEXTURESPROC egompc_glDeleteTextures;
extern PFNGLDELETEVERTEXARRAYSPROC egompc_glDeleteVertexArrays;
extern PFNGLDETACHSHADERPROC egompc_glDetachShader;
extern PFNGLDISABLEPROC egompc_glDisable;
extern PFNGLDRAWELEMENTSPROC egompc_glDrawElements;
extern PFNGLDRAWELEMENTSBASEVERTEXPROC egompc_glDrawElementsBaseVertex;
extern PFNGLENABLEPROC egompc_glEnable;
extern PFNGLENABLEVERTEXATTRIBARRAYPROC egompc_glEnableVertexAttribArray;
extern PFNGLGENBUFFERSPROC egompc_glGenBuffers;
extern PFNGLGENTEXTURESPROC egompc_glGenTextures;
extern PFNGLGENVERTEXARRAYSPROC egompc_glGenVertexArrays;
extern PFNGLGETATTRIBLOCATIONPROC egompc_glGetAttribLocation;
extern PFNGLGETINTEGERVPROC egompc_glGetIntegerv;
extern PFNGLGETPROGRAMINFOLOGPROC egompc_glGetProgramInfoLog;
extern PFNGLGETPROGRAMIVPROC egompc_glGetProgramiv;
extern PFNGLGETSHADERINFOLOGPROC egompc_glGetShaderInfoLog;
extern PFNGLGETSHADERIVPROC egompc_glGetShaderiv;
extern PFNGLGETSTRINGPROC egompc_glGetString;
extern PFNGLGETSTRINGIPROC egompc_glGetStringi;
extern PFNGLGETUNIFORMLOCATIONPROC egompc_glGetUniformLocation;
extern PFNGLISENABLEDPROC egompc_glIsEnabled;
extern PFNGLLINKPROGRAMPROC egompc_glLinkProgram;
extern PFNGLPIXELSTOREIPROC egompc_glPixelStorei;
extern PFNGLPOLYGONMODEPROC egompc_glPolygonMode;
extern PFNGLSCISSORPROC egompc_glScissor;
extern PFNGLSHADERSOURCEPROC egompc_glShaderSource;
extern PFNGLTEXIMAGE2DPROC egompc_glTexImage2D;
extern PFNGLTEXPARAMETERIPROC egompc_glTexParameteri;
extern PFNGLUNIFORM1IPROC egompc_glUniform1i;
extern PFNGLUNIFORMMATRIX4FVPROC egompc_glUniformMatrix4fv;
extern PFNGLUSEPROGRAMPROC egompc_glUseProgram;
extern PFNGLVERTEXATTRIBPOINTERPROC egompc_glVertexAttribPointer;
extern PFNGLVIEWPORTPROC egompc_glViewport;
extern PFNGLCLEARPROC egompc_glClear;
extern PFNGLCLEARCOLORPROC egompc_glClearColor;
extern PFNGLREADPIXELSPROC egompc_glReadPixels;
extern PFNGLFINISHPROC egompc_glFinish;
extern PFNGLGETERRORPROC egompc_glGetError;
extern PFNGLGENFRAMEBUFFERSPROC egompc_glGenFramebuffers;
extern PFNGLBINDFRAMEBUFFERPROC egompc_glBindFramebuffer;
extern PFNGLDELETEFRAMEBUFFERSPROC egompc_glDeleteFramebuffers;
extern PFNGLGENRENDERBUFFERSPROC egompc_glGenRenderbuffers;
extern PFNGLBINDRENDERBUFFERPROC egompc_glBindRenderbuffer;
extern PFNGLDELETERENDERBUFFERSPROC egompc_glDeleteRenderbuffers;
extern PFNGLRENDERBUFFERSTORAGEPROC egompc_glRenderbufferStorage;
extern PFNGLFRAMEBUFFERRENDERBUFFERPROC egompc_glFramebufferRenderbuffer;
extern PFNGLCHECKFRAMEBUFFERSTATUSPROC egompc_glCheckFramebufferStatus;
extern PFNGLREADBUFFERPROC egompc_glReadBuffer;
}

#define glActiveTexture egompc_glActiveTexture
#define glAttachShader egompc_glAttachShader
#define glBindBuffer egompc_glBindBuffer
#define glBindSampler egompc_glBindSampler
#define glBindTexture egompc_glBindTexture
#define glBindVertexArray egompc_glBindVertexArray
#define glBlendEquation egompc_glBlendEquation
#define glBlendEquationSeparate egompc_glBlendEquationSeparate
#define glBlendFunc egompc_glBlendFunc
#define glBlendFuncSeparate egompc_glBlendFuncSeparate
#define glBufferData egompc_glBufferData
#define glBufferSubData egompc_glBufferSubData
#define glClipControl egompc_glClipControl
#define glCompileShader egompc_glCompileShader
#define glCreateProgram egompc_glCreateProgram
#define glCreateShader egompc_glCreateShader
#define glDeleteBuffers egompc_glDeleteBuffers
#define glDeleteProgram egompc_glDeleteProgram
#define glDeleteShader egompc_glDeleteShader
#define glDeleteTextures egompc_glDeleteTextures
#define glDeleteVertexArrays egompc_glDeleteVertexArrays
#define glDetachShader egompc_glDetachShader
#define glDisable egompc_glDisable
#define glDrawElements egompc_glDrawElements
#define glDrawElementsBaseVertex egompc_glDrawElementsBaseVertex
#define glEnable egompc_glEnable
#define glEnableVertexAttribArray egompc_glEnableVertexAttribArray
#define glGenBuffers egompc_glGenBuffers
#define glGenTextures egompc_glGenTextures
#define glGenVertexArrays egompc_glGenVertexArrays
#define glGetAttribLocation egompc_glGetAttribLocation
#define glGetIntegerv egompc_glGetIntegerv
#define glGetProgramInfoLog egompc_glGetProgramInfoLog
#define glGetProgramiv egompc_glGetProgramiv
#define glGetShaderInfoLog egompc_glGetShaderInfoLog
#define glGetShaderiv egompc_glGetShaderiv
#define glGetString egompc_glGetString
#define glGetStringi egompc_glGetStringi
#define glGetUniformLocation egompc_glGetUniformLocation
#define glIsEnabled egompc_glIsEnabled
#define glLinkProgram egompc_glLinkProgram
#define glPixelStorei egompc_glPixelStorei
#define glPolygonMode egompc_glPolygonMode
#define glScissor egompc_glScissor
#define glShaderSource egompc_glShaderSource
#define glTexImage2D egompc_glTexImage2D
#define glTexParameteri egompc_glTexParameteri
#define glUniform1i egompc_glUniform1i
#define glUniformMatrix4fv egompc_glUniformMatrix4fv
#define glUseProgram egompc_glUseProgram
#define glVertexAttribPointer egompc_glVertexAttribPointer
#define glViewport egompc_glViewport
#define glClear egompc_glClear
#define glClearColor egompc_glClearColor
#define glReadPixels egompc_glReadPixels
#define glFinish egompc_glFinish
#define glGetError egompc_glGetError
#define glGenFramebuffers egompc_glGenFramebuffers
#define glBindFramebuffer egompc_glBindFramebuffer
#define glDeleteFramebuffers egompc_glDeleteFramebuffers
#define glGenRenderbuffers egompc_glGenRenderbuffers
#define glBindRenderbuffer egompc_glBindRenderbuffer
#define glDeleteRenderbuffers egompc_glDeleteRenderbuffers
#define glRenderbufferStorage egompc_glRenderbufferStorage
#define glFramebufferRenderbuffer egompc_glFramebufferRenderbuffer
#define glCheckFramebufferStatus egompc_glCheckFramebufferStatus
#define glReadBuffer egompc_glReadBuffer

namespace egompc::render {

using GlProcLoader = void* (*)(const char* name);

// Resolves every entry point through `loader`. Returns "" on success, else the names of the
// required functions that could not be found.
const char* load_gl_functions(GlProcLoader loader);

// Whether the context of the last load_gl_functions offers GL_MESA_pack_invert (glReadPixels
// returning the top row first; every Mesa driver has it, llvmpipe included).
bool gl_has_pack_invert();
inline constexpr GLenum kGlPackInvertMesa = 0x8758;  // GL_PACK_INVERT_MESA; not in glcorearb.h

}  // namespace egompc::render
