// unroll-spiral (Sec. 6.4.2, qualitative in the text): a mesh strip rolled into the spiral
// (6.105) r(beta) = R_t (1 - c beta) and released in free space (no gravity, no contact); the
// time until it is flat again, with preload (wang-ch4 constants, equilateral strip with flexion
// springs), with the same Hooke constants and P = 0 (the paper's comparison), and with the naive
// uniform-k baseline. The text gives no R_t, c or material;
// the values below are documented choices: polypropylene-like E = 1e8 Pa, h = 0.5 mm,
// rho = 900 kg/m^3, strip 0.19 m x ~0.035 m (20 x 5 nodes, a = 1 cm), R_t = 2 cm, c = 0.1 /rad
// (about 1.5 turns), node damping 2 /s, implicit Euler with dt = 1 ms for up to 4 s.
// Flatness = the end-to-end distance along the strip's length relative to its settled flat value; the
// times to reach 90% (the large-curvature stage, dominated by the Hooke constants) and 99.5% (the
// small-curvature stage, where only the preloads give a first-order bending moment) are
// reported.
// Reported rows only (the paper states only that the preloaded mesh unrolls much faster).
#include <cmath>
#include <string>

#include "trocar/bench/validation.h"
#include "trocar/mesh_builders.h"
#include "trocar/parameterize.h"
#include "trocar/static_solve.h"
#include "trocar/step.h"
#include "trocar/tissue_state.h"

namespace trocar::bench {
namespace {

constexpr double kRt = 0.02, kC = 0.1, kTmax = 4.0, kDt = 1e-3;

// Position on the spiral at arc length s from beta = 0 (outer end), by integrating
// ds = sqrt(r^2 + r'^2) dbeta with small steps.
Vec3 spiral_point(double s, double y) {
  double beta = 0.0, acc = 0.0;
  const double db = 1e-4;
  while (acc < s) {
    const double r = kRt * (1.0 - kC * beta);
    const double ds = std::sqrt(r * r + kRt * kC * kRt * kC) * db;
    if (acc + ds > s) {
      beta += db * (s - acc) / ds;
      break;
    }
    acc += ds;
    beta += db;
  }
  const double r = kRt * (1.0 - kC * beta);
  return Vec3{r * std::sin(beta), y, kRt - r * std::cos(beta)};
}

double extent(const TissueModel& m, const TissueState& st, std::int32_t a, std::int32_t b) {
  const Vec3 d = st.pos[static_cast<size_t>(b)] - st.pos[static_cast<size_t>(a)];
  (void)m;
  return std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
}

void run_unroll(std::vector<ValidationRow>& out) {
  Material mat;
  mat.name = "pp-mesh";
  mat.young_modulus = 1e8;
  mat.poisson_ratio = 1.0 / 3.0;
  mat.density = 900.0;
  mat.thickness = 5e-4;
  mat.damping_ratio = 2.0;
  EquilateralDef def;
  def.cols = 20;
  def.rows = 5;
  def.spacing = 0.01;
  def.flexion = true;
  // passes: the Ch. 4 model (k1, k2 > 0 with preload), the same k without preload (the paper's
  // comparison), and the naive uniform-k model (much larger k, no preload)
  double times_out[3] = {-1, -1, -1}, t90_out[3] = {-1, -1, -1};
  const char* labels[3] = {"wang-ch4", "wang-ch4-no-preload", "naive"};
  for (int pass = 0; pass < 3; ++pass) {
    auto model = build_equilateral(def);
    if (!model) {
      out.push_back(make_row("unroll-spiral", "-", "build", 0, 1, 0, true, model.error().message()));
      return;
    }
    const Scheme sch = pass == 2 ? Scheme::kNaive : Scheme::kWangCh4;
    auto rep = parameterize(*model, mat, sch);
    if (!rep) {
      out.push_back(make_row("unroll-spiral", labels[pass], "parameterize", 0, 1, 0, true,
                             rep.error().message()));
      return;
    }
    if (pass == 1)
      for (auto& p : model->spring_preload) p = 0.0;
    // end nodes of the middle row: the strip's length
    const std::int32_t row = def.rows / 2;
    const std::int32_t a = row * def.cols, b = row * def.cols + def.cols - 1;
    TissueState st = make_rest_state(*model);
    StepInputs in;
    in.gravity = Vec3{0, 0, 0};
    // the flat reference is the model's own settled flat state: preloaded free edges contract
    // (Ch. 4/5 boundary effect; by U/2 for the Ch. 4 end springs), so the rest length is not it
    solve_static(*model, st, in);
    const double rest_len = extent(*model, st, a, b);
    double xmin = 1e300;
    for (const auto& p : model->node_rest_pos) xmin = std::min(xmin, p.x);
    for (std::int32_t i = 0; i < model->node_count(); ++i) {
      const Vec3& p = model->node_rest_pos[static_cast<size_t>(i)];
      st.pos[static_cast<size_t>(i)] = spiral_point(p.x - xmin, p.y);
    }
    StepSettings ss;
    ss.integrator = Integrator::kImplicitEuler;
    ss.dt = kDt;
    StepWorkspace ws;
    const double start_len = extent(*model, st, a, b);
    double t = 0.0, t90 = -1.0, t995 = -1.0;
    bool bad = false;
    while (t < kTmax) {
      const auto r = step(*model, st, in, ss, ws);
      t += kDt;
      if (r.flags & kStepNonFinite) {
        bad = true;
        break;
      }
      const double f = extent(*model, st, a, b) / rest_len;
      if (t90 < 0.0 && f >= 0.9) t90 = t;
      if (f >= 0.995) {
        t995 = t;
        break;
      }
    }
    const double final_len = extent(*model, st, a, b);
    times_out[pass] = t995;
    t90_out[pass] = t90;
    const std::string start = "start " + std::to_string(start_len / rest_len).substr(0, 5) +
                              " of rest length";
    out.push_back(make_row("unroll-spiral", labels[pass], "time to 90% length s",
                           t90 > 0.0 ? t90 : kTmax, 0.0, 0.0, false,
                           bad ? "NON-FINITE state" : (t90 > 0.0 ? start : "not reached")));
    out.push_back(make_row("unroll-spiral", labels[pass], "time to 99.5% length s",
                           t995 > 0.0 ? t995 : kTmax, 0.0, 0.0, false,
                           t995 > 0.0 ? "" : "not flat by 4 s (reached " +
                                                 std::to_string(final_len / rest_len).substr(0, 6) +
                                                 ")"));
  }
  if (t90_out[0] > 0.0 && t90_out[1] > 0.0)
    out.push_back(make_row("unroll-spiral", "wang-ch4", "90% speed-up vs same k, no preload",
                           t90_out[1] / t90_out[0], 0.0, 0.0, false, ""));
  if (times_out[0] > 0.0)
    out.push_back(make_row("unroll-spiral", "wang-ch4", "99.5% speed-up vs same k, no preload",
                           times_out[1] > 0.0 ? times_out[1] / times_out[0] : kTmax / times_out[0],
                           0.0, 0.0, false,
                           times_out[1] > 0.0 ? "" : "lower bound: no-preload not flat by 4 s"));
}

ValidationCaseRegistration reg{{"unroll-spiral",
                                "Sec. 6.4.2 rolled strip released from a spiral: time to flatten "
                                "with and without preload",
                                &run_unroll, true}};

}  // namespace
}  // namespace trocar::bench
