// ScopeMask: see scope_mask.h. Three rings of points: the inner edge of the soft rim (transparent),
// the circle (opaque black) and a ring far outside the window (opaque black); quads between them.
#include "scope_mask.h"

#include <vtkCellArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkUnsignedCharArray.h>

#include <cmath>

namespace trocar::viewer::detail {

void ScopeMask::build(vtkRenderer* renderer) {
  points_ = vtkSmartPointer<vtkPoints>::New();
  points_->SetNumberOfPoints(3 * kSegments);
  auto colours = vtkSmartPointer<vtkUnsignedCharArray>::New();
  colours->SetNumberOfComponents(4);
  colours->SetNumberOfTuples(3 * kSegments);
  auto quads = vtkSmartPointer<vtkCellArray>::New();
  for (int ring = 0; ring < 3; ++ring)
    for (int k = 0; k < kSegments; ++k) {
      const unsigned char black[4] = {0, 0, 0, static_cast<unsigned char>(ring == 0 ? 0 : 255)};
      colours->SetTypedTuple(ring * kSegments + k, black);
      points_->SetPoint(ring * kSegments + k, 0.0, 0.0, 0.0);
    }
  for (int ring = 0; ring < 2; ++ring)
    for (int k = 0; k < kSegments; ++k) {
      const vtkIdType a = ring * kSegments + k, b = ring * kSegments + (k + 1) % kSegments;
      const vtkIdType quad[4] = {a, b, b + kSegments, a + kSegments};
      quads->InsertNextCell(4, quad);
    }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points_);
  poly->SetPolys(quads);
  poly->GetPointData()->SetScalars(colours);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper2D>::New();
  mapper->SetInputData(poly);
  mapper->SetColorModeToDirectScalars();
  actor_ = vtkSmartPointer<vtkActor2D>::New();
  actor_->SetMapper(mapper);
  renderer->AddActor2D(actor_);
}

void ScopeMask::place(double width, double height, double diameter) {
  constexpr double kTwoPi = 6.283185307179586;
  const double cx = 0.5 * width, cy = 0.5 * height, r = 0.5 * diameter;
  const double radii[3] = {r * (1.0 - kSoftEdge), r, 2.0 * (width + height)};
  for (int ring = 0; ring < 3; ++ring)
    for (int k = 0; k < kSegments; ++k) {
      const double a = kTwoPi * k / kSegments;
      points_->SetPoint(ring * kSegments + k, cx + radii[ring] * std::cos(a),
                        cy + radii[ring] * std::sin(a), 0.0);
    }
  points_->Modified();
}

}  // namespace trocar::viewer::detail
