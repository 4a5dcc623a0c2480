// Scripted trainee populations: see population.h.
#include "trocar/session/population.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace trocar::session {

namespace {

constexpr double kJawOpenAngle = 0.5236;  // rad, as the session's keyframe jaw "open"
constexpr double kPi = 3.14159265358979323846;

// Deterministic normal deviates on every platform (std::normal_distribution is not specified
// bit for bit).
class Rng {
 public:
  Rng(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
    std::seed_seq seq{static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(a >> 32), static_cast<std::uint32_t>(b),
                      static_cast<std::uint32_t>(b >> 32), static_cast<std::uint32_t>(c)};
    g_.seed(seq);
  }
  double uniform() { return (static_cast<double>(g_() >> 11) + 0.5) * (1.0 / 9007199254740992.0); }
  double normal() {
    const double u1 = uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }
  double exponential(double mean) { return mean > 0 ? -mean * std::log(uniform()) : 0.0; }
  bool chance(double p) { return uniform() < p; }
  Vec3 normal3(double sd) { return Vec3{sd * normal(), sd * normal(), sd * normal()}; }

 private:
  std::mt19937_64 g_;
};

struct Key {
  double dt;       // s after the previous key
  Vec3 tip;
  bool closed;
};

}  // namespace

std::optional<Skill> skill_from_name(std::string_view name) {
  if (name == "expert") return Skill::Expert;
  if (name == "intermediate") return Skill::Intermediate;
  if (name == "novice") return Skill::Novice;
  return std::nullopt;
}

const char* skill_name(Skill s) {
  switch (s) {
    case Skill::Expert: return "expert";
    case Skill::Intermediate: return "intermediate";
    case Skill::Novice: return "novice";
  }
  return "?";
}

const SkillParams& skill_params(Skill s) {
  //                                 time  path   detour        tremor          grasp   miss  over  press        hes.  trait
  static const SkillParams expert{1.00, 0.0015, 0.05, 0.004, 0.00010, 10.0, 0.0003, 0.03, 0.00, 0.00, 0.000, 0.10, 0.10};
  static const SkillParams inter{1.45, 0.0050, 0.40, 0.010, 0.00040, 9.0, 0.0006, 0.25, 0.10, 0.20, 0.003, 0.60, 0.15};
  static const SkillParams novice{2.00, 0.0100, 0.80, 0.018, 0.00090, 8.0, 0.0010, 0.55, 0.22, 0.60, 0.006, 1.40, 0.20};
  switch (s) {
    case Skill::Expert: return expert;
    case Skill::Intermediate: return inter;
    case Skill::Novice: return novice;
  }
  return expert;
}

Trainee draw_trainee(Skill skill, std::uint64_t seed) {
  Trainee t;
  t.skill = skill;
  t.seed = seed;
  const SkillParams& g = skill_params(skill);
  Rng r(seed, 0x7261696eull, static_cast<std::uint64_t>(skill) + 1);  // "rain": trait stream
  auto ln = [&](double mean) { return mean * std::exp(g.trait_sd * r.normal()); };
  auto prob = [&](double p) { return std::clamp(ln(p), 0.0, 0.95); };
  SkillParams& x = t.traits;
  x = g;
  x.time_scale = std::max(0.7, ln(g.time_scale));
  x.path_sd = ln(g.path_sd);
  x.detour_prob = prob(g.detour_prob);
  x.detour_sd = ln(g.detour_sd);
  x.tremor_amp = ln(g.tremor_amp);
  x.tremor_hz = g.tremor_hz * std::exp(0.1 * r.normal());
  x.grasp_sd = ln(g.grasp_sd);
  x.miss_prob = prob(g.miss_prob);
  x.overshoot = g.overshoot > 0 ? ln(g.overshoot) : 0.0;
  x.press_prob = prob(g.press_prob);
  x.press_depth = ln(g.press_depth);
  x.hesitation = ln(g.hesitation);
  return t;
}

const lua::TrajectoryDef* population_template(const lua::Scenario& s) {
  if (const lua::TrajectoryDef* t = s.find_trajectory("expert")) return t;
  return s.trajectories.empty() ? nullptr : &s.trajectories.front();
}

Result<std::vector<haptics::Keyframe>> synthesize_attempt(const Trainee& trainee, const lua::TrajectoryDef& tmpl,
                                                          int attempt) {
  const auto& K = tmpl.keys;
  const std::string where = "population template '" + tmpl.name + "'";
  if (K.size() < 3) return make_error(where, "needs at least 3 keyframes (a CSV trajectory cannot be a template)");
  std::size_t g = K.size();  // first closed key: the grasp
  for (std::size_t i = 0; i < K.size(); ++i)
    if (K[i].jaw_closed) {
      g = i;
      break;
    }
  if (g == K.size() || g == 0) return make_error(where, "has no grasp (a key with closed jaws after the first)");
  std::size_t rel = K.size();  // first open key after the grasp: the release
  for (std::size_t i = g + 1; i < K.size(); ++i)
    if (!K[i].jaw_closed) {
      rel = i;
      break;
    }
  const SkillParams& x = trainee.traits;
  Rng r(trainee.seed, static_cast<std::uint64_t>(attempt) + 1, static_cast<std::uint64_t>(trainee.skill) + 11);
  const Vec3 grasp = K[g].tip + r.normal3(x.grasp_sd);
  const double tscale_attempt = x.time_scale * std::exp(0.06 * r.normal());
  auto dur = [&](double template_dt) { return std::max(0.05, template_dt * tscale_attempt * std::exp(0.08 * r.normal())); };

  std::vector<Key> keys;
  keys.push_back({0.0, K[0].tip, K[0].jaw_closed});
  auto add_move = [&](double dt, const Vec3& to, bool closed) {
    const Vec3 from = keys.back().tip;
    if (norm(to - from) > 0.01 && r.chance(x.detour_prob)) {  // a detour half way
      const Vec3 mid = (from + to) * 0.5 + r.normal3(x.detour_sd);
      keys.push_back({dt * 0.5, mid, keys.back().closed});
      keys.push_back({dt * 0.5, to, closed});
    } else {
      keys.push_back({dt, to, closed});
    }
  };
  auto pause = [&]() {
    const double p = r.exponential(x.hesitation);
    if (p > 0.02) keys.push_back({p, keys.back().tip, keys.back().closed});
  };
  // approach keys before the grasp point (K[1] .. K[g-2]), with path error
  for (std::size_t i = 1; i + 1 < g; ++i) add_move(dur(K[i].t - K[i - 1].t), K[i].tip + r.normal3(x.path_sd), false);
  const double t_before_grasp_point = K[g - 1].t - (g >= 2 ? K[g - 2].t : 0.0);
  // presses into the tissue below the target region before grasping (wrong tissue, penetration)
  if (r.chance(x.press_prob)) {
    const Vec3 above = grasp + Vec3{0.0, 0.012, 0.004} + r.normal3(x.path_sd);
    add_move(dur(0.6), above, false);
    const double depth = x.press_depth * std::exp(0.2 * r.normal());
    keys.push_back({dur(0.4), Vec3{above.x, above.y, -depth}, false});
    keys.push_back({dur(0.3) + r.exponential(0.3), Vec3{above.x, above.y, -depth}, false});
    keys.push_back({dur(0.4), above, false});
  }
  // grasp attempts that close on nothing: short of the edge and a little high
  for (int m = 0; m < 3 && r.chance(x.miss_prob); ++m) {
    const Vec3 miss = grasp + Vec3{0.0, 0.008 + 0.004 * r.uniform(), 0.005 + 0.003 * r.uniform()};
    add_move(dur(t_before_grasp_point), miss, false);
    keys.push_back({0.25, miss, true});
    keys.push_back({0.3, miss, true});
    keys.push_back({0.25, miss, false});
    pause();
  }
  add_move(dur(t_before_grasp_point), grasp, false);
  pause();
  keys.push_back({std::max(0.2, dur(K[g].t - K[g - 1].t)), grasp, true});
  // retraction: template displacements from the grasp point, with a transient overshoot of the
  // final retraction and a smaller static error
  const Vec3 tgrasp = K[g].tip;
  const double over = x.overshoot > 0 ? std::max(0.0, x.overshoot * std::exp(0.25 * r.normal())) : 0.0;
  const std::size_t end_closed = rel == K.size() ? K.size() : rel;
  // the hold: the last closed keys at the same place keep their template duration (not scaled)
  for (std::size_t i = g + 1; i < end_closed; ++i) {
    const Vec3 d = K[i].tip - tgrasp;
    const bool is_hold = norm(K[i].tip - K[i - 1].tip) < 1e-6;
    if (is_hold) {
      keys.push_back({K[i].t - K[i - 1].t + r.exponential(0.2 * x.hesitation), keys.back().tip, true});
      continue;
    }
    const bool last_move = i + 1 < end_closed && norm(K[i + 1].tip - K[i].tip) < 1e-6;
    const double dt = dur(K[i].t - K[i - 1].t);
    if (last_move && over > 0.02) {
      keys.push_back({dt * 0.8, grasp + d * (1.0 + over), true});
      keys.push_back({dt * 0.6, grasp + d * (1.0 + 0.25 * over) + r.normal3(0.3 * x.path_sd), true});
    } else {
      keys.push_back({dt, grasp + d + r.normal3(0.5 * x.path_sd), true});
    }
  }
  // release and withdrawal
  if (rel < K.size()) {
    pause();
    keys.push_back({std::max(0.15, dur(K[rel].t - K[rel - 1].t)), keys.back().tip, false});
    for (std::size_t i = rel + 1; i < K.size(); ++i) add_move(dur(K[i].t - K[i - 1].t), K[i].tip + r.normal3(x.path_sd), K[i].jaw_closed);
  }

  // base keyframes, then tremor on a dense grid through the base spline
  std::vector<haptics::Keyframe> base;
  double t = 0.0;
  for (const Key& k : keys) {
    t += k.dt;
    haptics::Keyframe f;
    f.t = base.empty() ? 0.0 : t;
    f.position = k.tip;
    f.jaw_angle = k.closed ? 0.0 : kJawOpenAngle;
    f.buttons = k.closed ? haptics::kButtonJawClose : 0u;
    base.push_back(f);
  }
  if (auto v = haptics::validate_keyframes(base, where); !v.ok()) return v.error();
  if (!(x.tremor_amp > 0 && x.tremor_hz > 0)) return base;
  haptics::ScriptedDevice spline(base, "population");
  const double h = 1.0 / (4.0 * x.tremor_hz);
  const Vec3 phase{2 * kPi * r.uniform(), 2 * kPi * r.uniform(), 2 * kPi * r.uniform()};
  const double amp = x.tremor_amp * std::exp(0.1 * r.normal());
  std::vector<haptics::Keyframe> out;
  std::size_t bi = 0;
  const double T = base.back().t;
  for (double tt = 0.0; tt < T + 0.5 * h; tt += h) {
    const double tc = std::min(tt, T);
    haptics::DeviceInput in;
    (void)spline.read(tc, &in);
    while (bi + 1 < base.size() && base[bi + 1].t <= tc + 1e-12) ++bi;
    haptics::Keyframe f = base[bi];
    f.t = tc;
    const double w = 2 * kPi * x.tremor_hz * tc;
    f.position = in.position + amp * Vec3{std::sin(w + phase.x), std::sin(w + phase.y), std::sin(w + phase.z)};
    if (!out.empty() && f.t <= out.back().t) continue;
    out.push_back(f);
  }
  // every jaw change of the base lands exactly on its time
  std::vector<haptics::Keyframe> merged;
  std::size_t oi = 0;
  for (std::size_t i = 0; i < base.size(); ++i) {
    const bool change = i > 0 && base[i].buttons != base[i - 1].buttons;
    if (!change) continue;
    while (oi < out.size() && out[oi].t < base[i].t - 1e-9) merged.push_back(out[oi++]);
    while (oi < out.size() && out[oi].t <= base[i].t + 1e-9) ++oi;
    haptics::DeviceInput in;
    (void)spline.read(base[i].t, &in);
    haptics::Keyframe f = base[i];
    f.position = in.position;
    merged.push_back(f);
  }
  while (oi < out.size()) merged.push_back(out[oi++]);
  if (auto v = haptics::validate_keyframes(merged, where); !v.ok()) return v.error();
  return merged;
}

}  // namespace trocar::session
