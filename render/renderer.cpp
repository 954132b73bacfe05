#include "render/renderer.hpp"

#include <backends/imgui_impl_opengl3.h>

#include <cstdint>
#include <filesystem>

namespace egompc::render {

const char* default_font_path() { return "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"; }

const ImWchar* glyph_ranges() {
  static const ImWchar ranges[] = {0x0020, 0x00FF, 0x0370, 0x03FF, 0x2070, 0x209F, 0x2190, 0x21FF,
                                   0x2212, 0x2212, 0x2264, 0x2265, 0};
  return ranges;
}

Renderer::Renderer(GlContext& context, float font_scale) : context_(context) {
  context_.make_current();
  ImGuiContext* previous = ImGui::GetCurrentContext();
  imgui_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(imgui_);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  const float sizes[3] = {15.0f * font_scale, 17.0f * font_scale, 20.0f * font_scale};
  std::error_code ec;
  real_font_ = std::filesystem::exists(default_font_path(), ec);
  for (int i = 0; i < 3; ++i) {
    if (real_font_) {
      ImFontConfig cfg;
      cfg.OversampleH = 2;
      cfg.OversampleV = 2;
      fonts_[i] = io.Fonts->AddFontFromFileTTF(default_font_path(), sizes[i], &cfg, glyph_ranges());
    } else {
      ImFontConfig cfg;
      cfg.SizePixels = sizes[i];
      fonts_[i] = io.Fonts->AddFontDefault(&cfg);
    }
  }
  // Built now, not at the first frame: a vector page measures its text with these fonts before
  // (or without) any raster frame.
  if (!io.Fonts->Build()) throw RenderError("the font atlas could not be built");
  if (!ImGui_ImplOpenGL3_Init("#version 330 core")) throw RenderError("ImGui OpenGL3 backend failed to initialize");
  if (previous) ImGui::SetCurrentContext(previous);
}

Renderer::~Renderer() {
  context_.make_current();
  ImGuiContext* previous = ImGui::GetCurrentContext();
  ImGui::SetCurrentContext(imgui_);
  ImGui_ImplOpenGL3_Shutdown();
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (color_rb_) glDeleteRenderbuffers(1, &color_rb_);
  ImGui::DestroyContext(imgui_);
  if (previous != imgui_) ImGui::SetCurrentContext(previous);
}

void Renderer::ensure_framebuffer(int w, int h) {
  if (fbo_ && fb_w_ == w && fb_h_ == h) return;
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (color_rb_) glDeleteRenderbuffers(1, &color_rb_);
  glGenFramebuffers(1, &fbo_);
  glGenRenderbuffers(1, &color_rb_);
  glBindRenderbuffer(GL_RENDERBUFFER, color_rb_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw RenderError("framebuffer of " + std::to_string(w) + " x " + std::to_string(h) + " is incomplete");
  fb_w_ = w;
  fb_h_ = h;
}

ImTextureID Renderer::texture(const Image& image, bool smooth) {
  unsigned tex = 0;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, smooth ? GL_LINEAR : GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, smooth ? GL_LINEAR : GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width, image.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
  frame_textures_.push_back(tex);
  return reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(tex));
}

Image read_back(int width, int height, bool driver_flip) {
  Image img(width, height);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  if (driver_flip && gl_has_pack_invert()) {
    // Mesa writes the rows top first itself: no second pass over the frame (a 1280 x 720
    // dashboard: 1.04 to 1.13 times the frames a second on llvmpipe).
    glPixelStorei(kGlPackInvertMesa, GL_TRUE);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
    glPixelStorei(kGlPackInvertMesa, GL_FALSE);
    return img;
  }
  // Straight into the image, then flipped in place (GL's first row is the bottom one): one
  // frame-sized buffer, not two (a second one cost a zeroed 3.7 MB and a copy per 1280 x 720 frame).
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  std::vector<std::uint8_t> tmp(row);
  for (int y = 0; y < height / 2; ++y) {
    std::uint8_t* top = &img.rgba[static_cast<std::size_t>(y) * row];
    std::uint8_t* bottom = &img.rgba[static_cast<std::size_t>(height - 1 - y) * row];
    std::copy_n(top, row, tmp.data());
    std::copy_n(bottom, row, top);
    std::copy_n(tmp.data(), row, bottom);
  }
  return img;
}

void upload_texture(unsigned texture, const Image& image) {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glBindTexture(GL_TEXTURE_2D, texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width, image.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
}

Image Renderer::render(int width, int height, const std::function<void(ImDrawList&)>& draw) {
  context_.make_current();
  ImGuiContext* previous = ImGui::GetCurrentContext();
  ImGui::SetCurrentContext(imgui_);
  ensure_framebuffer(width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, width, height);
  glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);

  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
  io.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
  io.DeltaTime = 1.0f / 30.0f;
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  draw(*ImGui::GetBackgroundDrawList());
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  Image img = read_back(width, height, driver_flip_);
  if (!frame_textures_.empty()) glDeleteTextures(static_cast<int>(frame_textures_.size()), frame_textures_.data());
  frame_textures_.clear();
  if (previous && previous != imgui_) ImGui::SetCurrentContext(previous);
  return img;
}

}  // namespace egompc::render
