#include "render/image.hpp"

#include <stb_image_write.h>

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

void put_u32(std::vector<std::uint8_t>& v, std::uint32_t x) {
  for (int s = 24; s >= 0; s -= 8) v.push_back(static_cast<std::uint8_t>(x >> s));
}

}  // namespace

std::vector<std::uint8_t> png_text_chunk(const std::string& keyword, const std::string& text) {
  std::string raw = "tEXt" + keyword;
  raw.push_back('\0');
  raw += text;
  const std::vector<std::uint8_t> body(raw.begin(), raw.end());
  std::vector<std::uint8_t> chunk;
  put_u32(chunk, static_cast<std::uint32_t>(body.size() - 4));
  chunk.insert(chunk.end(), body.begin(), body.end());
  put_u32(chunk, crc32(body.data(), body.size()));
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
