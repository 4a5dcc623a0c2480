// InstrumentModel: see instrument_model.h.
#include "instrument_model.h"

#include <vtkCellArray.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkSphereSource.h>

#include <algorithm>

#include "trocar/viewer/view_renderer.h"

namespace trocar::viewer::detail {

namespace {

constexpr double kPortRadius = 0.004;  // m, drawn port size

Vec3 unit(const Vec3& v, const Vec3& fallback) {
  const double n = norm(v);
  return n > 1e-12 ? (1.0 / n) * v : fallback;
}

}  // namespace

InstrumentModel::Tube InstrumentModel::make_tube(vtkRenderer* renderer, const double rgb[3],
                                                 double specular, double power) {
  Tube t;
  t.line = vtkSmartPointer<vtkLineSource>::New();
  t.tube = vtkSmartPointer<vtkTubeFilter>::New();
  t.tube->SetInputConnection(t.line->GetOutputPort());
  t.tube->SetNumberOfSides(32);
  t.tube->CappingOn();
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(t.tube->GetOutputPort());
  t.actor = vtkSmartPointer<vtkActor>::New();
  t.actor->SetMapper(mapper);
  vtkProperty* p = t.actor->GetProperty();
  p->SetColor(rgb[0], rgb[1], rgb[2]);
  p->SetSpecular(specular);
  p->SetSpecularPower(power);
  p->SetInterpolationToGouraud();
  renderer->AddActor(t.actor);
  return t;
}

InstrumentModel::Jaw InstrumentModel::make_jaw(vtkRenderer* renderer) {
  Jaw j;
  j.points = vtkSmartPointer<vtkPoints>::New();
  j.points->SetDataTypeToDouble();
  j.points->SetNumberOfPoints(8);
  for (vtkIdType i = 0; i < 8; ++i) j.points->SetPoint(i, 0.0, 0.0, 0.0);
  // corners: 0-3 at the hinge, 4-7 at the tip; within each, (grip, -w), (grip, +w), (back, +w),
  // (back, -w)
  static const vtkIdType faces[6][4] = {{0, 1, 2, 3}, {4, 7, 6, 5}, {0, 4, 5, 1},
                                        {1, 5, 6, 2}, {2, 6, 7, 3}, {3, 7, 4, 0}};
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  for (const auto& f : faces) cells->InsertNextCell(4, f);
  j.poly = vtkSmartPointer<vtkPolyData>::New();
  j.poly->SetPoints(j.points);
  j.poly->SetPolys(cells);
  auto normals = vtkSmartPointer<vtkPolyDataNormals>::New();
  normals->SetInputData(j.poly);
  normals->SplittingOn();  // flat faces with sharp edges: machined steel
  normals->SetFeatureAngle(30.0);
  normals->ConsistencyOn();
  normals->AutoOrientNormalsOn();  // outward, whichever way the jaw frame turns
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(normals->GetOutputPort());
  j.actor = vtkSmartPointer<vtkActor>::New();
  j.actor->SetMapper(mapper);
  vtkProperty* p = j.actor->GetProperty();
  p->SetColor(ViewColours::jaw[0], ViewColours::jaw[1], ViewColours::jaw[2]);
  p->SetAmbient(0.1);
  p->SetDiffuse(0.6);
  p->SetSpecular(0.9);
  p->SetSpecularPower(50.0);
  renderer->AddActor(j.actor);
  return j;
}

void InstrumentModel::set_jaw(Jaw& jaw, const InstrumentSnapshot& s, int k) {
  const Vec3 shaft_axis = unit(s.hinge - s.handle, Vec3{0.0, 0.0, -1.0});
  const Vec3 a = unit(s.jaw_tip[k] - s.hinge, shaft_axis);       // along the jaw
  const Vec3 n = unit(s.jaw_plane_normal, Vec3{0.0, 0.0, 1.0});  // across it
  // away from the other jaw: jaw 0 opens towards +cross(n, axis), jaw 1 towards the opposite
  const Vec3 out = (k == 0 ? 1.0 : -1.0) * unit(cross(n, a), Vec3{1.0, 0.0, 0.0});
  const double length = std::max(norm(s.jaw_tip[k] - s.hinge), 1e-4);
  const double width = std::max(kHingeWidth * s.shaft_radius, 2.0 * s.jaw_radius);
  const double depth = std::max(kHingeThickness * s.shaft_radius, s.jaw_radius);
  for (int end = 0; end < 2; ++end) {
    const Vec3 c = s.hinge + (end == 0 ? 0.0 : length) * a;
    const double taper = end == 0 ? 1.0 : kTipTaper;
    const double hw = 0.5 * width * taper, t = depth * taper;
    const Vec3 corner[4] = {c - hw * n, c + hw * n, c + hw * n + t * out, c - hw * n + t * out};
    for (int i = 0; i < 4; ++i)
      jaw.points->SetPoint(4 * end + i, corner[i].x, corner[i].y, corner[i].z);
  }
  jaw.points->Modified();
  jaw.poly->Modified();
}

void InstrumentModel::build(vtkRenderer* renderer, const InstrumentSnapshot& s) {
  // the shaft's black insulation (dull, a broad sheen) and the bare steel clevis (bright, tight)
  shaft_ = make_tube(renderer, ViewColours::shaft, 0.5, 20.0);
  clevis_ = make_tube(renderer, ViewColours::jaw, 0.9, 50.0);
  for (Jaw& j : jaw_) j = make_jaw(renderer);
  auto ball = vtkSmartPointer<vtkSphereSource>::New();
  ball->SetRadius(kPortRadius);
  ball->SetThetaResolution(24);
  ball->SetPhiResolution(12);
  ball->SetCenter(s.port.x, s.port.y, s.port.z);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(ball->GetOutputPort());
  port_ = vtkSmartPointer<vtkActor>::New();
  port_->SetMapper(mapper);
  port_->GetProperty()->SetColor(ViewColours::port[0], ViewColours::port[1], ViewColours::port[2]);
  renderer->AddActor(port_);
}

void InstrumentModel::update(const InstrumentSnapshot& s) {
  const Vec3 axis = unit(s.hinge - s.handle, Vec3{0.0, 0.0, -1.0});
  const double clevis = std::min(kClevisLength, 0.5 * norm(s.hinge - s.handle));
  const Vec3 sleeve_end = s.hinge - clevis * axis;
  const double r = std::max(s.shaft_radius, 1e-5);
  shaft_.line->SetPoint1(s.handle.x, s.handle.y, s.handle.z);
  shaft_.line->SetPoint2(sleeve_end.x, sleeve_end.y, sleeve_end.z);
  shaft_.tube->SetRadius(r);
  clevis_.line->SetPoint1(sleeve_end.x, sleeve_end.y, sleeve_end.z);
  clevis_.line->SetPoint2(s.hinge.x, s.hinge.y, s.hinge.z);
  clevis_.tube->SetRadius(0.9 * r);  // the steel end is slightly thinner than the insulation
  for (int k = 0; k < 2; ++k) set_jaw(jaw_[k], s, k);
}

}  // namespace trocar::viewer::detail
