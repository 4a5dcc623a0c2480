// A laparoscopic instrument as models: the insulated shaft (a dark cylinder of the real shaft
// radius), a short steel clevis at its end and two steel jaws (tapered boxes) hinged there. The
// jaws are rebuilt every frame from the snapshot's hinge, jaw tips and jaw plane, so they open and
// close with the instrument's jaw state; the port is a small blue sphere.
#pragma once

#include <vtkActor.h>
#include <vtkLineSource.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTubeFilter.h>

#include "trocar/render_snapshot.h"

namespace trocar::viewer::detail {

class InstrumentModel {
 public:
  /// Jaw cross-section at the hinge, in shaft radii: a half-jaw is kHingeWidth across the jaw plane
  /// normal and kHingeThickness deep from its grip face, so closed jaws continue the shaft's
  /// outline (a 5 mm grasper's jaws are 5 mm across); it tapers to kTipTaper of that at the tip.
  /// Never thinner than the engine's jaw capsules (2 jaw radii across, 1 deep).
  static constexpr double kHingeWidth = 1.8, kHingeThickness = 0.9, kTipTaper = 0.55;
  static constexpr double kClevisLength = 0.004;  // m, steel end of the shaft

  void build(vtkRenderer* renderer, const InstrumentSnapshot& s);
  void update(const InstrumentSnapshot& s);

 private:
  struct Tube {
    vtkSmartPointer<vtkLineSource> line;
    vtkSmartPointer<vtkTubeFilter> tube;
    vtkSmartPointer<vtkActor> actor;
  };
  struct Jaw {
    vtkSmartPointer<vtkPoints> points;
    vtkSmartPointer<vtkPolyData> poly;
    vtkSmartPointer<vtkActor> actor;
  };
  static Tube make_tube(vtkRenderer* renderer, const double rgb[3], double specular, double power);
  static Jaw make_jaw(vtkRenderer* renderer);
  static void set_jaw(Jaw& jaw, const InstrumentSnapshot& s, int k);

  Tube shaft_, clevis_;
  Jaw jaw_[2];
  vtkSmartPointer<vtkActor> port_;
};

}  // namespace trocar::viewer::detail
