#include "render/image.hpp"

#include <stb_image_write.h>

#include "engine/io/json_io.hpp"

namespace egompc::render {

std::vector<std::uint8_t> encode_png(const Image& img) {
  std::vector<std::uint8_t> out;
  stbi_write_png_to_func(
      [](void* ctx, void* data, int size) {
        auto* v = static_cast<std::vector<std::uint8_t>*>(ctx);
        const auto* b = static_cast<const std::uint8_t*>(data);
        v->insert(v->end(), b, b + size);
      },
      &out, img.width, img.height, 4, img.rgba.data(), img.width * 4);
  return out;
}

void write_png(const Image& img, const std::string& filename) {
  const std::vector<std::uint8_t> png = encode_png(img);
  engine::write_file_atomically(filename, std::string(png.begin(), png.end()));
}

}  // namespace egompc::render
