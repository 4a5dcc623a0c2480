-- The authoring tutorial's final scenario (docs/authoring.md builds it step by step).
-- A membrane pinned along one edge; grasp the free edge, lift it 2 cm, hold 1 s, release.

scenario {
  name = "lift_sheet",
  title = "Lift a membrane",
  duration = 30,
}

tissue "sheet" {
  material = { base = "peritoneum", tear_strain = 0.5 },
  model = "wang-ch5",
  grid = { nx = 9, ny = 7, dx = 0.005, dy = 0.005, flexion = true },
  origin = { -0.02, -0.015, 0 },
  fixed = "pinned_edge",
  substeps = 4,
  gravity_scale = 0,
  contact_damping = 0.001,
}

region "pinned_edge" { tissue = "sheet", box = { min = { -1, -0.0151, -1 }, max = { 1, -0.0149, 1 } } }
region "free_edge" { tissue = "sheet", box = { min = { -1, 0.0149, -1 }, max = { 1, 0.0151, 1 } } }

port "right" { position = { 0, 0.12, 0.10 } }
instrument "grasper" { port = "right", tip = { 0, 0.04, 0.03 }, grasp_damping = 0.001 }

local function edge_height()
  local _, _, z = sim.region_center("free_edge")
  return z
end

step "reach" {
  instruction = "Move the grasper to the free edge of the sheet.",
  done = function() return sim.tip_distance("grasper", "free_edge") < 0.006 end,
  time_limit = 10,
}

step "grasp" {
  instruction = "Close the jaws on the free edge.",
  done = function() return sim.grasped_in("grasper", "free_edge") > 0 end,
  time_limit = 10,
  hints = { { after = 3, text = "Close the jaws when they are around the edge." } },
}

step "lift" {
  instruction = "Lift the edge 2 cm and hold it there for 1 s.",
  done = function() return edge_height() > 0.02 end,
  hold = 1,
  time_limit = 10,
  fail = {
    { when = function() return sim.grasped("grasper") == 0 end, message = "the edge slipped" },
    { when = function() return sim.strain("sheet") > 0.5 end, message = "the sheet tore", critical = true },
  },
}

step "release" {
  instruction = "Open the jaws.",
  done = function() return sim.grasped("grasper") == 0 end,
  time_limit = 10,
}

local lifts = 0
on_grasp(function(events) lifts = lifts + #events end)

scoring {
  pass = 60,
  metrics = {
    { metric = "total_time", unit = "s", benchmark = 5, tolerance = 10 },
    { metric = "path_length", instrument = "grasper", unit = "m", benchmark = 0.1, tolerance = 0.2 },
    { metric = "grasps", unit = "count", benchmark = 1, tolerance = 2, value = function() return lifts end },
  },
}

trajectory "demo" {
  instrument = "grasper",
  keys = {
    { t = 0.0, tip = { 0, 0.04, 0.03 } },
    { t = 1.0, tip = { 0, 0.016, 0.0035 } },
    { t = 1.3, tip = { 0, 0.016, 0.0035 }, jaw = "closed" },
    { t = 2.5, tip = { 0, 0.014, 0.03 }, jaw = "closed" },
    { t = 4.5, tip = { 0, 0.014, 0.03 }, jaw = "closed" },
    { t = 4.8, tip = { 0, 0.014, 0.03 } },
    { t = 5.5, tip = { 0, 0.03, 0.05 } },
  },
}
