// decode_png(): see png_decode.h.
#include "png_decode.h"

#include <vtk_png.h>

#include <cstring>
#include <vector>

#include "trocar/input_file.h"

namespace trocar::viewer::detail {

Result<Image> decode_png(const std::string& path) {
  auto bytes = read_input_file(path, kMaxTextureBytes, "PNG file");
  if (!bytes.ok()) return bytes.error();
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&png, bytes->data(), bytes->size()))
    return make_error(path, std::string("not a readable PNG file (") + png.message + ")");
  if (png.width < 1 || png.height < 1 || png.width > static_cast<png_uint_32>(kMaxPngSide) ||
      png.height > static_cast<png_uint_32>(kMaxPngSide)) {
    const std::string size = std::to_string(png.width) + " x " + std::to_string(png.height);
    png_image_free(&png);
    return make_error(path, "the PNG is " + size + " pixels; at most 4096 x 4096 are accepted");
  }
  png.format = PNG_FORMAT_RGBA;  // every colour type expands to this; the alpha is dropped below
  std::vector<std::uint8_t> rgba(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, rgba.data(), 0, nullptr)) {
    const std::string why = png.message;
    png_image_free(&png);
    return make_error(path, "the PNG does not decode (" + why + ")");
  }
  Image out;
  out.width = static_cast<int>(png.width);
  out.height = static_cast<int>(png.height);
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  for (std::size_t i = 0, n = out.rgb.size() / 3; i < n; ++i)
    for (int c = 0; c < 3; ++c) out.rgb[3 * i + c] = rgba[4 * i + c];
  return out;
}

}  // namespace trocar::viewer::detail
