// An offscreen OpenGL context behind one interface: OSMesa (Debian 12's default) or EGL
// surfaceless (Mesa 25.1+ ships no OSMesa; EGL also serves GPU machines). No display needed.
// The GL entry points are loaded from the context itself (gl_api.hpp), so the same binary can
// later drive a GLFW window too.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

namespace egompc::render {

using GlProcLoader = void* (*)(const char* name);  // as in gl_api.hpp, which this header does not need

// A context could not be made (no library, no device, no 3.3 core profile...).
struct RenderError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class GlContext {
public:
  virtual ~GlContext() = default;
  virtual std::string name() const = 0;          // "osmesa", "egl", "glfw"
  virtual void make_current() = 0;               // and (re)load the entry points from it
  virtual GlProcLoader loader() const = 0;
  std::string renderer() const;                  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
};

// backend: "osmesa", "egl" or "auto" (OSMesa, then EGL). Throws RenderError saying what failed.
std::unique_ptr<GlContext> create_offscreen_context(const std::string& backend);
// Whether a backend can make a context on this machine (for tests that skip themselves).
bool offscreen_backend_available(const std::string& backend, std::string* why = nullptr);

}  // namespace egompc::render
