// Scheme names and the dispatch of parameterize() by the model's dimension (see parameterize.h).
#include "trocar/parameterize.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include <Eigen/Dense>

#include "trocar/param_1d2d.h"
#include "trocar/param_3d.h"

namespace trocar {

namespace {

struct SchemeEntry {
  Scheme scheme;
  const char* name;
};
constexpr SchemeEntry kSchemes[] = {
    {Scheme::kNaive, "naive"},
    {Scheme::kVanGelder, "vangelder"},
    {Scheme::kWangCh4, "wang-ch4"},
    {Scheme::kWangCh5, "wang-ch5"},
    {Scheme::kWangCh5Printed, "wang-ch5-printed"},
    {Scheme::kWangCh6, "wang-ch6"},
    {Scheme::kWangCh7, "wang-ch7"},
    {Scheme::kWangCh7Printed, "wang-ch7-printed"},
    {Scheme::kBccUniform, "bcc-uniform"},
};

enum class Dimension { k1D, k2D, k3D };

// 1D: every node on one line parallel to x (y and z constant); 2D: z constant (flat sheet);
// otherwise, or with tetrahedra, 3D. Tolerance relative to the model's extent.
Dimension model_dimension(const TissueModel& model) {
  if (!model.tetrahedra.empty()) return Dimension::k3D;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (const Vec3& p : model.node_rest_pos) {
    const double c[3] = {p.x, p.y, p.z};
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], c[d]);
      hi[d] = std::max(hi[d], c[d]);
    }
  }
  const double size = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-300});
  const double tol = 1e-9 * size;
  const bool flat_y = hi[1] - lo[1] <= tol, flat_z = hi[2] - lo[2] <= tol;
  if (flat_y && flat_z) return Dimension::k1D;
  if (flat_z) return Dimension::k2D;
  return Dimension::k3D;
}

constexpr double kPi = 3.14159265358979323846;

// A closed triangle surface (every edge shared by two triangles) is a solid's skin, not a sheet.
bool is_closed_surface(const TissueModel& model) {
  std::map<std::pair<std::int32_t, std::int32_t>, int> edges;
  for (const Triangle& t : model.surface_triangles)
    for (int e = 0; e < 3; ++e) {
      const std::int32_t a = t.v[e], b = t.v[(e + 1) % 3];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  for (const auto& [edge, count] : edges)
    if (count != 2) return false;
  return !edges.empty();
}

// A gently curved open sheet (the peritoneum draped over the inguinal region) with a 2D scheme.
// Reading: the thesis's plate formulas (Ch. 5) hold for a flat sheet; a sheet whose slopes are
// small is parameterized in its mean plane (the node positions projected onto the plane through
// the centroid normal to the mean triangle normal), and the springs (including any the scheme
// adds) keep those stiffnesses, preloads and masses with their rest lengths measured in 3D. The error in k is of the order of
// the squared slope (1 - cos), so sheets steeper than 45 degrees anywhere, or folding over the
// plane, are refused.
Result<ParameterizationReport> parameterize_curved_sheet(TissueModel& model, const Material& material,
                                                         Scheme scheme, const ParameterizationOptions& options) {
  const std::string where = model.name.empty() ? std::string("tissue") : "tissue '" + model.name + "'";
  const std::size_t n = model.node_rest_pos.size();
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Vec3& p : model.node_rest_pos) c += Eigen::Vector3d(p.x, p.y, p.z);
  c /= static_cast<double>(n);
  // the mean plane's normal: the area-weighted mean of the triangle normals (for a height field
  // this is its "up", where a least-squares plane would tilt towards a high side)
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (const Triangle& t : model.surface_triangles) {
    const Vec3 &a = model.node_rest_pos[static_cast<std::size_t>(t.v[0])],
               &b = model.node_rest_pos[static_cast<std::size_t>(t.v[1])],
               &q = model.node_rest_pos[static_cast<std::size_t>(t.v[2])];
    normal += Eigen::Vector3d(b.x - a.x, b.y - a.y, b.z - a.z).cross(Eigen::Vector3d(q.x - a.x, q.y - a.y, q.z - a.z));
  }
  if (normal.norm() <= 0.0) return make_error(where, "the sheet has no mean plane (its triangles cancel)");
  normal.normalize();
  const Eigen::Vector3d seed = std::fabs(normal.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = (seed - seed.dot(normal) * normal).normalized(), e2 = normal.cross(e1);
  TissueModel flat = model;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = model.node_rest_pos[i];
    const Eigen::Vector3d d = Eigen::Vector3d(p.x, p.y, p.z) - c;
    flat.node_rest_pos[i] = Vec3{d.dot(e1), d.dot(e2), 0.0};
  }
  // every triangle keeps its orientation in the plane and is no steeper than 45 degrees
  double steepest = 0.0;  // rad
  int sign = 0;
  for (const Triangle& t : model.surface_triangles) {
    const Vec3 &a = model.node_rest_pos[static_cast<std::size_t>(t.v[0])],
               &b = model.node_rest_pos[static_cast<std::size_t>(t.v[1])],
               &q = model.node_rest_pos[static_cast<std::size_t>(t.v[2])];
    const Eigen::Vector3d u(b.x - a.x, b.y - a.y, b.z - a.z), w(q.x - a.x, q.y - a.y, q.z - a.z);
    const Eigen::Vector3d nt = u.cross(w);
    if (nt.norm() <= 0.0) return make_error(where, "the sheet has a degenerate triangle");
    const double cosang = nt.dot(normal) / nt.norm();
    const int s = cosang > 0.0 ? 1 : -1;
    if (sign == 0) sign = s;
    if (s != sign || std::fabs(cosang) < std::cos(kPi / 4.0))
      return make_error(where, "the curved sheet folds or is steeper than 45 degrees over its mean plane; "
                               "mesh it as a volume (tetrahedra) instead");
    steepest = std::max(steepest, std::acos(std::min(1.0, std::fabs(cosang))));
  }
  auto rep = parameterize_2d(flat, material, scheme, options);
  if (!rep.ok()) return rep.error();
  // the flat model may have gained springs (flexion springs across interior edges): take it whole
  // and put the 3D rest positions back
  std::vector<Vec3> rest = std::move(model.node_rest_pos);
  model = std::move(flat);
  model.node_rest_pos = std::move(rest);
  for (std::size_t s = 0; s < model.spring_nodes.size(); ++s) {
    const SpringEnds& e = model.spring_nodes[s];
    model.spring_rest_length[s] = norm(model.node_rest_pos[static_cast<std::size_t>(e.b)] -
                                       model.node_rest_pos[static_cast<std::size_t>(e.a)]);
  }
  char note[160];
  std::snprintf(note, sizeof note,
                "curved sheet parameterized in its mean plane (steepest triangle %.0f degrees; error in k "
                "of order %.0f %%)",
                steepest * 180.0 / kPi, 100.0 * (1.0 - std::cos(steepest)));
  rep->warnings.emplace_back(note);
  return rep;
}

}  // namespace

const char* scheme_name(Scheme scheme) {
  for (const auto& e : kSchemes)
    if (e.scheme == scheme) return e.name;
  return "unknown";
}

bool parse_scheme(const std::string& name, Scheme* out) {
  for (const auto& e : kSchemes)
    if (name == e.name) {
      if (out) *out = e.scheme;
      return true;
    }
  return false;
}

Result<ParameterizationReport> parameterize(TissueModel& model, const Material& material,
                                            Scheme scheme,
                                            const ParameterizationOptions& options) {
  const std::string where = model.name.empty() ? std::string("parameterize") : model.name;
  if (auto v = validate_material(material); !v) return make_error(where, v.error().message());
  if (model.node_count() < 2 || model.spring_count() < 1)
    return make_error(where, "model has no springs to parameterize");
  const struct {
    const char* name;
    double value;
  } weights[] = {{"stretch_weight", options.stretch_weight},
                 {"bend_weight", options.bend_weight},
                 {"prestress_weight", options.prestress_weight},
                 {"isotropy_weight", options.isotropy_weight}};
  for (const auto& w : weights)
    if (!std::isfinite(w.value) || w.value < 0.0)
      return make_error(where, std::string("parameterization option ") + w.name + " = " +
                                   std::to_string(w.value) + " must be finite and >= 0");
  model.conform_arrays();
  if (model.tetrahedra.empty() && !model.surface_triangles.empty() &&
      model_dimension(model) == Dimension::k3D && !is_closed_surface(model))
    return parameterize_curved_sheet(model, material, scheme, options);
  switch (model_dimension(model)) {
    case Dimension::k1D:
      return parameterize_1d(model, material, scheme, options);
    case Dimension::k2D:
      return parameterize_2d(model, material, scheme, options);
    case Dimension::k3D:
      return parameterize_3d(model, material, scheme, options);
  }
  return make_error(where, "unreachable");
}

}  // namespace trocar
