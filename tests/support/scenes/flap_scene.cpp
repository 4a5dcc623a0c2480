// build_flap_retraction_scene(): the reference flap-retraction scene (see trocar/scenes_flap.h).
#include "flap_scene.h"

#include <cmath>
#include <limits>
#include <utility>

#include "trocar/mesh_builders.h"

namespace trocar {

namespace {

void translate(TissueModel& m, const Vec3& d) {
  for (Vec3& p : m.node_rest_pos) p += d;
}

std::int32_t nearest_node(const TissueModel& m, const Vec3& p) {
  std::int32_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::int32_t i = 0; i < m.node_count(); ++i) {
    const double d = norm2(m.node_rest_pos[static_cast<std::size_t>(i)] - p);
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

Vec3 unit(const Vec3& v) { return v / norm(v); }

}  // namespace

Result<WorldDef> build_flap_retraction_scene(const FlapSceneOptions& o) {
  using namespace flap_scene;
  WorldDef def;

  // wall block, bottom layer pinned
  CubicLatticeDef cube;
  cube.spacing = o.wall_spacing;
  cube.nx = static_cast<std::int32_t>(std::lround(2.0 * o.wall_half / o.wall_spacing)) + 1;
  cube.ny = cube.nx;
  cube.nz = static_cast<std::int32_t>(std::lround(o.wall_depth / o.wall_spacing)) + 1;
  Result<TissueModel> wall = build_cubic_lattice(cube);
  if (!wall.ok()) return make_error("flap scene: wall", wall.error().message());
  if (Result<ParameterizationReport> r = parameterize(*wall, o.wall_material, o.wall_scheme); !r.ok())
    return make_error("flap scene: wall", r.error().message());
  translate(*wall, Vec3{-o.wall_half, -o.wall_half, -o.wall_depth});
  for (std::int32_t i = 0; i < wall->node_count(); ++i)
    if (wall->node_rest_pos[static_cast<std::size_t>(i)].z < -o.wall_depth + 1e-9)
      wall->node_kind[static_cast<std::size_t>(i)] = NodeKind::kPinned;

  // peritoneum sheet
  GridDef grid;
  grid.dx = o.sheet_spacing;
  grid.dy = o.sheet_spacing;
  grid.flexion = true;  // wang-ch5 needs the flexion springs (they carry the bending)
  grid.nx = static_cast<std::int32_t>(std::lround(2.0 * o.sheet_half_x / o.sheet_spacing)) + 1;
  grid.ny = static_cast<std::int32_t>(std::lround(o.sheet_length / o.sheet_spacing)) + 1;
  Result<TissueModel> sheet = build_grid(grid);
  if (!sheet.ok()) return make_error("flap scene: peritoneum", sheet.error().message());
  if (Result<ParameterizationReport> r = parameterize(*sheet, o.sheet_material, o.sheet_scheme); !r.ok())
    return make_error("flap scene: peritoneum", r.error().message());
  translate(*sheet, Vec3{-o.sheet_half_x, o.sheet_y0, o.sheet_gap});

  // hinge: every sheet node on the attached edge to the nearest top node of the wall
  TissueAttachmentDef hinge;
  hinge.name = kHinge;
  hinge.tissue_a = kSheet;
  hinge.tissue_b = kWall;
  hinge.stiffness = o.hinge_stiffness;
  hinge.damping = o.hinge_damping;
  RegionDef edge;
  edge.name = kFlapEdge;
  edge.tissue = kSheet;
  edge.shape = RegionShape::kNodes;
  const double y_free = o.sheet_y0 + o.sheet_length;
  for (std::int32_t i = 0; i < sheet->node_count(); ++i) {
    const Vec3& p = sheet->node_rest_pos[static_cast<std::size_t>(i)];
    if (std::abs(p.y - o.sheet_y0) < 1e-9)
      hinge.node_pairs.push_back({i, nearest_node(*wall, Vec3{p.x, p.y, 0.0})});
    if (std::abs(p.y - y_free) < 1e-9) edge.nodes.push_back(i);
  }

  TissueDef wall_def;
  wall_def.name = kWall;
  wall_def.model = std::move(*wall);
  wall_def.settings = o.wall_settings;
  TissueDef sheet_def;
  sheet_def.name = kSheet;
  sheet_def.model = std::move(*sheet);
  sheet_def.settings = o.sheet_settings;
  sheet_def.gravity_scale = o.sheet_gravity_scale;
  sheet_def.tear_strain = o.sheet_material.tear_strain;
  def.tissues.push_back(std::move(wall_def));
  def.tissues.push_back(std::move(sheet_def));
  def.attachments.push_back(std::move(hinge));

  // target: top-face wall nodes under the flap, between the hinge and the free edge
  RegionDef target;
  target.name = kTarget;
  target.tissue = kWall;
  target.shape = RegionShape::kBox;
  target.box_min = Vec3{-0.015, -0.005, -0.001};
  target.box_max = Vec3{0.015, 0.015, 0.001};
  target.cover_radius = 0.75 * o.sheet_spacing;
  def.regions.push_back(std::move(target));
  def.regions.push_back(std::move(edge));

  InstrumentDef grasper;
  grasper.name = kGrasper;
  grasper.kind = InstrumentKind::kGrasper;
  grasper.port = o.grasper_port;
  grasper.initial_tip = o.grasper_initial_tip;
  grasper.force_threshold = o.force_threshold;
  def.instruments.push_back(grasper);

  // camera: choose the scope axis so that the 30 degree view points at camera_look_at
  CameraDef cam;
  cam.present = true;
  cam.port = o.camera_port;
  const Vec3 view = unit(o.camera_look_at - o.camera_port);
  const Vec3 up_perp = unit(Vec3{0.0, 0.0, 1.0} - view.z * view);
  cam.direction = std::cos(cam.scope_angle) * view - std::sin(cam.scope_angle) * up_perp;
  cam.up = Vec3{0.0, 0.0, 1.0};
  def.camera = cam;
  return def;
}

}  // namespace trocar
