#include "app/gui_context.hpp"

#define GLFW_INCLUDE_NONE  // our GL declarations come from render/gl_api.hpp
#include <GLFW/glfw3.h>

#include <cstdlib>

namespace egompc::render {
const char* load_gl_functions(GlProcLoader loader);
}

namespace egompc::app {

namespace {
void* glfw_proc(const char* name) { return reinterpret_cast<void*>(glfwGetProcAddress(name)); }
}  // namespace

std::string display_problem() {
  const char* d = std::getenv("DISPLAY");
  const char* w = std::getenv("WAYLAND_DISPLAY");
  if ((!d || !*d) && (!w || !*w)) return "no display (DISPLAY is not set)";
  return "";
}

GlfwContext::GlfwContext(int width, int height, const std::string& title, bool visible) {
  if (!glfwInit()) throw render::RenderError("glfw: cannot initialize (no display?)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    throw render::RenderError("glfw: cannot open a window with an OpenGL 3.3 core context");
  }
  make_current();
  glfwSwapInterval(0);
}

GlfwContext::~GlfwContext() {
  glfwDestroyWindow(window_);
  glfwTerminate();
}

void GlfwContext::make_current() {
  glfwMakeContextCurrent(window_);
  const std::string missing = render::load_gl_functions(glfw_proc);
  if (!missing.empty()) throw render::RenderError("glfw: OpenGL functions not available: " + missing);
}

render::GlProcLoader GlfwContext::loader() const { return glfw_proc; }

}  // namespace egompc::app
