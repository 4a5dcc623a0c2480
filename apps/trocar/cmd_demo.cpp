// trocar demo: a headless engine demonstration. A preloaded MSD sheet (Wang Ch. 5 constants,
// implicit Euler) falls onto a soft tissue block (Ch. 7 constants, symplectic Euler) and settles.
// Prints a progress line per simulated second and a summary. Contact between the two is a simple
// penalty against the block's deforming top surface (bilinear over its top node grid), written
// here for the demo; instrument contact in scenes goes through Bullet (trocar/world.h).
// The penalty acts on the sheet as an attachment spring to the surface point below it, so the
// implicit integrator treats it implicitly (an explicit penalty of this stiffness on nodes this
// light would add energy at a 1 ms step); the block receives the reaction as external forces.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "args.h"
#include "command.h"
#include "trocar/energy.h"
#include "trocar/mesh_builders.h"
#include "trocar/parameterize.h"
#include "trocar/step.h"

namespace trocar::app {
namespace {

struct Body {
  TissueModel model;
  TissueState state;
  StepSettings settings;
  StepWorkspace workspace;
};

// Top-surface lookup of the block: the top layer of a cubic lattice is an (nx x ny) grid.
struct BlockTop {
  int nx = 0, ny = 0;
  double x0 = 0, y0 = 0, spacing = 0;
  std::vector<int> node;  // (nx*ny) node index of the top node at grid (i, j)
};

int run_demo(const std::vector<std::string>& argv) {
  Args args("demo", {"--quiet"}, {"--seconds"});
  if (!args.parse(argv)) return usage_error("demo", args.error());
  double seconds = 3.0;
  if (!args.get_double("--seconds", 3.0, &seconds) || !(seconds > 0.0) || seconds > 600.0)
    return usage_error("demo", args.error().empty() ? "--seconds must be in (0, 600]" : args.error());
  if (!args.positional().empty()) return usage_error("demo", "unexpected argument '" + args.positional()[0] + "'");
  const bool quiet = args.has("--quiet");

  // the block: 0.15 x 0.15 x 0.045 m of soft tissue, bottom face fixed
  const double a = 0.015;  // m, lattice spacing
  CubicLatticeDef bdef;
  bdef.nx = 11;
  bdef.ny = 11;
  bdef.nz = 4;
  bdef.spacing = a;
  auto block_mesh = build_cubic_lattice(bdef);
  if (!block_mesh) {
    std::fprintf(stderr, "trocar demo: %s\n", block_mesh.error().message().c_str());
    return kExitFailure;
  }
  Body block;
  block.model = std::move(block_mesh.value());
  block.model.name = "block";
  Material tissue{"abdominal-wall", 2.0e4, 0.45, 1050.0, 0.0, 20.0, 0.0};
  auto brep = parameterize(block.model, tissue, Scheme::kWangCh7);
  if (!brep) {
    std::fprintf(stderr, "trocar demo: %s\n", brep.error().message().c_str());
    return kExitFailure;
  }
  const double top_z = (bdef.nz - 1) * a;
  BlockTop top;
  top.nx = bdef.nx;
  top.ny = bdef.ny;
  top.spacing = a;
  top.node.assign(static_cast<std::size_t>(top.nx * top.ny), -1);
  for (int i = 0; i < block.model.node_count(); ++i) {
    const Vec3& p = block.model.node_rest_pos[static_cast<std::size_t>(i)];
    if (p.z < 1e-9) block.model.node_kind[static_cast<std::size_t>(i)] = NodeKind::kPinned;
    if (std::abs(p.z - top_z) < 1e-9) {
      const int gi = static_cast<int>(std::lround(p.x / a)), gj = static_cast<int>(std::lround(p.y / a));
      top.node[static_cast<std::size_t>(gj * top.nx + gi)] = i;
    }
  }
  block.state = make_rest_state(block.model);
  block.settings.integrator = Integrator::kSymplecticEuler;
  block.settings.dt = 1e-3;
  block.settings.substeps = 2;

  // the sheet: 0.10 x 0.10 m, 1 mm thick, 5 cm above the block, preloaded Ch. 5 constants
  GridDef sdef;
  sdef.nx = sdef.ny = 11;
  sdef.dx = sdef.dy = 0.01;
  sdef.shear = true;
  sdef.flexion = true;
  auto sheet_mesh = build_grid(sdef);
  if (!sheet_mesh) {
    std::fprintf(stderr, "trocar demo: %s\n", sheet_mesh.error().message().c_str());
    return kExitFailure;
  }
  Body sheet;
  sheet.model = std::move(sheet_mesh.value());
  sheet.model.name = "sheet";
  Material membrane{"peritoneum", 5.0e5, 0.3, 1000.0, 1.0e-3, 5.0, 0.0};
  auto srep = parameterize(sheet.model, membrane, Scheme::kWangCh5);
  if (!srep) {
    std::fprintf(stderr, "trocar demo: %s\n", srep.error().message().c_str());
    return kExitFailure;
  }
  const Vec3 offset{0.025, 0.025, top_z + 0.05};
  for (auto& p : sheet.model.node_rest_pos) p += offset;
  sheet.state = make_rest_state(sheet.model);
  sheet.settings.integrator = Integrator::kImplicitEuler;
  sheet.settings.dt = 1e-3;
  sheet.settings.implicit.max_newton_iterations = 3;
  sheet.settings.implicit.newton_tolerance = 1e-6;
  sheet.settings.implicit.linear_tolerance = 1e-6;

  std::printf("trocar demo: preloaded sheet (%d nodes, %d springs, scheme %s) falls onto a tissue "
              "block (%d nodes, %d springs, scheme %s)\n",
              sheet.model.node_count(), sheet.model.spring_count(), srep->scheme.c_str(),
              block.model.node_count(), block.model.spring_count(), brep->scheme.c_str());
  for (const auto& w : srep->warnings) std::printf("  note (sheet): %s\n", w.c_str());
  for (const auto& w : brep->warnings) std::printf("  note (block): %s\n", w.c_str());
  std::printf("  sheet: %s, dt %.1f ms; block: %s, dt %.1f ms x %d substeps\n",
              integrator_name(sheet.settings.integrator), sheet.settings.dt * 1e3,
              integrator_name(block.settings.integrator), block.settings.dt * 1e3,
              block.settings.substeps);

  const double contact_k = 200.0;  // N/m per sheet node, penalty stiffness
  const double contact_c = 0.5;    // N*s/m, penalty damping
  const StepInputs inputs;         // gravity (0, 0, -9.81)
  const double dt = 1e-3;
  std::vector<Attachment> contact_springs;
  contact_springs.reserve(sheet.state.pos.size());
  const long steps = static_cast<long>(std::lround(seconds / dt));
  double max_penetration = 0.0;
  long contacts_total = 0;
  std::uint32_t flags = 0;
  const auto wall0 = std::chrono::steady_clock::now();
  for (long n = 1; n <= steps; ++n) {
    // contact: sheet nodes against the bilinear top surface of the block
    contact_springs.clear();
    std::fill(block.state.external_force.begin(), block.state.external_force.end(), Vec3{});
    int contacts = 0;
    for (std::size_t i = 0; i < sheet.state.pos.size(); ++i) {
      const Vec3& p = sheet.state.pos[i];
      const double u = p.x / a, v = p.y / a;
      const int gi = static_cast<int>(std::floor(u)), gj = static_cast<int>(std::floor(v));
      if (gi < 0 || gj < 0 || gi >= top.nx - 1 || gj >= top.ny - 1) continue;
      const double fu = u - gi, fv = v - gj;
      const int corner[4] = {top.node[static_cast<std::size_t>(gj * top.nx + gi)],
                             top.node[static_cast<std::size_t>(gj * top.nx + gi + 1)],
                             top.node[static_cast<std::size_t>((gj + 1) * top.nx + gi)],
                             top.node[static_cast<std::size_t>((gj + 1) * top.nx + gi + 1)]};
      const double w[4] = {(1 - fu) * (1 - fv), fu * (1 - fv), (1 - fu) * fv, fu * fv};
      double surface = 0.0, surface_vz = 0.0;
      for (int c = 0; c < 4; ++c) {
        surface += w[c] * block.state.pos[static_cast<std::size_t>(corner[c])].z;
        surface_vz += w[c] * block.state.vel[static_cast<std::size_t>(corner[c])].z;
      }
      const double depth = surface - p.z;  // m, > 0 when the sheet node is below the surface
      if (depth <= 0.0) continue;
      ++contacts;
      max_penetration = std::max(max_penetration, depth);
      const double fz = std::max(0.0, contact_k * depth - contact_c * (sheet.state.vel[i].z - surface_vz));
      contact_springs.push_back(Attachment{static_cast<std::int32_t>(i), Vec3{p.x, p.y, surface},
                                           Vec3{0.0, 0.0, surface_vz}, contact_k, contact_c});
      for (int c = 0; c < 4; ++c) block.state.external_force[static_cast<std::size_t>(corner[c])].z -= w[c] * fz;
    }
    contacts_total += contacts;
    StepInputs sheet_inputs = inputs;
    sheet_inputs.attachments = contact_springs;
    flags |= step(sheet.model, sheet.state, sheet_inputs, sheet.settings, sheet.workspace).flags;
    flags |= step(block.model, block.state, inputs, block.settings, block.workspace).flags;
    if (!quiet && n % 1000 == 0) {
      double zmin = 1e300, zmax = -1e300;
      for (const Vec3& p : sheet.state.pos) {
        zmin = std::min(zmin, p.z);
        zmax = std::max(zmax, p.z);
      }
      double sag = 0.0;
      for (std::size_t i = 0; i < block.state.pos.size(); ++i)
        sag = std::max(sag, block.model.node_rest_pos[i].z - block.state.pos[i].z);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      std::printf("  t = %4.1f s  sheet height %6.1f..%6.1f mm above the block  contacts %3d  "
                  "block indentation %5.2f mm  (%.1fx real time)\n",
                  n * dt, (zmin - top_z) * 1e3, (zmax - top_z) * 1e3, contacts, sag * 1e3,
                  n * dt / std::max(wall, 1e-9));
      std::fflush(stdout);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const EnergyReport es = compute_energy(sheet.model, sheet.state, inputs);
  const EnergyReport eb = compute_energy(block.model, block.state, inputs);
  const bool finite = state_is_finite(sheet.state) && state_is_finite(block.state);
  std::printf("summary: %.1f s simulated in %.2f s wall (%.1fx real time), %ld steps of 1 ms\n",
              seconds, wall, seconds / std::max(wall, 1e-9), steps);
  std::printf("  sheet kinetic energy at the end %.3e J, block %.3e J; max penetration %.2f mm; "
              "%ld node contacts in all\n",
              es.kinetic, eb.kinetic, max_penetration * 1e3, contacts_total);
  std::printf("  state %s%s\n", finite ? "finite" : "NOT FINITE",
              (flags & kStepNewtonNotConverged) ? " (some implicit steps stopped at the Newton cap)" : "");
  return finite ? kExitOk : kExitFailure;
}

CommandRegistration reg{"demo", "headless engine demo: a preloaded sheet falls onto a tissue block",
                        "usage: trocar demo [--seconds S] [--quiet]\n"
                        "  Steps a Wang Ch. 5 preloaded sheet (implicit Euler) falling onto a\n"
                        "  Ch. 7 tissue block (symplectic Euler) for S simulated seconds (default 3),\n"
                        "  printing a progress line per simulated second and a summary.",
                        &run_demo};

}  // namespace
}  // namespace trocar::app
