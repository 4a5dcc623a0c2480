// Scheme names and the dispatch of parameterize() by the model's dimension (see parameterize.h).
#include "trocar/parameterize.h"

#include <algorithm>
#include <cmath>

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
