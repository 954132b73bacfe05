// The platform headers first: osmesa.h includes GL/gl.h, whose prototypes the macros of
// gl_api.hpp (included by gl_context.hpp) would otherwise rename.
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/osmesa.h>

#include "render/gl_context.hpp"

#include <vector>

namespace egompc::render {

namespace {

// Defined in gl_api.cpp; declared here because this file must not see gl_api.hpp's macros.
}  // namespace
const char* load_gl_functions(GlProcLoader loader);
namespace {

void load_or_throw(GlProcLoader loader, const std::string& who) {
  const std::string missing = load_gl_functions(loader);
  if (!missing.empty()) throw RenderError(who + ": OpenGL functions not available: " + missing);
}

void* osmesa_proc(const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); }
void* egl_proc(const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); }

class OsmesaContext final : public GlContext {
public:
  OsmesaContext() {
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                           OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                           OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx_) throw RenderError("osmesa: OSMesaCreateContextAttribs failed (no OpenGL 3.3 core profile)");
    buffer_.resize(16 * 16 * 4);  // we draw into our own framebuffer object; this only makes it current
    make_current();
  }
  ~OsmesaContext() override { OSMesaDestroyContext(ctx_); }
  std::string name() const override { return "osmesa"; }
  void make_current() override {
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, 16, 16))
      throw RenderError("osmesa: OSMesaMakeCurrent failed");
    load_or_throw(osmesa_proc, "osmesa");
  }
  GlProcLoader loader() const override { return osmesa_proc; }

private:
  OSMesaContext ctx_ = nullptr;
  std::vector<unsigned char> buffer_;
};

class EglContext final : public GlContext {
public:
  EglContext() {
    auto get_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) throw RenderError("egl: eglGetPlatformDisplayEXT is not available");
    dpy_ = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (dpy_ == EGL_NO_DISPLAY) throw RenderError("egl: no surfaceless display (EGL_MESA_platform_surfaceless)");
    EGLint major = 0, minor = 0;
    if (!eglInitialize(dpy_, &major, &minor)) throw RenderError("egl: eglInitialize failed");
    if (!eglBindAPI(EGL_OPENGL_API)) throw RenderError("egl: eglBindAPI(EGL_OPENGL_API) failed");
    const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                              EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    ctx_ = eglCreateContext(dpy_, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
    if (ctx_ == EGL_NO_CONTEXT) {
      eglTerminate(dpy_);
      throw RenderError("egl: eglCreateContext failed (no OpenGL 3.3 core profile without a config)");
    }
    make_current();
  }
  ~EglContext() override {
    eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(dpy_, ctx_);
    eglTerminate(dpy_);
  }
  std::string name() const override { return "egl"; }
  void make_current() override {
    if (!eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_)) throw RenderError("egl: eglMakeCurrent failed");
    load_or_throw(egl_proc, "egl");
  }
  GlProcLoader loader() const override { return egl_proc; }

private:
  EGLDisplay dpy_ = EGL_NO_DISPLAY;
  EGLContext ctx_ = EGL_NO_CONTEXT;
};

}  // namespace

std::unique_ptr<GlContext> create_offscreen_context(const std::string& backend) {
  if (backend == "osmesa") return std::make_unique<OsmesaContext>();
  if (backend == "egl") return std::make_unique<EglContext>();
  if (backend == "auto") {
    std::string why;
    try {
      return std::make_unique<OsmesaContext>();
    } catch (const RenderError& e) {
      why = e.what();
    }
    try {
      return std::make_unique<EglContext>();
    } catch (const RenderError& e) {
      throw RenderError("no offscreen OpenGL context: " + why + "; " + e.what());
    }
  }
  throw RenderError("unknown GL backend \"" + backend + "\" (expected osmesa, egl or auto)");
}

bool offscreen_backend_available(const std::string& backend, std::string* why) {
  try {
    create_offscreen_context(backend);
    return true;
  } catch (const RenderError& e) {
    if (why) *why = e.what();
    return false;
  }
}

}  // namespace egompc::render
