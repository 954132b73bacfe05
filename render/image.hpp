// An RGBA8 image, top row first, and its PNG encoding (stb_image_write).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace egompc::render {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4, row-major, top row first

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(static_cast<std::size_t>(w) * h * 4, 0) {}
  const std::uint8_t* pixel(int x, int y) const { return &rgba[(static_cast<std::size_t>(y) * width + x) * 4]; }
  std::uint8_t* pixel(int x, int y) { return &rgba[(static_cast<std::size_t>(y) * width + x) * 4]; }
};

// The PNG carries a tEXt chunk "Software" = engine::version_string(): a figure says what made it.
std::vector<std::uint8_t> encode_png(const Image&);
// A PNG tEXt chunk (length, type, keyword NUL text, CRC-32).
std::vector<std::uint8_t> png_text_chunk(const std::string& keyword, const std::string& text);
// Atomic: a temporary name in the same folder, then a rename. Throws engine::InputError.
void write_png(const Image&, const std::string& filename);

}  // namespace egompc::render
