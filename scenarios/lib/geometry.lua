-- Small vector helpers for scenarios: require("geometry").
local M = {}

function M.add(a, b) return { a[1] + b[1], a[2] + b[2], a[3] + b[3] } end
function M.sub(a, b) return { a[1] - b[1], a[2] - b[2], a[3] - b[3] } end
function M.scale(a, s) return { a[1] * s, a[2] * s, a[3] * s } end
function M.dot(a, b) return a[1] * b[1] + a[2] * b[2] + a[3] * b[3] end
function M.norm(a) return math.sqrt(M.dot(a, a)) end
function M.unit(a) return M.scale(a, 1 / M.norm(a)) end
function M.lerp(a, b, s) return M.add(a, M.scale(M.sub(b, a), s)) end

-- Scope axis of an angled laparoscope at `port` whose tilted view (scope_angle, rad) looks at `at`.
function M.scope_axis(port, at, scope_angle)
  local view = M.unit(M.sub(at, port))
  local up = M.unit(M.sub({ 0, 0, 1 }, M.scale(view, view[3])))
  return M.sub(M.scale(view, math.cos(scope_angle)), M.scale(up, math.sin(scope_angle)))
end

return M
