// Rendering as a pipeline (after MuJoCo's): views fill ImGui draw lists, a GL context
// rasterizes them with Dear ImGui's OpenGL3 backend into a framebuffer object, and the pixels
// are read back. One Renderer owns one ImGui context and its fonts.
#pragma once

#include <imgui.h>

#include <functional>
#include <memory>
#include <vector>

#include "render/gl_api.hpp"
#include "render/gl_context.hpp"
#include "render/image.hpp"

namespace egompc::render {

enum class FontRole { Small, Normal, Title };

// The pixels of the bound read framebuffer (glReadBuffer), width x height from its lower left
// corner, top row first: the one read-back of a Renderer's frame and of the window's screenshot.
// GL gives the bottom row first; the rows are turned by the driver where it offers
// GL_MESA_pack_invert and `driver_flip` is set, else here, row by row (the same pixels).
Image read_back(int width, int height, bool driver_flip = true);
// Uploads `image` into GL texture `texture` (RGBA8) on the current context: how the window
// shows a frame drawn by render_frame. The filtering is the drawer's, who knows the scale.
void upload_texture(unsigned texture, const Image& image);

class Renderer {
public:
  // font_scale multiplies every font size (1: 15/17/20 px, readable in a 1280 x 720 frame).
  explicit Renderer(GlContext& context, float font_scale = 1.0f);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // One frame of w x h pixels: `draw` fills the draw list; returns the pixels (top row first).
  Image render(int width, int height, const std::function<void(ImDrawList&)>& draw);
  // A texture for the frame being drawn (freed after it): an image, nearest or linear filtering.
  ImTextureID texture(const Image& image, bool smooth = false);
  ImFont* font(FontRole role) const { return fonts_[static_cast<int>(role)]; }
  // Rows of the read-back turned by the driver where it can (the default), or always here:
  // the same pixels either way (a test holds the two to it).
  void set_driver_flip(bool on) { driver_flip_ = on; }
  bool has_real_font() const { return real_font_; }
  GlContext& context() { return context_; }

private:
  void ensure_framebuffer(int w, int h);
  GlContext& context_;
  ImGuiContext* imgui_ = nullptr;
  ImFont* fonts_[3] = {nullptr, nullptr, nullptr};
  bool real_font_ = false;
  bool driver_flip_ = true;
  unsigned fbo_ = 0, color_rb_ = 0;
  int fb_w_ = 0, fb_h_ = 0;
  std::vector<unsigned> frame_textures_;
};

// The font we ship with (Debian's fonts-dejavu-core); ImGui's built-in font if it is missing.
const char* default_font_path();
// The glyphs our labels use: Latin-1, Greek (omega, sigma, theta), sub/superscripts, arrows, minus.
const ImWchar* glyph_ranges();

}  // namespace egompc::render
