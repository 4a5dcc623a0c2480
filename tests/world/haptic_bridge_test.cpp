// The engine's haptic bridge (trocar/world_haptics.h) driven as sessions drive it: a device (here a
// tip-space scripted trajectory, behind the port adapter) -> DeviceBridge::instrument_input() ->
// World::step() -> DeviceBridge::force_model() -> HapticCore::tick() -> Device::write().
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "trocar/haptics/haptic_core.h"
#include "trocar/haptics/scripted_device.h"
#include "trocar/world_haptics.h"
#include "world_fixtures.h"

using namespace trocar;

namespace {

haptics::DeviceLimits generous_limits() {  // nothing clamped or rate limited: the raw handle force
  haptics::DeviceLimits l;
  l.max_force = 100.0;
  l.max_force_rate = 1e6;
  return l;
}

// One synchronous session tick, as session/src/session.cpp runs it.
struct SyncLoop {
  DeviceBridge& bridge;
  World& world;
  haptics::HapticCore core;
  haptics::DeviceInput in;
  haptics::TickResult last;

  SyncLoop(DeviceBridge& b, World& w, const haptics::DeviceLimits& limits)
      : bridge(b), world(w), core([&] {
          haptics::HapticSettings s;
          s.limits = limits;
          return s;
        }()) {}

  void step(double dt) {
    const double t = world.time();
    const haptics::DeviceStatus st = bridge.device().read(t, &in);
    world.set_instrument_input(bridge.instrument(), bridge.instrument_input(in));
    const WorldStepReport rep = world.step(dt);
    last = core.tick(world.time(), st, in, bridge.force_model(world, world.time(), rep.flags));
    bridge.device().write(last.output);
  }
};

haptics::Keyframe key(double t, const Vec3& tip, double jaw = 0.0,
                      const haptics::Quat& q = haptics::Quat{}) {
  haptics::Keyframe k;
  k.t = t;
  k.position = tip;
  k.orientation = q;
  k.jaw_angle = jaw;
  return k;
}

}  // namespace

TEST_CASE("haptic bridge: a tip force reaches the device as the lever ratio times it, reversed laterally",
          "[world][haptics][bridge]") {
  // A grasper tilted 30 degrees from vertical presses on a block. The port is 24 cm above the tip
  // along the shaft, so the handle is 32 - 24 = 8 cm above the port: lever ratio d / h = 3.
  const double kDepth = 0.24, kTilt = std::numbers::pi / 6.0;
  const Vec3 axis{std::sin(kTilt), 0.0, -std::cos(kTilt)};  // handle -> tip
  const Vec3 press{0.0, 0.0, -0.002};
  WorldDef def;
  def.gravity = Vec3{0.0, 0.0, 0.0};
  def.tissues.push_back(test::tissue_def("block", test::pinned_block(5, 2, 0.01, 0.0), 2));
  InstrumentDef tool_def = test::vertical_grasper(Vec3{0.0, 0.0, 0.01});
  tool_def.port = press - kDepth * axis;
  def.instruments.push_back(tool_def);
  World world = test::make_world(std::move(def));
  const InstrumentId tool = world.find_instrument("grasper");

  // the session's device: a tip-space trajectory down onto the block, then held, jaws closed
  haptics::ScriptedDevice scripted({key(0.0, Vec3{0.0, 0.0, 0.01}), key(0.05, press), key(0.06, press), key(1.0, press)},
                                   "scripted:press", generous_limits());
  DeviceBridge bridge(world, tool, scripted);
  REQUIRE(bridge.adapted());  // a tip-space device goes through the port adapter
  CHECK(bridge.device().frame() == haptics::DeviceFrame::kHandle);
  SyncLoop loop(bridge, world, scripted.limits());
  for (int i = 0; i < 200; ++i) loop.step(1e-3);

  // the geometry the lever comes from, read from the world's pose
  const InstrumentPose pose = world.instrument_pose(tool);
  const double h = norm(pose.handle - pose.port), d = norm(pose.tip - pose.port);
  REQUIRE(h == Approx(0.08).epsilon(1e-9));
  REQUIRE(d == Approx(kDepth).epsilon(1e-9));
  REQUIRE(norm(pose.axis - axis) < 1e-9);
  CHECK(lever_ratio(world.def().instruments[0], world.instrument_input(tool).handle_offset) ==
        Approx(3.0).epsilon(1e-9));

  // the tip force, split along and across the shaft
  const Vec3 f_tip = world.instrument_force(tool);
  REQUIRE(norm(f_tip) > 0.05);
  const Vec3 f_axial = dot(f_tip, pose.axis) * pose.axis;
  const Vec3 f_lateral = f_tip - f_axial;
  REQUIRE(norm(f_lateral) > 0.02);
  REQUIRE(norm(f_axial) > 0.02);

  // the force sent to the device: axial 1:1 (motion_scale 1), lateral reversed and times d/h = 3
  const Vec3 sent = scripted.last_output().force;
  CHECK(norm(sent - loop.last.output.force) == 0.0);  // the adapter passes the handle force through
  const Vec3 expected = f_axial - 3.0 * f_lateral;
  INFO("tip force " << f_tip.x << " " << f_tip.y << " " << f_tip.z << "; sent " << sent.x << " "
                    << sent.y << " " << sent.z);
  CHECK(norm(sent - expected) < 1e-6 * norm(f_tip));
  const Vec3 sent_axial = dot(sent, pose.axis) * pose.axis;
  const Vec3 sent_lateral = sent - sent_axial;
  CHECK(dot(sent_lateral, f_lateral) < 0.0);  // reversed: the lever mirrors across the port
  CHECK(norm(sent_lateral) / norm(f_lateral) == Approx(3.0).epsilon(1e-6));
  CHECK(norm(sent_axial - f_axial) < 1e-6 * norm(f_tip));
  // more than the tip force: before the bridge, sessions sent the tip force itself (J = I)
  CHECK(norm(sent) > norm(f_tip));
}

TEST_CASE("haptic bridge: the tip adapter's inverse kinematics is the world's, bit for bit",
          "[world][haptics][bridge]") {
  WorldDef def;
  InstrumentDef d = test::vertical_grasper(Vec3{0.0, 0.0, 0.0});
  d.port = Vec3{0.02, -0.01, 0.1};
  d.motion_scale = 1.5;
  def.instruments.push_back(d);
  World world = test::make_world(std::move(def));
  const InstrumentId tool = world.find_instrument("grasper");
  const InstrumentDef& wd = world.def().instruments[0];
  std::vector<haptics::Keyframe> keys;
  for (int i = 0; i < 20; ++i) {
    const double t = 0.01 * i;
    keys.push_back(key(t, Vec3{0.01 * std::sin(9.0 * t), 0.02 * t, -0.03 * t}));
  }
  haptics::ScriptedDevice scripted(keys, "scripted", generous_limits());
  TipToHandleDevice adapter(scripted, wd);
  for (int n = 0; n < 190; ++n) {
    const double t = 1e-3 * n;
    haptics::DeviceInput tip_in, handle_in;
    REQUIRE(scripted.read(t, &tip_in) == haptics::DeviceStatus::kOk);
    REQUIRE(adapter.read(t, &handle_in) == haptics::DeviceStatus::kOk);
    const InstrumentInput ik = world.input_for_tip(tool, tip_in.position);
    REQUIRE(handle_in.position == ik.handle_offset);  // exactly: sessions simulate what they did before
    REQUIRE(norm(fulcrum_tip(wd, handle_in.position) - tip_in.position) < 1e-12);
    // the handle velocity moves the tip at the device's tip velocity: J v_handle = v_tip
    const Vec3 v_tip = fulcrum_jacobian(wd, handle_in.position) * handle_in.linear_velocity;
    REQUIRE(norm(v_tip - tip_in.linear_velocity) < 1e-6 * std::max(norm(tip_in.linear_velocity), 1e-3));
  }
}

TEST_CASE("haptic bridge: the device's roll about the shaft reaches the instrument",
          "[world][haptics][bridge]") {
  WorldDef def;
  def.instruments.push_back(test::vertical_grasper(Vec3{0.0, 0.0, 0.0}));
  World world = test::make_world(std::move(def));
  const InstrumentId tool = world.find_instrument("grasper");
  const Vec3 shaft{0.0, 0.0, -1.0};  // handle -> tip of the vertical grasper

  // roll 0: identity orientation; then 0.6 rad about the shaft; a tilt about x alone is no roll
  const Vec3 tip{0.0, 0.0, -0.01};
  haptics::ScriptedDevice scripted(
      {key(0.0, tip, 0.5), key(0.1, tip, 0.5), key(0.2, tip, 0.5, haptics::from_axis_angle(shaft, 0.6)),
       key(0.3, tip, 0.5, haptics::from_axis_angle(shaft, 0.6)),
       key(0.4, tip, 0.5, haptics::from_axis_angle(Vec3{1.0, 0.0, 0.0}, 0.3))},
      "scripted:roll", generous_limits());
  DeviceBridge bridge(world, tool, scripted);
  SyncLoop loop(bridge, world, scripted.limits());
  while (world.time() < 0.05) loop.step(1e-3);
  const InstrumentPose p0 = world.instrument_pose(tool);
  CHECK(p0.roll == 0.0);
  while (world.time() < 0.25) loop.step(1e-3);
  CHECK(world.instrument_input(tool).roll == Approx(0.6).epsilon(1e-12));
  const InstrumentPose p1 = world.instrument_pose(tool);
  CHECK(p1.roll == Approx(0.6).epsilon(1e-12));
  // the jaw plane turned by the roll about the shaft
  CHECK(std::acos(std::clamp(dot(p1.jaw_plane_normal, p0.jaw_plane_normal), -1.0, 1.0)) ==
        Approx(0.6).epsilon(1e-9));
  CHECK(dot(cross(p0.jaw_plane_normal, p1.jaw_plane_normal), p1.axis) > 0.0);  // right-handed about handle -> tip
  while (world.time() < 0.45) loop.step(1e-3);
  CHECK(std::abs(world.instrument_pose(tool).roll) < 1e-12);  // swing only: no twist about the shaft
  CHECK_FALSE(world.instrument_input(tool).jaw_closed);         // jaw angle 0.5 rad: open

  // the roll stays continuous past +-pi (a full turn is not undone in one step)
  DeviceBridge b2(world, tool, scripted);
  haptics::DeviceInput in;
  in.position = world.instrument_input(tool).handle_offset;
  double last = 0.0;
  for (int k = 0; k <= 40; ++k) {
    const double angle = 0.2 * k;  // 0 .. 8 rad, more than a turn
    in.orientation = haptics::from_axis_angle(shaft, angle);
    last = b2.instrument_input(in).roll;
    REQUIRE(last == Approx(angle).epsilon(1e-9));
  }
  CHECK(twist_about(haptics::from_axis_angle(shaft, 2.0), shaft) == Approx(2.0).epsilon(1e-12));
  CHECK(twist_about(haptics::from_axis_angle(shaft, -2.0), shaft) == Approx(-2.0).epsilon(1e-12));
}

TEST_CASE("haptic bridge: a handle-space device is used as it is, jaw and buttons pass",
          "[world][haptics][bridge]") {
  WorldDef def;
  def.instruments.push_back(test::vertical_grasper(Vec3{0.0, 0.0, 0.0}));
  World world = test::make_world(std::move(def));
  const InstrumentId tool = world.find_instrument("grasper");

  class HandleDevice final : public haptics::Device {
   public:
    const char* name() const override { return "handle"; }
    haptics::DeviceFrame frame() const override { return haptics::DeviceFrame::kHandle; }
    haptics::DeviceLimits limits() const override { return {}; }
    haptics::DeviceStatus read(double now, haptics::DeviceInput* out) override {
      out->time = now;
      out->position = Vec3{0.01, 0.0, 0.2};  // handle offset from the port
      out->orientation = haptics::from_axis_angle(Vec3{0.0, 0.0, -1.0}, -0.3);
      out->jaw_angle = 0.4;
      out->buttons = kButtonJawClose | kButtonCautery;
      return haptics::DeviceStatus::kOk;
    }
    haptics::DeviceStatus write(const haptics::DeviceOutput&) override { return haptics::DeviceStatus::kOk; }
  } handle_device;
  DeviceBridge bridge(world, tool, handle_device);
  CHECK_FALSE(bridge.adapted());
  CHECK(&bridge.device() == &handle_device);
  haptics::DeviceInput in;
  REQUIRE(bridge.device().read(0.0, &in) == haptics::DeviceStatus::kOk);
  const InstrumentInput ii = bridge.instrument_input(in);
  CHECK(ii.handle_offset == Vec3{0.01, 0.0, 0.2});
  CHECK(ii.jaw_closed);  // the jaw button closes the jaws even with the jaw angle open
  CHECK(ii.buttons == (kButtonJawClose | kButtonCautery));
  // the shaft is tilted by the handle offset; the roll is the twist about that axis
  const Vec3 axis = shaft_axis(world.def().instruments[0], ii.handle_offset);
  CHECK(ii.roll == Approx(twist_about(in.orientation, axis)).epsilon(1e-12));
  CHECK(ii.roll < 0.0);
}
