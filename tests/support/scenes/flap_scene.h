// The flap-retraction scene as a WorldDef, built in C++ so the Lua scenario
// (scenarios/drills/flap_retraction.lua) and tests can be compared against one reference.
//
// Scene (z up, m): an abdominal-wall block (3D cubic lattice, bottom layer pinned) whose top face
// is z = 0; a peritoneum sheet (2D grid) lying just above it, attached along its y = y_min edge to
// the block's top nodes; a target region on the block's top face under the flap near its free edge;
// one grasper through a port; a 30 degree laparoscope through a camera port.
#pragma once

#include <string>

#include "trocar/material.h"
#include "trocar/parameterize.h"
#include "trocar/result.h"
#include "trocar/step.h"
#include "trocar/world.h"

namespace trocar {

/// Stable object names in the scene (Lua scripts and tests look these up).
namespace flap_scene {
inline constexpr const char* kWall = "wall";                // abdominal-wall block
inline constexpr const char* kSheet = "peritoneum";         // the flap
inline constexpr const char* kHinge = "flap_hinge";         // sheet-to-wall attachment
inline constexpr const char* kGrasper = "grasper";
inline constexpr const char* kTarget = "target";            // wall nodes under the flap (box region)
inline constexpr const char* kFlapEdge = "flap_edge";       // sheet nodes of the free edge
}  // namespace flap_scene

struct FlapSceneOptions {
  // wall block: x, y in [-wall_half, wall_half], z in [-wall_depth, 0]
  double wall_half = 0.04;            // m
  double wall_depth = 0.02;           // m
  double wall_spacing = 0.01;         // m, lattice spacing
  Material wall_material{"abdominal-wall", 10e3, 0.25, 1000.0, 0.0, 30.0, 0.0};
  Scheme wall_scheme = Scheme::kWangCh7;
  StepSettings wall_settings{Integrator::kSymplecticEuler, 1e-3, 2, {}};

  // sheet: x in [-sheet_half_x, sheet_half_x], y in [y0, y0 + sheet_length], at z = sheet_gap
  double sheet_half_x = 0.03;         // m
  double sheet_y0 = -0.03;            // m, attached edge
  double sheet_length = 0.05;         // m, attached edge to free edge
  double sheet_spacing = 0.005;       // m
  double sheet_gap = 0.0005;          // m above the wall's top face
  Material sheet_material{"peritoneum", 0.1e6, 0.25, 1000.0, 0.0005, 40.0, 0.4};
  Scheme sheet_scheme = Scheme::kWangCh5;
  // implicit: the corner nodes are light (2e-6 kg), explicit would need ~10 sub-steps per ms;
  // one Newton iteration = linearised backward Euler (Baraff-Witkin style)
  StepSettings sheet_settings{Integrator::kImplicitEuler, 1e-3, 1, ImplicitSettings{1, 1e-9, LinearSolver::kConjugateGradient, 200, 1e-8}};
  /// The sheet's weight is carried by loose connective tissue that the scene does not model (there
  /// is no tissue-tissue contact), so it is weightless by default.
  double sheet_gravity_scale = 0.0;

  double hinge_stiffness = 50.0;      // N/m per attached node pair
  double hinge_damping = 0.02;        // N*s/m

  // grasper
  Vec3 grasper_port{0.0, 0.12, 0.10};       // m
  Vec3 grasper_initial_tip{0.0, 0.05, 0.03};  // m
  double force_threshold = 2.5;             // N, force-over-threshold event

  // camera
  Vec3 camera_port{0.0, -0.10, 0.12};       // m
  Vec3 camera_look_at{0.0, 0.0, 0.0};       // m, where the tilted view points
};

/// Builds the scene. Errors come from the mesh builders or the parameterization and name them.
Result<WorldDef> build_flap_retraction_scene(const FlapSceneOptions& options = {});

}  // namespace trocar
