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

std::vector<std::uint8_t> encode_png(const Image&);
// Atomic: a temporary name in the same folder, then a rename. Throws engine::InputError.
void write_png(const Image&, const std::string& filename);

}  // namespace egompc::render
