// A GLFW window's OpenGL context behind the renderer's GlContext interface, so the window
// draws the very views `egompc render` draws, with entry points taken from glfwGetProcAddress.
#pragma once

#include <string>

#include "render/gl_context.hpp"

struct GLFWwindow;

namespace egompc::app {

class GlfwContext final : public render::GlContext {
public:
  // Throws render::RenderError when no display or no 3.3 core context can be had.
  GlfwContext(int width, int height, const std::string& title, bool visible = true);
  ~GlfwContext() override;
  std::string name() const override { return "glfw"; }
  void make_current() override;
  render::GlProcLoader loader() const override;
  GLFWwindow* window() const { return window_; }

private:
  GLFWwindow* window_ = nullptr;
};

// "" when a window can be opened here, else why not (for the one-line message).
std::string display_problem();

}  // namespace egompc::app
