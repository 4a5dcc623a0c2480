// check_texture_png(): see png_check.h. The chunk layout is the PNG specification's (ISO/IEC
// 15948): an 8-byte signature, then chunks of length (4 bytes, big-endian), type (4 letters),
// data and a CRC-32 of type and data.
#include "png_check.h"

#include <array>
#include <cstdint>

#include "trocar/input_file.h"

namespace trocar::lua::detail {

namespace {

std::uint32_t be32(const std::string& s, std::size_t at) {
  return (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at])) << 24) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 1])) << 16) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 2])) << 8) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 3]));
}

// CRC-32 (polynomial 0xEDB88320, as PNG and zlib use)
std::uint32_t crc32(const std::string& s, std::size_t begin, std::size_t end) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = begin; i < end; ++i)
    c = table[(c ^ static_cast<unsigned char>(s[i])) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

bool letters(const std::string& s, std::size_t at) {
  for (std::size_t i = at; i < at + 4; ++i) {
    const char c = s[i];
    if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'))) return false;
  }
  return true;
}

}  // namespace

Result<PngInfo> check_texture_png(const std::string& path) {
  auto bytes = read_input_file(path, kMaxTextureBytes, "texture file");
  if (!bytes.ok()) return bytes.error();
  const std::string& s = bytes.value();
  static const char kSignature[] = "\x89PNG\r\n\x1a\n";
  if (s.size() < 8 || s.compare(0, 8, kSignature, 8) != 0)
    return make_error(path, "not a PNG file (no PNG signature)");
  PngInfo info;
  bool have_header = false, have_data = false;
  std::size_t at = 8;
  int index = 0;
  for (;; ++index) {
    if (at + 12 > s.size())
      return make_error(path, "truncated PNG: chunk " + std::to_string(index + 1) + " is cut off");
    const std::uint32_t length = be32(s, at);
    if (length > s.size() - at - 12)
      return make_error(path, "truncated PNG: chunk " + std::to_string(index + 1) +
                                  " runs past the end of the file");
    if (!letters(s, at + 4))
      return make_error(path,
                        "corrupt PNG: chunk " + std::to_string(index + 1) + " has no valid type");
    const std::string type = s.substr(at + 4, 4);
    const std::size_t data = at + 8, end = data + length;
    if (crc32(s, at + 4, end) != be32(s, end))
      return make_error(path, "corrupt PNG: the " + type + " chunk fails its CRC check");
    if (index == 0) {
      if (type != "IHDR" || length != 13)
        return make_error(path, "corrupt PNG: the first chunk is not IHDR");
      const std::uint32_t w = be32(s, data), h = be32(s, data + 4);
      if (w < 1 || h < 1 || w > static_cast<std::uint32_t>(kMaxTextureSide) ||
          h > static_cast<std::uint32_t>(kMaxTextureSide))
        return make_error(path, "texture is " + std::to_string(w) + " x " + std::to_string(h) +
                                    " pixels; at most " + std::to_string(kMaxTextureSide) + " x " +
                                    std::to_string(kMaxTextureSide) + " are accepted");
      info.width = static_cast<int>(w);
      info.height = static_cast<int>(h);
      info.bit_depth = static_cast<unsigned char>(s[data + 8]);
      info.colour_type = static_cast<unsigned char>(s[data + 9]);
      const int ct = info.colour_type;
      if (info.bit_depth != 8)
        return make_error(path, "texture has " + std::to_string(info.bit_depth) +
                                    " bits per sample; 8 are accepted");
      if (ct != 0 && ct != 2 && ct != 3 && ct != 4 && ct != 6)
        return make_error(path, "corrupt PNG: unknown colour type " + std::to_string(ct));
      if (s[data + 10] != 0 || s[data + 11] != 0 || static_cast<unsigned char>(s[data + 12]) > 1)
        return make_error(path, "corrupt PNG: unknown compression, filter or interlace method");
      have_header = true;
    } else if (type == "IHDR") {
      return make_error(path, "corrupt PNG: a second IHDR chunk");
    }
    if (type == "IDAT") have_data = true;
    at = end + 4;
    if (type == "IEND") break;
  }
  if (!have_header || !have_data) return make_error(path, "corrupt PNG: no image data (IDAT)");
  return info;
}

}  // namespace trocar::lua::detail
