// Fulcrum kinematics: the shaft always passes through the port, the tip moves mirrored and scaled
// relative to the handle, and the world's poses follow the same formulas.
#include <catch2/catch.hpp>

#include <cmath>

#include "trocar/world_haptics.h"
#include "world_fixtures.h"

using namespace trocar;

namespace {

double distance_to_line(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = (b - a) / norm(b - a);
  const Vec3 r = p - a;
  return norm(r - dot(r, d) * d);
}

InstrumentDef straight_tool() {
  InstrumentDef d;
  d.name = "lap-tool";
  d.port = Vec3{0.01, -0.02, 0.10};
  d.shaft_length = 0.30;
  d.jaw_length = 0.02;
  d.motion_scale = 2.0;
  d.initial_tip = Vec3{0.01, -0.02, 0.0};
  return d;
}

}  // namespace

TEST_CASE("fulcrum: the shaft passes through the port and the tip is at the instrument length") {
  const InstrumentDef d = straight_tool();
  for (const Vec3& offset : {Vec3{0.0, 0.0, 0.05}, Vec3{0.03, -0.01, 0.04}, Vec3{-0.02, 0.05, 0.02},
                             Vec3{0.0, 0.0, 0.2}}) {
    const Vec3 handle = d.port + d.motion_scale * offset;
    const Vec3 tip = fulcrum_tip(d, offset);
    CHECK(norm(tip - handle) == Approx(d.shaft_length + d.jaw_length).epsilon(1e-12));
    CHECK(distance_to_line(d.port, handle, tip) < 1e-12);
    // handle and tip are on opposite sides of the port unless the handle is pulled out past the length
    const double outside = norm(handle - d.port);
    if (outside < d.shaft_length + d.jaw_length) CHECK(dot(handle - d.port, tip - d.port) < 0.0);
  }
}

TEST_CASE("fulcrum: lateral handle motion moves the tip the other way, scaled by the lever ratio") {
  const InstrumentDef d = straight_tool();
  const Vec3 offset{0.0, 0.0, 0.04};  // handle 8 cm above the port after scaling
  const double delta = 1e-6;          // m of device motion
  const Vec3 t0 = fulcrum_tip(d, offset);
  const Vec3 t1 = fulcrum_tip(d, offset + Vec3{delta, 0.0, 0.0});
  const double outside = d.motion_scale * 0.04;
  const double inside = d.shaft_length + d.jaw_length - outside;
  const double expected = -d.motion_scale * delta * inside / outside;  // mirrored and scaled
  CHECK((t1.x - t0.x) == Approx(expected).epsilon(1e-5));
  CHECK(std::abs(t1.y - t0.y) < 1e-12);
  // pushing the handle in (towards the port) inserts the tip by the same amount (times scale)
  const Vec3 t2 = fulcrum_tip(d, offset - Vec3{0.0, 0.0, delta});
  CHECK((t2.z - t0.z) == Approx(-d.motion_scale * delta).epsilon(1e-6));
}

TEST_CASE("world instrument poses follow the input and input_for_tip inverts the kinematics") {
  WorldDef def;
  def.instruments.push_back(straight_tool());
  World world = test::make_world(std::move(def));
  const InstrumentId id = world.find_instrument("lap-tool");
  REQUIRE(world.is_valid(id));
  CHECK(norm(world.instrument_tip(id) - Vec3{0.01, -0.02, 0.0}) < 1e-12);

  const Vec3 wanted{0.03, 0.01, 0.02};
  const InstrumentInput in = world.input_for_tip(id, wanted, 0.7, false);
  CHECK(norm(fulcrum_tip(world.def().instruments[0], in.handle_offset) - wanted) < 1e-12);
  world.set_instrument_input(id, in);
  world.step(1e-3);
  const InstrumentPose p = world.instrument_pose(id);
  CHECK(norm(p.tip - wanted) < 1e-12);
  CHECK(distance_to_line(p.port, p.handle, p.tip) < 1e-12);
  CHECK(p.insertion == Approx(norm(wanted - p.port)).epsilon(1e-12));
  CHECK(p.roll == Approx(0.7));

  // open jaws: symmetric about the axis at jaw_length * sin(opening / 2), in the plane normal to
  // jaw_plane_normal; closed jaws meet at the tip
  const double half = 0.5 * world.def().instruments[0].jaw_opening;
  for (int k = 0; k < 2; ++k) {
    const Vec3 r = p.jaw_tip[k] - p.hinge;
    CHECK(norm(r - dot(r, p.axis) * p.axis) == Approx(0.02 * std::sin(half)).epsilon(1e-9));
    CHECK(std::abs(dot(r, p.jaw_plane_normal)) < 1e-12);
  }
  CHECK(norm(p.jaw_tip[0] + p.jaw_tip[1] - 2.0 * p.hinge - 2.0 * 0.02 * std::cos(half) * p.axis) < 1e-12);
  InstrumentInput closed = in;
  closed.jaw_closed = true;
  world.set_instrument_input(id, closed);
  world.step(1e-3);
  const InstrumentPose c = world.instrument_pose(id);
  CHECK(norm(c.jaw_tip[0] - c.tip) < 1e-12);
  CHECK(norm(c.jaw_tip[1] - c.tip) < 1e-12);

  // roll turns the jaw plane about the shaft axis by the roll angle
  InstrumentInput rolled = in;
  rolled.roll = 0.7 + 0.5;
  world.set_instrument_input(id, rolled);
  world.step(1e-3);
  const InstrumentPose q = world.instrument_pose(id);
  CHECK(std::acos(std::clamp(dot(q.jaw_plane_normal, p.jaw_plane_normal), -1.0, 1.0)) == Approx(0.5).epsilon(1e-9));
  CHECK(std::abs(dot(q.jaw_plane_normal, q.axis)) < 1e-12);
}

TEST_CASE("a fast input is split into collision sub-steps that keep the fulcrum") {
  WorldDef def;
  def.instruments.push_back(straight_tool());
  def.max_tool_travel = 0.0005;
  World world = test::make_world(std::move(def));
  const InstrumentId id = world.find_instrument("lap-tool");
  // 4 mm of tip travel in one 1 ms step -> 8 sub-steps of 0.5 mm
  world.set_instrument_input(id, world.input_for_tip(id, Vec3{0.01, -0.016, 0.0}));
  const WorldStepReport r = world.step(1e-3);
  CHECK(r.substeps == 8);
  CHECK(norm(world.instrument_tip(id) - Vec3{0.01, -0.016, 0.0}) < 1e-9);
}

TEST_CASE("device force model: the tip force reaches the device through the lever") {
  InstrumentDef d = straight_tool();
  d.motion_scale = 1.0;
  const Vec3 offset{0.0, 0.0, 0.08};  // handle 8 cm out, tip 24 cm in
  const haptics::Mat3 j = fulcrum_jacobian(d, offset);
  // lateral: mirrored and scaled by inside/outside = 0.24 / 0.08 = 3; axial: 1 to 1 (pushing in)
  CHECK(j.m[0] == Approx(-3.0).epsilon(1e-6));
  CHECK(j.m[4] == Approx(-3.0).epsilon(1e-6));
  CHECK(j.m[8] == Approx(1.0).epsilon(1e-6));
  // a world with the tool pressing on a block: device force = J^T f_tip
  WorldDef def;
  def.gravity = Vec3{0.0, 0.0, 0.0};
  def.tissues.push_back(test::tissue_def("block", test::pinned_block(5, 2, 0.01, 0.0), 2));
  def.instruments.push_back(test::vertical_grasper(Vec3{0.0, 0.0, 0.01}));
  World world = test::make_world(std::move(def));
  const InstrumentId tool = world.find_instrument("grasper");
  world.set_instrument_input(tool, world.input_for_tip(tool, Vec3{0.0, 0.0, -0.002}, 0.0, true));
  for (int i = 0; i < 200; ++i) world.step(1e-3);
  const Vec3 f = world.instrument_force(tool);
  REQUIRE(f.z > 0.0);
  const haptics::LocalForceModel m = device_force_model(world, tool, 1.5);
  CHECK(m.f0.z == Approx(f.z).epsilon(1e-6));  // vertical tool: axial force passes 1:1
  CHECK(m.sequence == world.step_count());
  CHECK(m.t0 == 1.5);
  CHECK(m.flags == haptics::kModelOk);
  CHECK(m.stiffness.m[8] < 0.0);
}
