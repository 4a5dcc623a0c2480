// Tissue textures: see tissue_texture.h.
#include "tissue_texture.h"

#include <vtkImageData.h>

#include <algorithm>

#include "png_decode.h"

namespace trocar::viewer::detail {

vtkSmartPointer<vtkTexture> make_texture(const Image& image) {
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(image.width, image.height, 1);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* dst = static_cast<unsigned char*>(img->GetScalarPointer());
  const std::size_t row = static_cast<std::size_t>(image.width) * 3;
  for (int y = 0; y < image.height; ++y)  // Image rows run top to bottom, VTK's bottom to top
    std::copy_n(image.rgb.begin() + static_cast<std::ptrdiff_t>((image.height - 1 - y) * row), row,
                dst + static_cast<std::size_t>(y) * row);
  auto t = vtkSmartPointer<vtkTexture>::New();
  t->SetInputData(img);
  t->RepeatOn();
  t->InterpolateOn();
  t->MipmapOn();  // no shimmer on tissue seen at a grazing angle
  t->EdgeClampOff();
  return t;
}

vtkSmartPointer<vtkTexture> load_texture(const std::string& path, std::string* error) {
  auto image = decode_png(path);
  if (!image.ok()) {
    *error = image.error().message();
    return nullptr;
  }
  return make_texture(image.value());
}

}  // namespace trocar::viewer::detail
