// camera { position =, direction =, up =, scope_angle =, fov = }: the laparoscope (at most one).
#include "scene_readers.h"

namespace trocar::lua::detail {

void read_camera(ScenePass& p, const Decl& d, bool duplicate) {
  lua_State* L = p.L;
  WorldDef& w = p.s.world;
  lua_rawgeti(L, LUA_REGISTRYINDEX, d.body);
  DeclReader r(L, -1, "camera", "camera", d.where, p.problems);
  if (duplicate) r.problem("camera {} is declared more than once");
  w.camera.present = true;
  const limits::CameraLimits& b = limits::camera;
  w.camera.port = r.bounded_vec3("position", {}, limits::world.coordinate);
  w.camera.direction = r.bounded_vec3("direction", w.camera.direction, b.direction);
  w.camera.up = r.bounded_vec3("up", w.camera.up, b.direction);
  w.camera.scope_angle = r.bounded("scope_angle", w.camera.scope_angle, b.scope_angle);
  w.camera.fov = r.bounded("fov", w.camera.fov, b.fov);
  if (norm(w.camera.direction) == 0.0) r.problem("camera: direction must not be zero");
  lua_pop(L, 1);
}

}  // namespace trocar::lua::detail
