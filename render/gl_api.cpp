#include "render/gl_api.hpp"
#include "render/gl_context.hpp"

#include <cstring>
#include <string>

extern "C" {
PFNGLACTIVETEXTUREPROC egompc_glActiveTexture = nullptr;
PFNGLATTACHSHADERPROC egompc_glAttachShader = nullptr;
PFNGLBINDBUFFERPROC egompc_glBindBuffer = nullptr;
PFNGLBINDSAMPLERPROC egompc_glBindSampler = nullptr;
PFNGLBINDTEXTUREPROC egompc_glBindTexture = nullptr;
PFNGLBINDVERTEXARRAYPROC egompc_glBindVertexArray = nullptr;
PFNGLBLENDEQUATIONPROC egompc_glBlendEquation = nullptr;
PFNGLBLENDEQUATIONSEPARATEPROC egompc_glBlendEquationSeparate = nullptr;
PFNGLBLENDFUNCPROC egompc_glBlendFunc = nullptr;
PFNGLBLENDFUNCSEPARATEPROC egompc_glBlendFuncSeparate = nullptr;
PFNGLBUFFERDATAPROC egompc_glBufferData = nullptr;
PFNGLBUFFERSUBDATAPROC egompc_glBufferSubData = nullptr;
PFNGLCLIPCONTROLPROC egompc_glClipControl = nullptr;
PFNGLCOMPILESHADERPROC egompc_glCompileShader = nullptr;
PFNGLCREATEPROGRAMPROC egompc_glCreateProgram = nullptr;
PFNGLCREATESHADERPROC egompc_glCreateShader = nullptr;
PFNGLDELETEBUFFERSPROC egompc_glDeleteBuffers = nullptr;
PFNGLDELETEPROGRAMPROC egompc_glDeleteProgram = nullptr;
PFNGLDELETESHADERPROC egompc_glDeleteShader = nullptr;
PFNGLDELETETEXTURESPROC egompc_glDeleteTextures = nullptr;
PFNGLDELETEVERTEXARRAYSPROC egompc_glDeleteVertexArrays = nullptr;
PFNGLDETACHSHADERPROC egompc_glDetachShader = nullptr;
PFNGLDISABLEPROC egompc_glDisable = nullptr;
PFNGLDRAWELEMENTSPROC egompc_glDrawElements = nullptr;
PFNGLDRAWELEMENTSBASEVERTEXPROC egompc_glDrawElementsBaseVertex = nullptr;
PFNGLENABLEPROC egompc_glEnable = nullptr;
PFNGLENABLEVERTEXATTRIBARRAYPROC egompc_glEnableVertexAttribArray = nullptr;
PFNGLGENBUFFERSPROC egompc_glGenBuffers = nullptr;
PFNGLGENTEXTURESPROC egompc_glGenTextures = nullptr;
PFNGLGENVERTEXARRAYSPROC egompc_glGenVertexArrays = nullptr;
PFNGLGETATTRIBLOCATIONPROC egompc_glGetAttribLocation = nullptr;
PFNGLGETINTEGERVPROC egompc_glGetIntegerv = nullptr;
PFNGLGETPROGRAMINFOLOGPROC egompc_glGetProgramInfoLog = nullptr;
PFNGLGETPROGRAMIVPROC egompc_glGetProgramiv = nullptr;
PFNGLGETSHADERINFOLOGPROC egompc_glGetShaderInfoLog = nullptr;
PFNGLGETSHADERIVPROC egompc_glGetShaderiv = nullptr;
PFNGLGETSTRINGPROC egompc_glGetString = nullptr;
PFNGLGETSTRINGIPROC egompc_glGetStringi = nullptr;
PFNGLGETUNIFORMLOCATIONPROC egompc_glGetUniformLocation = nullptr;
PFNGLISENABLEDPROC egompc_glIsEnabled = nullptr;
PFNGLLINKPROGRAMPROC egompc_glLinkProgram = nullptr;
PFNGLPIXELSTOREIPROC egompc_glPixelStorei = nullptr;
PFNGLPOLYGONMODEPROC egompc_glPolygonMode = nullptr;
PFNGLSCISSORPROC egompc_glScissor = nullptr;
PFNGLSHADERSOURCEPROC egompc_glShaderSource = nullptr;
PFNGLTEXIMAGE2DPROC egompc_glTexImage2D = nullptr;
PFNGLTEXPARAMETERIPROC egompc_glTexParameteri = nullptr;
PFNGLUNIFORM1IPROC egompc_glUniform1i = nullptr;
PFNGLUNIFORMMATRIX4FVPROC egompc_glUniformMatrix4fv = nullptr;
PFNGLUSEPROGRAMPROC egompc_glUseProgram = nullptr;
PFNGLVERTEXATTRIBPOINTERPROC egompc_glVertexAttribPointer = nullptr;
PFNGLVIEWPORTPROC egompc_glViewport = nullptr;
PFNGLCLEARPROC egompc_glClear = nullptr;
PFNGLCLEARCOLORPROC egompc_glClearColor = nullptr;
PFNGLREADPIXELSPROC egompc_glReadPixels = nullptr;
PFNGLFINISHPROC egompc_glFinish = nullptr;
PFNGLGETERRORPROC egompc_glGetError = nullptr;
PFNGLGENFRAMEBUFFERSPROC egompc_glGenFramebuffers = nullptr;
PFNGLBINDFRAMEBUFFERPROC egompc_glBindFramebuffer = nullptr;
PFNGLDELETEFRAMEBUFFERSPROC egompc_glDeleteFramebuffers = nullptr;
PFNGLGENRENDERBUFFERSPROC egompc_glGenRenderbuffers = nullptr;
PFNGLBINDRENDERBUFFERPROC egompc_glBindRenderbuffer = nullptr;
PFNGLDELETERENDERBUFFERSPROC egompc_glDeleteRenderbuffers = nullptr;
PFNGLRENDERBUFFERSTORAGEPROC egompc_glRenderbufferStorage = nullptr;
PFNGLFRAMEBUFFERRENDERBUFFERPROC egompc_glFramebufferRenderbuffer = nullptr;
PFNGLCHECKFRAMEBUFFERSTATUSPROC egompc_glCheckFramebufferStatus = nullptr;
PFNGLREADBUFFERPROC egompc_glReadBuffer = nullptr;
}

namespace egompc::render {

namespace {
bool pack_invert = false;

bool current_context_has_extension(const char* name) {
  if (!egompc_glGetStringi || !egompc_glGetIntegerv) return false;
  GLint n = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &n);
  for (GLint i = 0; i < n; ++i) {
    const auto* e = reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(i)));
    if (e && std::strcmp(e, name) == 0) return true;
  }
  return false;
}
}  // namespace

bool gl_has_pack_invert() { return pack_invert; }

std::string GlContext::renderer() const {
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return s ? s : "unknown";
}

const char* load_gl_functions(GlProcLoader loader) {
  static std::string missing;
  missing.clear();
  auto get = [&](const char* name, bool required) {
    void* p = loader(name);
    if (!p && required) missing += (missing.empty() ? "" : ", ") + std::string(name);
    return p;
  };
  egompc_glActiveTexture = reinterpret_cast<PFNGLACTIVETEXTUREPROC>(get("glActiveTexture", true));
  egompc_glAttachShader = reinterpret_cast<PFNGLATTACHSHADERPROC>(get("glAttachShader", true));
  egompc_glBindBuffer = reinterpret_cast<PFNGLBINDBUFFERPROC>(get("glBindBuffer", true));
  egompc_glBindSampler = reinterpret_cast<PFNGLBINDSAMPLERPROC>(get("glBindSampler", false));
  egompc_glBindTexture = reinterpret_cast<PFNGLBINDTEXTUREPROC>(get("glBindTexture", true));
  egompc_glBindVertexArray = reinterpret_cast<PFNGLBINDVERTEXARRAYPROC>(get("glBindVertexArray", true));
  egompc_glBlendEquation = reinterpret_cast<PFNGLBLENDEQUATIONPROC>(get("glBlendEquation", true));
  egompc_glBlendEquationSeparate = reinterpret_cast<PFNGLBLENDEQUATIONSEPARATEPROC>(get("glBlendEquationSeparate", true));
  egompc_glBlendFunc = reinterpret_cast<PFNGLBLENDFUNCPROC>(get("glBlendFunc", true));
  egompc_glBlendFuncSeparate = reinterpret_cast<PFNGLBLENDFUNCSEPARATEPROC>(get("glBlendFuncSeparate", true));
  egompc_glBufferData = reinterpret_cast<PFNGLBUFFERDATAPROC>(get("glBufferData", true));
  egompc_glBufferSubData = reinterpret_cast<PFNGLBUFFERSUBDATAPROC>(get("glBufferSubData", true));
  egompc_glClipControl = reinterpret_cast<PFNGLCLIPCONTROLPROC>(get("glClipControl", false));
  egompc_glCompileShader = reinterpret_cast<PFNGLCOMPILESHADERPROC>(get("glCompileShader", true));
  egompc_glCreateProgram = reinterpret_cast<PFNGLCREATEPROGRAMPROC>(get("glCreateProgram", true));
  egompc_glCreateShader = reinterpret_cast<PFNGLCREATESHADERPROC>(get("glCreateShader", true));
  egompc_glDeleteBuffers = reinterpret_cast<PFNGLDELETEBUFFERSPROC>(get("glDeleteBuffers", true));
  egompc_glDeleteProgram = reinterpret_cast<PFNGLDELETEPROGRAMPROC>(get("glDeleteProgram", true));
  egompc_glDeleteShader = reinterpret_cast<PFNGLDELETESHADERPROC>(get("glDeleteShader", true));
  egompc_glDeleteTextures = reinterpret_cast<PFNGLDELETETEXTURESPROC>(get("glDeleteTextures", true));
  egompc_glDeleteVertexArrays = reinterpret_cast<PFNGLDELETEVERTEXARRAYSPROC>(get("glDeleteVertexArrays", true));
  egompc_glDetachShader = reinterpret_cast<PFNGLDETACHSHADERPROC>(get("glDetachShader", true));
  egompc_glDisable = reinterpret_cast<PFNGLDISABLEPROC>(get("glDisable", true));
  egompc_glDrawElements = reinterpret_cast<PFNGLDRAWELEMENTSPROC>(get("glDrawElements", true));
  egompc_glDrawElementsBaseVertex = reinterpret_cast<PFNGLDRAWELEMENTSBASEVERTEXPROC>(get("glDrawElementsBaseVertex", false));
  egompc_glEnable = reinterpret_cast<PFNGLENABLEPROC>(get("glEnable", true));
  egompc_glEnableVertexAttribArray = reinterpret_cast<PFNGLENABLEVERTEXATTRIBARRAYPROC>(get("glEnableVertexAttribArray", true));
  egompc_glGenBuffers = reinterpret_cast<PFNGLGENBUFFERSPROC>(get("glGenBuffers", true));
  egompc_glGenTextures = reinterpret_cast<PFNGLGENTEXTURESPROC>(get("glGenTextures", true));
  egompc_glGenVertexArrays = reinterpret_cast<PFNGLGENVERTEXARRAYSPROC>(get("glGenVertexArrays", true));
  egompc_glGetAttribLocation = reinterpret_cast<PFNGLGETATTRIBLOCATIONPROC>(get("glGetAttribLocation", true));
  egompc_glGetIntegerv = reinterpret_cast<PFNGLGETINTEGERVPROC>(get("glGetIntegerv", true));
  egompc_glGetProgramInfoLog = reinterpret_cast<PFNGLGETPROGRAMINFOLOGPROC>(get("glGetProgramInfoLog", true));
  egompc_glGetProgramiv = reinterpret_cast<PFNGLGETPROGRAMIVPROC>(get("glGetProgramiv", true));
  egompc_glGetShaderInfoLog = reinterpret_cast<PFNGLGETSHADERINFOLOGPROC>(get("glGetShaderInfoLog", true));
  egompc_glGetShaderiv = reinterpret_cast<PFNGLGETSHADERIVPROC>(get("glGetShaderiv", true));
  egompc_glGetString = reinterpret_cast<PFNGLGETSTRINGPROC>(get("glGetString", true));
  egompc_glGetStringi = reinterpret_cast<PFNGLGETSTRINGIPROC>(get("glGetStringi", false));
  egompc_glGetUniformLocation = reinterpret_cast<PFNGLGETUNIFORMLOCATIONPROC>(get("glGetUniformLocation", true));
  egompc_glIsEnabled = reinterpret_cast<PFNGLISENABLEDPROC>(get("glIsEnabled", true));
  egompc_glLinkProgram = reinterpret_cast<PFNGLLINKPROGRAMPROC>(get("glLinkProgram", true));
  egompc_glPixelStorei = reinterpret_cast<PFNGLPIXELSTOREIPROC>(get("glPixelStorei", true));
  egompc_glPolygonMode = reinterpret_cast<PFNGLPOLYGONMODEPROC>(get("glPolygonMode", false));
  egompc_glScissor = reinterpret_cast<PFNGLSCISSORPROC>(get("glScissor", true));
  egompc_glShaderSource = reinterpret_cast<PFNGLSHADERSOURCEPROC>(get("glShaderSource", true));
  egompc_glTexImage2D = reinterpret_cast<PFNGLTEXIMAGE2DPROC>(get("glTexImage2D", true));
  egompc_glTexParameteri = reinterpret_cast<PFNGLTEXPARAMETERIPROC>(get("glTexParameteri", true));
  egompc_glUniform1i = reinterpret_cast<PFNGLUNIFORM1IPROC>(get("glUniform1i", true));
  egompc_glUniformMatrix4fv = reinterpret_cast<PFNGLUNIFORMMATRIX4FVPROC>(get("glUniformMatrix4fv", true));
  egompc_glUseProgram = reinterpret_cast<PFNGLUSEPROGRAMPROC>(get("glUseProgram", true));
  egompc_glVertexAttribPointer = reinterpret_cast<PFNGLVERTEXATTRIBPOINTERPROC>(get("glVertexAttribPointer", true));
  egompc_glViewport = reinterpret_cast<PFNGLVIEWPORTPROC>(get("glViewport", true));
  egompc_glClear = reinterpret_cast<PFNGLCLEARPROC>(get("glClear", true));
  egompc_glClearColor = reinterpret_cast<PFNGLCLEARCOLORPROC>(get("glClearColor", true));
  egompc_glReadPixels = reinterpret_cast<PFNGLREADPIXELSPROC>(get("glReadPixels", true));
  egompc_glFinish = reinterpret_cast<PFNGLFINISHPROC>(get("glFinish", true));
  egompc_glGetError = reinterpret_cast<PFNGLGETERRORPROC>(get("glGetError", true));
  egompc_glGenFramebuffers = reinterpret_cast<PFNGLGENFRAMEBUFFERSPROC>(get("glGenFramebuffers", true));
  egompc_glBindFramebuffer = reinterpret_cast<PFNGLBINDFRAMEBUFFERPROC>(get("glBindFramebuffer", true));
  egompc_glDeleteFramebuffers = reinterpret_cast<PFNGLDELETEFRAMEBUFFERSPROC>(get("glDeleteFramebuffers", true));
  egompc_glGenRenderbuffers = reinterpret_cast<PFNGLGENRENDERBUFFERSPROC>(get("glGenRenderbuffers", true));
  egompc_glBindRenderbuffer = reinterpret_cast<PFNGLBINDRENDERBUFFERPROC>(get("glBindRenderbuffer", true));
  egompc_glDeleteRenderbuffers = reinterpret_cast<PFNGLDELETERENDERBUFFERSPROC>(get("glDeleteRenderbuffers", true));
  egompc_glRenderbufferStorage = reinterpret_cast<PFNGLRENDERBUFFERSTORAGEPROC>(get("glRenderbufferStorage", true));
  egompc_glFramebufferRenderbuffer = reinterpret_cast<PFNGLFRAMEBUFFERRENDERBUFFERPROC>(get("glFramebufferRenderbuffer", true));
  egompc_glCheckFramebufferStatus = reinterpret_cast<PFNGLCHECKFRAMEBUFFERSTATUSPROC>(get("glCheckFramebufferStatus", true));
  egompc_glReadBuffer = reinterpret_cast<PFNGLREADBUFFERPROC>(get("glReadBuffer", true));
  // The extensions are the driver's: scanned again only when the renderer changes, not at each
  // make_current (a Renderer makes its context current every frame).
  static std::string scanned_renderer;
  const auto* renderer = missing.empty() ? reinterpret_cast<const char*>(glGetString(GL_RENDERER)) : nullptr;
  if (!renderer) {
    pack_invert = false;
    scanned_renderer.clear();
  } else if (scanned_renderer != renderer) {
    pack_invert = current_context_has_extension("GL_MESA_pack_invert");
    scanned_renderer = renderer;
  }
  return missing.c_str();
}

}  // namespace egompc::render
