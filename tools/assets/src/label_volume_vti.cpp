// .vti reading and writing with VTK's XML image data reader and writer (label_volume.h).
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkZLibDataCompressor.h>

#include <cstring>
#include <filesystem>

#include "trocar/assets/label_volume.h"
#include "vtk_errors.h"

namespace trocar::assets {

namespace {
constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{512} * 1024 * 1024;
}  // namespace

Result<void> write_label_volume(const LabelVolume& volume, const std::string& path) {
  if (auto r = check_volume_shape(path, volume.nx, volume.ny, volume.nz, volume.spacing); !r)
    return r;
  vtkNew<vtkImageData> image;
  image->SetDimensions(volume.nx, volume.ny, volume.nz);
  image->SetOrigin(volume.origin.x, volume.origin.y, volume.origin.z);
  image->SetSpacing(volume.spacing.x, volume.spacing.y, volume.spacing.z);
  vtkNew<vtkUnsignedCharArray> labels;
  labels->SetName("labels");
  labels->SetNumberOfComponents(1);
  labels->SetNumberOfTuples(static_cast<vtkIdType>(volume.labels.size()));
  std::memcpy(labels->GetPointer(0), volume.labels.data(), volume.labels.size());
  image->GetPointData()->SetScalars(labels);

  vtkNew<vtkZLibDataCompressor> zlib;
  zlib->SetCompressionLevel(9);
  vtkNew<vtkXMLImageDataWriter> writer;
  VtkErrors errors(writer);
  writer->SetFileName(path.c_str());
  writer->SetInputData(image);
  writer->SetCompressor(zlib);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  if (writer->Write() != 1 || errors.any()) {
    return make_error(path, "cannot write the volume: " + errors.text());
  }
  return {};
}

Result<LabelVolume> read_label_volume(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return make_error(path, "cannot open the label volume (missing or not a regular file)");
  }
  if (std::filesystem::file_size(path, ec) > kMaxFileBytes) {
    return make_error(path, "label volume file larger than 512 MiB");
  }
  vtkNew<vtkXMLImageDataReader> reader;
  VtkErrors errors(reader);
  if (reader->CanReadFile(path.c_str()) == 0) {
    return make_error(path, "not a VTK XML image data (.vti) file");
  }
  reader->SetFileName(path.c_str());
  // The header first: extent and spacing are checked against the caps before the data is read.
  reader->UpdateInformation();
  if (errors.any()) return make_error(path, "cannot read the header: " + errors.text());
  vtkInformation* info = reader->GetOutputInformation(0);
  int extent[6] = {0, -1, 0, -1, 0, -1};
  double spacing[3] = {0, 0, 0};
  info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent);
  if (info->Has(vtkDataObject::SPACING())) info->Get(vtkDataObject::SPACING(), spacing);
  const std::int64_t nx = std::int64_t{extent[1]} - extent[0] + 1;
  const std::int64_t ny = std::int64_t{extent[3]} - extent[2] + 1;
  const std::int64_t nz = std::int64_t{extent[5]} - extent[4] + 1;
  if (auto r = check_volume_shape(path, nx, ny, nz, {spacing[0], spacing[1], spacing[2]}); !r) {
    return r.error();
  }
  reader->Update();
  if (errors.any()) return make_error(path, "cannot read the volume: " + errors.text());
  vtkImageData* image = reader->GetOutput();
  vtkDataArray* array = image->GetPointData()->GetArray("labels");
  if (array == nullptr) array = image->GetPointData()->GetScalars();
  if (array == nullptr && image->GetPointData()->GetNumberOfArrays() == 1) {
    array = image->GetPointData()->GetArray(0);
  }
  if (array == nullptr)
    return make_error(path, "no point-data array named 'labels' (nor active scalars)");
  auto* uchar = vtkUnsignedCharArray::SafeDownCast(array);
  if (uchar == nullptr || uchar->GetNumberOfComponents() != 1) {
    return make_error(
        path, std::string("the label array must be one-component unsigned char (uint8), got ") +
                  array->GetDataTypeAsString() + " with " +
                  std::to_string(array->GetNumberOfComponents()) + " components");
  }
  LabelVolume v;
  v.nx = static_cast<int>(nx);
  v.ny = static_cast<int>(ny);
  v.nz = static_cast<int>(nz);
  if (uchar->GetNumberOfTuples() != nx * ny * nz) {
    return make_error(path, "label array has " + std::to_string(uchar->GetNumberOfTuples()) +
                                " values for " + std::to_string(nx * ny * nz) + " voxels");
  }
  double origin[3];
  image->GetOrigin(origin);
  // extent may start at a non-zero index: the first voxel sits at origin + extent_min * spacing
  v.origin = {origin[0] + extent[0] * spacing[0], origin[1] + extent[2] * spacing[1],
              origin[2] + extent[4] * spacing[2]};
  if (!is_finite(v.origin)) return make_error(path, "the volume's origin is not finite");
  v.spacing = {spacing[0], spacing[1], spacing[2]};
  v.labels.assign(uchar->GetPointer(0), uchar->GetPointer(0) + nx * ny * nz);
  return v;
}

}  // namespace trocar::assets
