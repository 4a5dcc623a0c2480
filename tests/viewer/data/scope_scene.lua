-- The scope-view test scene (tests/viewer/scope_view_test.cpp and its golden image): a textured
-- abdominal wall, a vein-like landmark lying on it, a translucent peritoneum over both, and
-- an open grasper in the middle of a 30-degree scope's view. Units: m; z is up, the wall's top face
-- is z = 0.

scenario { name = "scope_scene", title = "Scope view test scene", duration = 1 }

local g = require("geometry")

-- 14 x 12 x 1 cm of wall with an author's texture (muscle fibres, 4 cm per repeat)
tissue "wall" {
  material = "abdominal-wall",
  model = "wang-ch7",
  cubic = { nx = 15, ny = 13, nz = 2, spacing = 0.01 },
  origin = { -0.07, -0.06, -0.01 },
  fixed = { min = { -1, -1, -1 }, max = { 1, 1, 1 } },
  texture = "tests/data/textures/fibres_128.png",
  texture_scale = 0.04,
  specular = 0.35,
}

-- the landmark: a 4 x 0.6 x 0.4 cm blue bar (a vein) on the wall, under the peritoneum
tissue "vein" {
  material = "abdominal-wall",
  model = "wang-ch7",
  cubic = { nx = 11, ny = 2, nz = 2, spacing = 0.004 },
  origin = { -0.035, 0.004, 0.0002 },
  fixed = { min = { -1, -1, -1 }, max = { 1, 1, 1 } },
  color = { 0.20, 0.28, 0.80 },
  specular = 0.6,
  collide = false,
}

-- the peritoneum: 7.5 x 10 cm, 6 mm above the wall, translucent and wet, the procedural texture;
-- the wall's right part (x > 1.5 cm) is bare
tissue "peritoneum" {
  material = "peritoneum",
  model = "wang-ch5",
  grid = { nx = 16, ny = 21, dx = 0.005, dy = 0.005, flexion = true },
  origin = { -0.06, -0.05, 0.006 },
  fixed = { min = { -1, -1, -1 }, max = { 1, 1, 1 } },
  opacity = 0.55,
  specular = 0.9,
  gravity_scale = 0,
}

port "right" { position = { 0.07, 0.09, 0.10 } }
instrument "grasper" {
  kind = "grasper",
  port = "right",
  tip = { 0.012, 0.018, 0.02 },
  jaw_opening = 1.0,
  jaw_radius = 0.0015,
}

local scope_port = { 0, -0.09, 0.10 }
camera {
  position = scope_port,
  direction = g.scope_axis(scope_port, { 0, 0.005, 0 }, math.rad(30)),
  up = { 0, 0, 1 },
  scope_angle = math.rad(30),
}

step "look" { instruction = "Look at the scene.", done = function() return false end }
