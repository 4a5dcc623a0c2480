-- Drill: the landmarks of the inguinal region, seen from inside the abdomen (TAPP view).
--
-- The trainee touches each landmark through the peritoneum with a probe when its name is shown.
-- Touching the peritoneum over a danger zone (triangle of doom: between the vas deferens and the
-- spermatic vessels, over the external iliac vessels; triangle of pain: lateral to the spermatic
-- vessels below the iliopubic tract) is a critical error. Landmarks that lie inside a danger zone's
-- footprint (the external iliac vessels, the internal ring at the triangle's apex, the spermatic
-- vessels over the triangle of pain) are for the trainee to see, not to touch.
--
--   trocar run scenarios/drills/landmarks.lua [--param side=left] [--param defect=direct]
--              [--device scripted:expert | scripted:novice]
scenario {
  name = "landmarks",
  title = "Landmarks of the inguinal region",
  version = "1",
  description = "Identify the landmarks of the myopectineal orifice; keep out of the triangles of doom and pain",
  dt = 0.001,
  duration = 120,
}

local anatomy = require("anatomy")
local side = param "side" { default = "right", choices = anatomy.sides, description = "which groin" }
local defect = param "defect" { default = "indirect", choices = anatomy.defects, description = "hernia type" }
local scene = anatomy.inguinal { side = side, defect = defect }
local mirror = side == "left" and -1 or 1  -- the left side is the right one mirrored in x

-- the targets, medial to lateral as a surgeon names them; those inside a danger zone are left out
local ORDER = { "pubic_tubercle", "coopers_ligament", "femoral_canal", "iliopubic_tract",
  "inferior_epigastric_vessels", "internal_ring", "vas_deferens", "spermatic_vessels" }
-- A danger zone's footprint, seen from the scope: within half its radius of its centre (x-y).
-- The manifest's sphere of a triangle reaches past its outline; half of it stays inside.
local DANGER_FRACTION = 0.5
local function in_danger(x, y)
  for _, d in ipairs(scene.danger) do
    local dist, radius = anatomy.footprint(scene, d, x, y)
    if dist <= DANGER_FRACTION * radius then return d end
  end
  return nil
end
local targets = {}
for _, name in ipairs(ORDER) do
  local r = anatomy.region(scene, name)
  if not in_danger(r.centre[1], r.centre[2]) then targets[#targets + 1] = r end
end

-- ports at the umbilicus (scope) and lateral to it on the side being repaired (m)
port "working" { position = { mirror * 0.09, 0.14, 0.11 } }
local top = anatomy.sheet_top(scene)
local safe = top + 0.012  -- m, travel height above everything
local mpo = anatomy.region(scene, "myopectineal_orifice")
local start = { mpo.centre[1], mpo.centre[2] + 0.02, safe }
instrument "probe" {
  kind = "grasper",
  port = "working",
  tip = start,
  force_threshold = 2.0,
  grasp_damping = 0.001,
}

local g = require("geometry")
local scope_port = { mirror * 0.01, 0.16, 0.14 }
camera {
  position = scope_port,
  direction = g.scope_axis(scope_port, mpo.centre, math.rad(30)),
  up = { 0, 0, 1 },  -- the z-up frame g.scope_axis assumes (with { 0, 1, 0 } the view missed the scene)
  scope_angle = math.rad(30),
}

-- the procedure -------------------------------------------------------------------------------

local TOUCH_RADIUS = 0.006  -- m: the probe touches the peritoneum within 6 mm (x-y) of the landmark
local function touching(r)
  if not sim.in_contact("probe", "peritoneum") then return false end
  local x, y = sim.tip("probe")
  return math.sqrt((x - r.centre[1]) ^ 2 + (y - r.centre[2]) ^ 2) <= TOUCH_RADIUS
end

local entered = nil  -- the danger zone the probe touched, if any
on_tick(function()
  if entered == nil and sim.in_contact("probe", "peritoneum") then
    local x, y = sim.tip("probe")
    local d = in_danger(x, y)
    if d then
      entered = d
      sim.emit("danger_touch", { zone = d })
    end
  end
end)
local no_danger = {
  when = function() return entered ~= nil end,
  message = "the probe touched the peritoneum over a danger zone (triangle of doom or of pain)",
  critical = true,
}
local torn = false
on_tear(function(events)
  for _, e in ipairs(events) do if e.tissue == "peritoneum" then torn = true end end
end)
local no_tear = { when = function() return torn end, message = "the peritoneum tore", critical = true }

for i, r in ipairs(targets) do
  step("touch_" .. r.name) {
    instruction = ("(%d/%d) Touch the %s."):format(i, #targets, anatomy.labels[r.name] or r.name),
    done = function() return touching(r) end,
    hold = 0.2,
    time_limit = 30,
    hints = { { after = 10, text = "Look for the " .. (anatomy.labels[r.name] or r.name) .. " under the peritoneum." } },
    fail = { no_danger, no_tear },
  }
end

-- scoring -------------------------------------------------------------------------------------

scoring {
  pass = 70,
  metrics = {
    { metric = "total_time", label = "time to complete", unit = "s", benchmark = 2.6 * #targets, tolerance = 30 },
    { metric = "path_length", instrument = "probe", label = "path length", unit = "m",
      benchmark = 0.1 * #targets, tolerance = 0.6 },
    { metric = "force_peak", instrument = "probe", label = "peak tissue force", unit = "N",
      benchmark = 1.0, tolerance = 2.0, weight = 2, growing = true },
    { metric = "tissue_strain_peak.peritoneum", label = "peritoneum strain (of tear limit)", unit = "1",
      benchmark = 0.6, tolerance = 0.4, weight = 2, growing = true },
  },
  critical = {
    { event = "danger_touch", description = "touched the peritoneum over a danger zone" },
    { event = "tear", description = "tissue damage (strain over a tissue's tear limit)" },
  },
  settings = { force_threshold = 2.0 },
}

-- scripted trainees ---------------------------------------------------------------------------
-- The expert visits each target: over it at the travel height, down until the probe presses the
-- peritoneum 2 mm below its rest height, a short hold, back up. The novice does the first target,
-- then presses the peritoneum in the middle of the triangle of doom.

local PRESS = 0.002  -- m below the sheet's rest height
local function visit(keys, t, r, dwell)
  local x, y = r.centre[1], r.centre[2]
  local h = anatomy.sheet_height(scene, x, y)
  keys[#keys + 1] = { t = t + 0.9, tip = { x, y, safe } }
  keys[#keys + 1] = { t = t + 1.5, tip = { x, y, h + 0.004 } }
  keys[#keys + 1] = { t = t + 1.9, tip = { x, y, h - PRESS } }
  keys[#keys + 1] = { t = t + 1.9 + dwell, tip = { x, y, h - PRESS } }
  keys[#keys + 1] = { t = t + 2.3 + dwell, tip = { x, y, safe } }
  return t + 2.3 + dwell
end

local expert = { { t = 0, tip = start } }
local t = 0
for _, r in ipairs(targets) do t = visit(expert, t, r, 0.4) end
trajectory "expert" { instrument = "probe", description = "each landmark in order, a gentle 2 mm press", keys = expert }

local novice = { { t = 0, tip = start } }
t = visit(novice, 0, targets[1], 0.4)
local doom = anatomy.region(scene, "triangle_of_doom")
t = visit(novice, t + 1.0, doom, 1.0)  -- presses over the iliac vessels
trajectory "novice" { instrument = "probe", description = "touches the first landmark, then the triangle of doom", keys = novice }
