// World creation, ids, inter-tissue attachments, regions, determinism.
#include <catch2/catch.hpp>

#include <string>
#include <utility>

#include "world_fixtures.h"

using namespace trocar;

namespace {

WorldDef two_tissue_def() {
  WorldDef def;
  def.tissues.push_back(test::tissue_def("block", test::pinned_block(5, 2, 0.01, 0.0), 2));
  def.tissues.push_back(test::tissue_def("sheet", test::pinned_sheet(5, 0.005, 0.001), 4));
  def.instruments.push_back(test::vertical_grasper(Vec3{0.0, 0.0, 0.03}));
  return def;
}

std::string error_of(WorldDef def) {
  Result<World> r = create_world(std::move(def));
  return r.ok() ? std::string("ok") : r.error().message();
}

}  // namespace

TEST_CASE("create_world: errors name the object and the field") {
  {
    WorldDef d = two_tissue_def();
    d.instruments[0].shaft_radius = 0.0;
    CHECK(error_of(std::move(d)) == "instrument 'grasper': shaft_radius 0 m is out of range (0, 0.01] m");
  }
  {
    WorldDef d = two_tissue_def();
    d.tissues[1].name = "block";
    CHECK(error_of(std::move(d)) == "tissue 'block': duplicate name");
  }
  {
    WorldDef d = two_tissue_def();
    TissueAttachmentDef a;
    a.name = "edge";
    a.tissue_a = "sheet";
    a.tissue_b = "wall";
    d.attachments.push_back(a);
    CHECK(error_of(std::move(d)) == "attachment 'edge': tissue_b: unknown tissue 'wall'");
  }
  {
    WorldDef d = two_tissue_def();
    TissueAttachmentDef a;
    a.name = "edge";
    a.tissue_a = "sheet";
    a.tissue_b = "block";
    a.node_pairs = {{0, 0}, {1, 400}};
    d.attachments.push_back(a);
    CHECK(error_of(std::move(d)) ==
          "attachment 'edge': pair 1 node b = 400 out of range for tissue 'block' (50 nodes)");
  }
  {
    WorldDef d = two_tissue_def();
    RegionDef r;
    r.name = "target";
    r.tissue = "liver";
    d.regions.push_back(r);
    CHECK(error_of(std::move(d)) == "region 'target': tissue: unknown tissue 'liver'");
  }
  {
    WorldDef d = two_tissue_def();
    d.instruments[0].initial_tip = d.instruments[0].port;
    CHECK(error_of(std::move(d)).find("initial_tip") != std::string::npos);
  }
  {
    WorldDef d = two_tissue_def();
    d.tissues[0].model.node_mass[7] = -1.0;
    const std::string e = error_of(std::move(d));
    CHECK(e.rfind("tissue 'block': model: ", 0) == 0);
  }
  {
    WorldDef d = two_tissue_def();
    d.tissues[0].name.clear();
    CHECK(error_of(std::move(d)) == "tissue #0: name is required");
  }
}

TEST_CASE("ids: lookup by name, null and foreign ids are invalid and harmless") {
  World a = test::make_world(two_tissue_def());
  World b = test::make_world(two_tissue_def());
  const TissueId sheet = a.find_tissue("sheet");
  REQUIRE(a.is_valid(sheet));
  CHECK(a.name(sheet) == "sheet");
  CHECK(a.tissue_at(1) == sheet);
  CHECK_FALSE(a.is_valid(a.find_tissue("liver")));
  CHECK_FALSE(a.is_valid(TissueId{}));
  CHECK_FALSE(b.is_valid(sheet));  // same index, other world
  const InstrumentId g = b.find_instrument("grasper");
  CHECK_FALSE(a.is_valid(g));
  a.set_instrument_input(g, InstrumentInput{});  // ignored
  CHECK(a.grasped_count(g) == 0);
  CHECK(a.name(g).empty());
  CHECK(a.max_strain(TissueId{}) == 0.0);
  CHECK(a.step(0.0).flags == kStepBadInput);
  CHECK(a.step(-1.0).flags == kStepBadInput);
}

TEST_CASE("attachments between tissues hold a hanging sheet") {
  // a free sheet (no pins) attached along one edge to a pinned block, under gravity
  WorldDef def;
  def.tissues.push_back(test::tissue_def("block", test::pinned_block(5, 2, 0.01, 0.0), 2));
  TissueModel sheet = test::pinned_sheet(5, 0.005, 0.001, 20.0, 2e-5);
  for (NodeKind& k : sheet.node_kind) k = NodeKind::kFree;
  def.tissues.push_back(test::tissue_def("sheet", std::move(sheet), 4));
  TissueAttachmentDef at;
  at.name = "edge";
  at.tissue_a = "sheet";
  at.tissue_b = "block";
  at.stiffness = 50.0;
  at.damping = 0.005;
  // the sheet's y = -1 cm edge (5 nodes, x = -1..1 cm) onto the block's top nodes nearest to them
  const TissueModel& bm = def.tissues[0].model;
  const TissueModel& sm = def.tissues[1].model;
  for (std::int32_t i = 0; i < sm.node_count(); ++i) {
    const Vec3& p = sm.node_rest_pos[static_cast<std::size_t>(i)];
    if (std::abs(p.y + 0.01) > 1e-9) continue;
    std::int32_t best = 0;
    for (std::int32_t j = 0; j < bm.node_count(); ++j)
      if (norm2(bm.node_rest_pos[static_cast<std::size_t>(j)] - Vec3{p.x, p.y, 0.0}) <
          norm2(bm.node_rest_pos[static_cast<std::size_t>(best)] - Vec3{p.x, p.y, 0.0}))
        best = j;
    at.node_pairs.push_back({i, best});
  }
  REQUIRE(at.node_pairs.size() == 5);
  def.attachments.push_back(at);
  World world = test::make_world(std::move(def));
  for (int i = 0; i < 3000; ++i) REQUIRE(world.step(1e-3).flags == kStepOk);

  const TissueState& ss = world.tissue_state(world.find_tissue("sheet"));
  const TissueState& bs = world.tissue_state(world.find_tissue("block"));
  const TissueModel& sm2 = world.tissue_model(world.find_tissue("sheet"));
  const TissueModel& bm2 = world.tissue_model(world.find_tissue("block"));
  // weight 25 nodes x 2e-5 kg x 9.81 = 4.9 mN over 5 pairs of 50 N/m: about 20 um per pair
  const double expected = 25 * 2e-5 * 9.81 / (5 * 50.0);
  for (const NodePair& p : world.def().attachments[0].node_pairs) {
    const Vec3 rest = sm2.node_rest_pos[static_cast<std::size_t>(p.a)] - bm2.node_rest_pos[static_cast<std::size_t>(p.b)];
    const double stretch = norm(ss.pos[static_cast<std::size_t>(p.a)] - bs.pos[static_cast<std::size_t>(p.b)] - rest);
    CHECK(stretch < 3.0 * expected);
  }
  // the unattached part hangs below the attached edge
  double min_z = 1.0;
  for (const Vec3& p : ss.pos) min_z = std::min(min_z, p.z);
  CHECK(min_z < -0.005);
  // and the block carries the sheet's weight through its supports
  Vec3 support;
  for (std::size_t i = 0; i < bs.force.size(); ++i)
    if (bm2.node_kind[i] == NodeKind::kPinned) support += bs.force[i];
  const double block_weight = total_mass(bm2) * 9.81;  // pinned nodes' own weight included
  CHECK(-support.z == Approx(block_weight + 25 * 2e-5 * 9.81).epsilon(0.02));
}

TEST_CASE("regions: box and node-set queries") {
  WorldDef def = two_tissue_def();
  RegionDef box;
  box.name = "top";
  box.tissue = "block";
  box.shape = RegionShape::kBox;
  box.box_min = Vec3{-0.011, -0.011, -0.001};
  box.box_max = Vec3{0.011, 0.011, 0.001};
  def.regions.push_back(box);
  RegionDef ball;
  ball.name = "ball";
  ball.shape = RegionShape::kSphere;
  ball.center = Vec3{0.0, 0.0, 0.03};
  ball.radius = 0.005;
  def.regions.push_back(ball);
  RegionDef set;
  set.name = "corner";
  set.tissue = "sheet";
  set.nodes = {0, 1, 0};
  def.regions.push_back(set);
  def.gravity = Vec3{0.0, 0.0, 0.0};
  World world = test::make_world(std::move(def));
  const RegionId top = world.find_region("top");
  const RegionId sphere = world.find_region("ball");
  const RegionId corner = world.find_region("corner");
  const InstrumentId tool = world.find_instrument("grasper");
  CHECK(world.region_nodes(top).size() == 9);      // 3 x 3 top nodes at 1 cm spacing
  CHECK(world.region_nodes(corner).size() == 2);   // duplicates removed
  CHECK(world.region_tissue(sphere) == TissueId{});
  CHECK(world.tip_in_region(tool, sphere));
  CHECK_FALSE(world.tip_in_region(tool, top));
  CHECK(world.tip_distance_to_region(tool, top) == Approx(0.029));
  CHECK(world.distance_to_region(Vec3{0.0, 0.0, 0.04}, sphere) == Approx(0.005));
  // node set: distance to the nearest node (sheet corner at (-1, -1, 0.1) cm)
  CHECK(world.distance_to_region(Vec3{-0.01, -0.01, 0.011}, corner) == Approx(0.01));
  std::vector<Vec3> pos;
  world.region_node_positions(corner, pos);
  REQUIRE(pos.size() == 2);
  // exposure: without a camera the view is straight down; the 2 x 2 cm sheet at z = 1 mm has a node
  // right above each of the 9 region nodes, so nothing is exposed
  CHECK(world.region_exposed_fraction(top) == Approx(0.0));
  CHECK(world.max_strain(top) == Approx(0.0).margin(1e-12));
}

TEST_CASE("determinism: the same inputs give the same state hash") {
  auto run = [](double wiggle) {
    World world = test::make_world(two_tissue_def());
    const InstrumentId tool = world.find_instrument("grasper");
    for (int i = 0; i < 400; ++i) {
      const double t = i * 1e-3;
      const Vec3 tip{0.002 * std::sin(20.0 * t), wiggle, 0.03 - 0.1 * t};
      world.set_instrument_input(tool, world.input_for_tip(tool, tip, 0.3 * t, i > 250));
      world.step(1e-3);
    }
    return world.state_hash();
  };
  const std::uint64_t h1 = run(0.0);
  CHECK(h1 == run(0.0));
  CHECK(h1 != run(1e-4));
}

TEST_CASE("tissue display colours: checked at creation and carried to the render snapshot") {
  {
    WorldDef d = two_tissue_def();
    d.tissues[0].display_color[0] = 0.5f;
    d.tissues[0].display_color[1] = 1.5f;  // out of range
    d.tissues[0].display_color[2] = 0.5f;
    CHECK(error_of(std::move(d)).find("display_color components must be in [0, 1]") != std::string::npos);
  }
  WorldDef d = two_tissue_def();
  d.tissues[1].display_color[0] = 0.2f;
  d.tissues[1].display_color[1] = 0.6f;
  d.tissues[1].display_color[2] = 0.9f;
  World world = trocar::test::make_world(std::move(d));
  RenderSnapshot snap;
  world.fill_render_snapshot(snap);
  REQUIRE(snap.tissues.size() == 2);
  CHECK(snap.tissues[0].display_color[0] < 0.0f);  // unset: the viewer chooses
  CHECK(snap.tissues[1].display_color[0] == 0.2f);
  CHECK(snap.tissues[1].display_color[1] == 0.6f);
  CHECK(snap.tissues[1].display_color[2] == 0.9f);
}
