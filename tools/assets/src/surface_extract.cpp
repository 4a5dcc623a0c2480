// Label surfaces with VTK (surface_extract.h).
#include "trocar/assets/surface_extract.h"

#include <vtkCellArray.h>
#include <vtkCleanPolyData.h>
#include <vtkDiscreteFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataNormals.h>
#include <vtkQuadricDecimation.h>
#include <vtkTextureMapToCylinder.h>
#include <vtkTextureMapToPlane.h>
#include <vtkTriangleFilter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowedSincPolyDataFilter.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "trocar/surface_check.h"
#include "vtk_errors.h"

namespace trocar::assets {

namespace {

// The label's voxels as a 0/1 image with two voxels of zero padding around their bounding box.
bool crop_binary(const LabelVolume& v, std::uint8_t id, vtkImageData* out, std::int64_t* count) {
  int lo[3] = {v.nx, v.ny, v.nz}, hi[3] = {-1, -1, -1};
  *count = 0;
  for (int k = 0; k < v.nz; ++k) {
    for (int j = 0; j < v.ny; ++j) {
      for (int i = 0; i < v.nx; ++i) {
        if (v.labels[v.index(i, j, k)] != id) continue;
        ++*count;
        const int ijk[3] = {i, j, k};
        for (int d = 0; d < 3; ++d) {
          lo[d] = std::min(lo[d], ijk[d]);
          hi[d] = std::max(hi[d], ijk[d]);
        }
      }
    }
  }
  if (*count == 0) return false;
  constexpr int kPad = 2;
  const int dims[3] = {hi[0] - lo[0] + 1 + 2 * kPad, hi[1] - lo[1] + 1 + 2 * kPad,
                       hi[2] - lo[2] + 1 + 2 * kPad};
  out->SetDimensions(dims);
  out->SetSpacing(v.spacing.x, v.spacing.y, v.spacing.z);
  out->SetOrigin(v.origin.x + (lo[0] - kPad) * v.spacing.x,
                 v.origin.y + (lo[1] - kPad) * v.spacing.y,
                 v.origin.z + (lo[2] - kPad) * v.spacing.z);
  vtkNew<vtkUnsignedCharArray> a;
  a->SetNumberOfTuples(static_cast<vtkIdType>(dims[0]) * dims[1] * dims[2]);
  a->FillValue(0);
  for (int k = lo[2]; k <= hi[2]; ++k) {
    for (int j = lo[1]; j <= hi[1]; ++j) {
      for (int i = lo[0]; i <= hi[0]; ++i) {
        if (v.labels[v.index(i, j, k)] != id) continue;
        const vtkIdType n =
            (i - lo[0] + kPad) +
            static_cast<vtkIdType>(dims[0]) *
                ((j - lo[1] + kPad) + static_cast<vtkIdType>(dims[1]) * (k - lo[2] + kPad));
        a->SetValue(n, 1);
      }
    }
  }
  out->GetPointData()->SetScalars(a);
  return true;
}

Result<LabelSurface> to_label_surface(vtkPolyData* mesh, const ExtractOptions& o);

}  // namespace

Result<LabelSurface> extract_label_surface(const LabelVolume& volume, std::uint8_t id,
                                           const ExtractOptions& o, const std::string& where) {
  LabelSurface out;
  vtkNew<vtkImageData> image;
  if (!crop_binary(volume, id, image, &out.voxels)) {
    return make_error(where, "label " + std::to_string(id) + " has no voxels in the volume");
  }
  out.voxel_volume = static_cast<double>(out.voxels) * volume.voxel_volume();

  vtkNew<vtkDiscreteFlyingEdges3D> contour;
  VtkErrors errors(contour);
  contour->SetInputData(image);
  contour->SetValue(0, 1.0);
  contour->ComputeNormalsOff();
  contour->ComputeGradientsOff();
  contour->ComputeScalarsOff();

  // Windowed sinc is a low-pass filter: it removes the voxel staircase without the shrinkage of
  // Laplacian smoothing. Coordinates are normalised for numerical stability.
  vtkNew<vtkWindowedSincPolyDataFilter> smooth;
  smooth->SetInputConnection(contour->GetOutputPort());
  smooth->SetNumberOfIterations(o.smoothing_iterations);
  smooth->SetPassBand(o.pass_band);
  smooth->BoundarySmoothingOff();
  smooth->FeatureEdgeSmoothingOff();
  smooth->NonManifoldSmoothingOn();
  smooth->NormalizeCoordinatesOn();
  smooth->Update();
  vtkPolyData* smoothed = smooth->GetOutput();
  const vtkIdType n_in = smoothed->GetNumberOfPolys();
  if (n_in == 0 || errors.any()) {
    return make_error(where,
                      "label " + std::to_string(id) + ": no surface extracted " + errors.text());
  }

  // Quadric decimation first (best shape and volume for its size); where it leaves non-manifold
  // or boundary edges, again aiming at 1/0.9, 1/0.8, 2 and 4 times the target, and last
  // the smoothed surface undecimated (closed, volume kept; more triangles than asked for).
  // (vtkDecimatePro with PreserveTopology keeps it closed too, but loses ~3 % of a thin tube's
  // volume, over the 2 % budget.)
  constexpr double kKeep[] = {1.0, 0.9, 0.8, 0.5, 0.25};
  constexpr int kMethods = 6;
  for (int method = 0; method < kMethods; ++method) {
    const double target =
        static_cast<double>(o.target_triangles) / (method < 5 ? kKeep[method] : 1.0);
    const double reduction = o.target_triangles > 0 && static_cast<double>(n_in) > target
                                 ? 1.0 - target / static_cast<double>(n_in)
                                 : 0.0;
    vtkSmartPointer<vtkPolyData> mesh = smoothed;
    if (reduction > 0.0 && method < 5) {
      vtkNew<vtkQuadricDecimation> decimate;
      decimate->SetInputData(smoothed);
      decimate->SetTargetReduction(reduction);
      decimate->VolumePreservationOn();  // keeps the enclosed volume within the 2 % budget
      decimate->Update();
      mesh = decimate->GetOutput();
    }
    auto s = to_label_surface(mesh, o);
    if (!s.ok()) return make_error(where, "label " + std::to_string(id) + ": " + s.error().what);
    s->voxels = out.voxels;
    s->voxel_volume = out.voxel_volume;
    s->decimator = method < 5 && reduction > 0.0 ? "quadric" : "none";
    if (check_surface(s->mesh).closed || method == kMethods - 1) return s;
  }
  return make_error(where, "label " + std::to_string(id) + ": unreachable");
}

namespace {

Result<LabelSurface> to_label_surface(vtkPolyData* mesh, const ExtractOptions& o) {
  LabelSurface out;
  vtkNew<vtkCleanPolyData> clean;  // merges coincident points left by decimation
  clean->SetInputData(mesh);
  clean->PointMergingOn();
  clean->SetTolerance(0.0);
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputConnection(clean->GetOutputPort());
  tri->PassLinesOff();
  tri->PassVertsOff();
  // Orient all triangles consistently outwards (flying edges on a padded binary image already
  // does; this makes it certain after decimation).
  vtkNew<vtkPolyDataNormals> orient;
  orient->SetInputConnection(tri->GetOutputPort());
  orient->SplittingOff();
  orient->ConsistencyOn();
  orient->AutoOrientNormalsOn();
  orient->ComputePointNormalsOff();
  orient->ComputeCellNormalsOff();

  vtkSmartPointer<vtkDataSetAlgorithm> uv;
  if (o.uv == UvMapping::kCylindrical) {
    auto cyl = vtkSmartPointer<vtkTextureMapToCylinder>::New();
    cyl->AutomaticCylinderGenerationOn();
    cyl->PreventSeamOn();
    uv = cyl;
  } else {
    auto plane = vtkSmartPointer<vtkTextureMapToPlane>::New();
    plane->AutomaticPlaneGenerationOn();
    uv = plane;
  }
  uv->SetInputConnection(orient->GetOutputPort());
  uv->Update();
  vtkDataSet* result = uv->GetOutput();
  auto* poly = vtkPolyData::SafeDownCast(result);
  if (poly == nullptr || poly->GetNumberOfPolys() == 0) {
    return make_error("", "decimation left no triangles");
  }

  const vtkIdType np = poly->GetNumberOfPoints();
  out.mesh.nodes.resize(static_cast<std::size_t>(np));
  double lo[3] = {1e30, 1e30, 1e30}, hi[3] = {-1e30, -1e30, -1e30};
  for (vtkIdType i = 0; i < np; ++i) {
    double p[3];
    poly->GetPoint(i, p);
    out.mesh.nodes[static_cast<std::size_t>(i)] = {p[0], p[1], p[2]};
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], p[d]);
      hi[d] = std::max(hi[d], p[d]);
    }
  }
  // VTK's maps give 0..1 over the structure (planar) or around and along it (cylindrical); the
  // texture repeats every texture_tile metres, so scale by the structure's size.
  const double size = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  const double repeats = std::max(1.0, std::round(size / o.texture_tile));
  vtkDataArray* tc = poly->GetPointData()->GetTCoords();
  out.uv.resize(static_cast<std::size_t>(np));
  for (vtkIdType i = 0; i < np; ++i) {
    double t[2] = {0.0, 0.0};
    if (tc != nullptr) tc->GetTuple(i, t);
    if (o.uv == UvMapping::kCylindrical) {
      out.uv[static_cast<std::size_t>(i)] = {t[0], t[1] * repeats};
    } else {
      out.uv[static_cast<std::size_t>(i)] = {t[0] * repeats, t[1] * repeats};
    }
  }
  vtkCellArray* polys = poly->GetPolys();
  vtkNew<vtkIdList> ids;
  polys->InitTraversal();
  while (polys->GetNextCell(ids) != 0) {
    if (ids->GetNumberOfIds() != 3) continue;
    Triangle t;
    for (int k = 0; k < 3; ++k) t.v[k] = static_cast<std::int32_t>(ids->GetId(k));
    out.mesh.triangles.push_back(t);
  }
  // Outward orientation: positive signed volume.
  double six_v = 0.0;
  for (const Triangle& t : out.mesh.triangles) {
    const Vec3& a = out.mesh.nodes[static_cast<std::size_t>(t.v[0])];
    six_v += dot(a, cross(out.mesh.nodes[static_cast<std::size_t>(t.v[1])],
                          out.mesh.nodes[static_cast<std::size_t>(t.v[2])]));
  }
  if (six_v < 0.0) {
    for (Triangle& t : out.mesh.triangles) std::swap(t.v[1], t.v[2]);
  }
  return out;
}

}  // namespace

Result<void> write_obj(const LabelSurface& s, const std::string& path, const std::string& name) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!f) return make_error(path, "cannot open the file for writing");
  std::fprintf(f.get(),
               "# %s: written by trocar asset build; units m, scene frame (docs/anatomy.md)\n",
               name.c_str());
  std::fprintf(f.get(), "o %s\n", name.c_str());
  for (const Vec3& p : s.mesh.nodes) std::fprintf(f.get(), "v %.7f %.7f %.7f\n", p.x, p.y, p.z);
  for (const auto& t : s.uv) std::fprintf(f.get(), "vt %.5f %.5f\n", t[0], t[1]);
  for (const Triangle& t : s.mesh.triangles) {
    std::fprintf(f.get(), "f %d/%d %d/%d %d/%d\n", t.v[0] + 1, t.v[0] + 1, t.v[1] + 1, t.v[1] + 1,
                 t.v[2] + 1, t.v[2] + 1);
  }
  if (std::ferror(f.get()) != 0) return make_error(path, "write error");
  return {};
}

}  // namespace trocar::assets
