#include "render/image.hpp"

#include <stb_image_write.h>

#include <algorithm>
#include <array>

#include "engine/io/json_io.hpp"
#include "engine/mpc/trace.hpp"

namespace egompc::render {

namespace {

// CRC-32 of the PNG specification (ISO/IEC 15948, annex D), over a chunk's type and data.
std::uint32_t crc32(const std::uint8_t* p, std::size_t n) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) c = table[(c ^ p[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

void put_u32(std::uint8_t* p, std::uint32_t x) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(x >> (24 - 8 * i));
}

}  // namespace

std::vector<std::uint8_t> png_text_chunk(const std::string& keyword, const std::string& text) {
  // length (4) | "tEXt" keyword NUL text | CRC (4); the CRC covers the middle part.
  const std::size_t data = keyword.size() + 1 + text.size();
  std::vector<std::uint8_t> chunk(4 + 4 + data + 4, 0);
  put_u32(chunk.data(), static_cast<std::uint32_t>(data));
  std::copy_n("tEXt", 4, chunk.begin() + 4);
  std::copy(keyword.begin(), keyword.end(), chunk.begin() + 8);
  std::copy(text.begin(), text.end(), chunk.begin() + 8 + static_cast<std::ptrdiff_t>(keyword.size()) + 1);
  put_u32(chunk.data() + 8 + data, crc32(chunk.data() + 4, 4 + data));
  return chunk;
}

std::vector<std::uint8_t> encode_png(const Image& img) {
  std::vector<std::uint8_t> out;
  stbi_write_png_to_func(
      [](void* ctx, void* data, int size) {
        auto* v = static_cast<std::vector<std::uint8_t>*>(ctx);
        const auto* b = static_cast<const std::uint8_t*>(data);
        v->insert(v->end(), b, b + size);
      },
      &out, img.width, img.height, 4, img.rgba.data(), img.width * 4);
  // A tEXt chunk right after IHDR (8-byte signature + 25-byte IHDR chunk) says what drew it.
  constexpr std::size_t kAfterHeader = 8 + 25;
  if (out.size() > kAfterHeader) {
    const auto text = png_text_chunk("Software", engine::version_string());
    out.insert(out.begin() + kAfterHeader, text.begin(), text.end());
  }
  return out;
}

void write_png(const Image& img, const std::string& filename) {
  const std::vector<std::uint8_t> png = encode_png(img);
  engine::write_file_atomically(filename, std::string(png.begin(), png.end()));
}

}  // namespace egompc::render
