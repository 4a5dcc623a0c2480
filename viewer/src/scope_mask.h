// The round image of a laparoscope: the rod lens shows a circle, black outside, with a soft dark
// rim where the lens vignettes. A 2D overlay drawn over the scene and under the HUD.
#pragma once

#include <vtkActor2D.h>
#include <vtkPoints.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

namespace trocar::viewer::detail {

class ScopeMask {
 public:
  /// Fraction of the circle's radius over which the image darkens into the black rim.
  static constexpr double kSoftEdge = 0.06;

  /// Adds the overlay to `renderer` (add it before the HUD, which draws on top).
  void build(vtkRenderer* renderer);
  /// Places the circle in a window of width x height pixels: centred, diameter = `diameter` px.
  void place(double width, double height, double diameter);

 private:
  static constexpr int kSegments = 256;  // polygon segments of the circle (sub-pixel at 4K)
  vtkSmartPointer<vtkPoints> points_;
  vtkSmartPointer<vtkActor2D> actor_;
};

}  // namespace trocar::viewer::detail
