-- Peritoneal flap retraction: the first scored drill (issue [drill]).
--
-- A peritoneum sheet lies on an abdominal-wall block and is attached to it along one edge (the
-- hinge at y = -0.03 m). A target region on the wall lies under the flap. The trainee enters
-- through a port, grasps the free edge (y = +0.02 m), retracts the flap until the target is
-- exposed, holds it for 3 s and releases it, without tearing the peritoneum and without excess
-- force. Geometry and materials match the engine's reference scene (engine/include/trocar/scenes_flap.h).
-- Units: m, s, N. z is up; the wall's top face is z = 0.

local g = require("geometry")

scenario {
  name = "flap_retraction",
  title = "Peritoneal flap retraction",
  version = "1",
  description = "Grasp the free edge of a peritoneal flap, retract it to expose the target, hold 3 s, release.",
  dt = 0.001,
  duration = 120,
  check_interval = 0.01,
}

-- the abdominal wall: 9 x 9 x 3 cubic lattice, 1 cm spacing, bottom layer pinned
tissue "wall" {
  material = "abdominal-wall",
  model = "wang-ch7",
  cubic = { nx = 9, ny = 9, nz = 3, spacing = 0.01 },
  origin = { -0.04, -0.04, -0.02 },
  fixed = { min = { -1, -1, -0.0201 }, max = { 1, 1, -0.0199 } },
  substeps = 2,
}

-- the peritoneum: 13 x 11 grid, 5 mm spacing, 0.5 mm above the wall; weightless because the loose
-- connective tissue that carries its weight is not modelled
tissue "peritoneum" {
  material = "peritoneum",
  model = "wang-ch5",
  grid = { nx = 13, ny = 11, dx = 0.005, dy = 0.005, flexion = true },
  origin = { -0.03, -0.03, 0.0005 },
  substeps = 4,
  gravity_scale = 0,
  -- damping above m/dt of a sheet node (about 0.0125 N*s/m) makes the explicit contact unstable
  contact_damping = 0.001,
}

region "hinge_edge" { tissue = "peritoneum", box = { min = { -0.031, -0.0301, 0 }, max = { 0.031, -0.0299, 0.001 } } }
region "flap_edge" { tissue = "peritoneum", box = { min = { -0.031, 0.0199, 0 }, max = { 0.031, 0.0201, 0.001 } } }
region "target" {
  tissue = "wall",
  box = { min = { -0.015, -0.005, -0.001 }, max = { 0.015, 0.015, 0.001 } },
  cover_radius = 0.00375,
}

attachment "flap_hinge" {
  a = "peritoneum", b = "wall", region = "hinge_edge",
  max_distance = 0.008, stiffness = 50, damping = 0.001,  -- damping above m/dt of a sheet node (0.0125) makes the lagged coupling unstable
}

port "right" { position = { 0, 0.12, 0.10 } }
instrument "grasper" {
  kind = "grasper",
  port = "right",
  tip = { 0, 0.05, 0.03 },
  force_threshold = 2.5,
  grasp_damping = 0.001,  -- as contact_damping: kept below m/dt of a sheet node
}

local scope_port = { 0, -0.10, 0.12 }
camera {
  position = scope_port,
  direction = g.scope_axis(scope_port, { 0, 0, 0 }, math.rad(30)),
  up = { 0, 0, 1 },
  scope_angle = math.rad(30),
}

-- the procedure -------------------------------------------------------------------------------

local EXPOSED = 0.75       -- fraction of the target that must be visible from the scope
local misses = 0

local function holding_flap() return sim.grasped_in("grasper", "flap_edge") > 0 end

-- The scope looks over the hinge, so a flap that is only lifted still hides the target: it must be
-- folded back past its attached edge (free edge beyond y = -0.03 m) and the target visible.
local function retracted()
  local _, edge_y = sim.region_center("flap_edge")
  return holding_flap() and edge_y < -0.03 and sim.exposed("target") >= EXPOSED
end

local no_tear = {
  -- a tear is the engine's damage event: strain over the limit for the tissue's tear_duration
  -- (5 ms), so a one-step spike where a jaw touches a light sheet node does not count
  when = function() return sim.count("tissue_damage") > 0 end,
  message = "the peritoneum tore (strain over the tear limit)",
  critical = true,
}

step "reach" {
  instruction = "Bring the grasper to the free edge of the peritoneal flap.",
  done = function() return sim.tip_distance("grasper", "flap_edge") < 0.006 end,
  time_limit = 40,
  hints = { "The free edge is the one farthest from the hinge, nearest to your port." },
  fail = { no_tear },
}

step "grasp" {
  instruction = "Close the jaws on the free edge of the flap.",
  done = holding_flap,
  time_limit = 40,
  hints = { { after = 8, text = "Open the jaws, place them around the edge, then close." } },
  fail = { no_tear },
}

step "retract" {
  instruction = "Fold the flap back over its attached edge until the target is exposed.",
  done = retracted,
  time_limit = 40,
  hints = { { after = 10, text = "Lift and fold the flap back over its attached edge." } },
  fail = {
    no_tear,
    { when = function() return not holding_flap() end, message = "the flap slipped out of the jaws" },
  },
}

step "hold" {
  instruction = "Hold the flap so the target stays exposed for 3 seconds.",
  done = retracted,
  hold = 3,
  time_limit = 20,
  fail = {
    no_tear,
    { when = function() return not holding_flap() end, message = "the flap was dropped before 3 s" },
  },
}

step "release" {
  instruction = "Open the jaws and release the flap.",
  done = function() return sim.grasped("grasper") == 0 end,
  time_limit = 20,
}

on_grasp_missed(function(events)
  misses = misses + #events
  sim.hint("The jaws closed on nothing: aim for the edge of the flap.")
end)

on_force(function(events)
  for _, e in ipairs(events) do
    sim.emit("excess_force", { instrument = e.instrument, force = e.force })
  end
end)

-- scoring -------------------------------------------------------------------------------------

scoring {
  pass = 70,
  metrics = {
    { metric = "total_time", label = "time to complete", unit = "s", benchmark = 12, tolerance = 25 },
    { metric = "path_length", instrument = "grasper", label = "path length", unit = "m",
      benchmark = 0.15, tolerance = 0.25 },
    { metric = "force_peak", instrument = "grasper", label = "peak force", unit = "N",
      benchmark = 1.5, tolerance = 2.0, weight = 2 },
    { metric = "time_above_force_threshold", instrument = "grasper", label = "time above 2.5 N",
      unit = "s", benchmark = 0, tolerance = 1.0, weight = 2 },
    { metric = "smoothness_ldlj", instrument = "grasper", label = "smoothness (LDLJ)",
      benchmark = -8, tolerance = 8, better = "higher" },
    { metric = "missed_grasps", label = "missed grasps", unit = "count", benchmark = 0, tolerance = 2,
      value = function() return misses end },
  },
  critical = {
    { event = "tissue_damage", description = "the peritoneum tore (strain over the tear limit)" },
  },
  settings = { force_threshold = 2.5 },
}

-- scripted trainees ---------------------------------------------------------------------------

local start = { 0, 0.05, 0.03 }

trajectory "expert" {
  instrument = "grasper",
  description = "smooth, short path, moderate force",
  keys = {
    { t = 0.0, tip = start },
    { t = 1.5, tip = { 0, 0.024, 0.008 } },
    { t = 2.2, tip = { 0, 0.021, 0.0035 } },
    { t = 2.6, tip = { 0, 0.021, 0.0035 }, jaw = "closed" },
    { t = 4.0, tip = { 0, -0.01, 0.045 }, jaw = "closed" },
    { t = 5.5, tip = { 0, -0.07, 0.012 }, jaw = "closed" },
    { t = 9.8, tip = { 0, -0.07, 0.012 }, jaw = "closed" },
    { t = 10.1, tip = { 0, -0.07, 0.012 } },
    { t = 11.3, tip = { 0, -0.05, 0.05 } },
  },
}

trajectory "novice" {
  instrument = "grasper",
  description = "long wandering path, jerky, misses the first grasp, presses into the wall, over-retracts",
  keys = {
    { t = 0.0, tip = start },
    { t = 0.8, tip = { 0.025, 0.045, 0.02 } },
    { t = 1.4, tip = { -0.02, 0.035, 0.018 } },
    { t = 2.0, tip = { 0.01, 0.034, 0.014 } },
    { t = 2.4, tip = { 0.0, 0.032, 0.012 } },
    { t = 2.7, tip = { 0.0, 0.032, 0.012 }, jaw = "closed" },   -- closes on nothing
    { t = 3.1, tip = { 0.0, 0.032, 0.012 } },
    { t = 3.5, tip = { 0.012, 0.03, 0.010 } },
    { t = 3.9, tip = { -0.004, 0.032, -0.004 } },               -- pushes into the wall beyond the flap
    { t = 4.4, tip = { 0.0, 0.031, -0.006 } },
    { t = 5.0, tip = { 0.0, 0.026, 0.010 } },
    { t = 5.8, tip = { 0.0, 0.021, 0.0035 } },
    { t = 6.1, tip = { 0.0, 0.021, 0.0035 }, jaw = "closed" },
    { t = 6.5, tip = { 0.012, 0.0, 0.035 }, jaw = "closed" },
    { t = 6.9, tip = { -0.012, -0.02, 0.05 }, jaw = "closed" },
    { t = 7.4, tip = { 0.0, -0.105, 0.004 }, jaw = "closed" },  -- over-retracts: stretches the flap past its tear limit
    { t = 8.0, tip = { 0.01, -0.095, 0.02 }, jaw = "closed" },
    { t = 8.6, tip = { -0.008, -0.10, 0.008 }, jaw = "closed" },
    { t = 13.0, tip = { 0.0, -0.095, 0.012 }, jaw = "closed" },
    { t = 13.4, tip = { 0.0, -0.095, 0.012 } },
    { t = 14.4, tip = { 0.03, 0.0, 0.05 } },
  },
}
