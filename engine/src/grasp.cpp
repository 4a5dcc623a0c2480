// Grasping: when a grasper's jaws close, the tissue nodes between the open jaws are held by
// zero-rest-length springs to points fixed in the jaw frame; opening the jaws releases them.
// Closing on nothing is allowed and recorded as a grasp-missed event.
#include <algorithm>
#include <cmath>

#include "world_impl.h"

namespace trocar {

namespace {

// Is x between the open jaws? Jaw frame at the hinge: a along the axis, y in the opening plane,
// z across it. The wedge widens with a (half angle = jaw_opening / 2); everything is padded by the
// jaw radius, a fixed node reach (kGraspNodeReach, the same on every mesh) and the grasp margin.
bool between_jaws(const InstrumentDef& d, const InstrumentPose& p, const Vec3& x,
                  detail::GraspRecord* rec) {
  const double node_radius = detail::kGraspNodeReach;
  const Vec3 u = cross(p.jaw_plane_normal, p.axis);
  const Vec3 r = x - p.hinge;
  const double a = dot(r, p.axis);
  const double y = dot(r, u);
  const double z = dot(r, p.jaw_plane_normal);
  const double pad = d.jaw_radius + node_radius + d.grasp_margin;
  if (a < -d.grasp_margin || a > d.jaw_length + pad) return false;
  const double half_width = std::max(a, 0.0) * std::tan(0.5 * d.jaw_opening) + pad;
  if (std::abs(y) > half_width || std::abs(z) > pad) return false;
  rec->a = a;
  rec->y = y;
  rec->z = z;
  return true;
}

}  // namespace

void World::Impl::update_grasps_at_step_start() {
  for (std::size_t ii = 0; ii < instruments.size(); ++ii) {
    detail::InstrumentRuntime& inst = instruments[ii];
    const bool was_closed = inst.applied.jaw_closed;
    const bool now_closed = inst.input.jaw_closed;
    if (was_closed == now_closed || inst.def.kind != InstrumentKind::kGrasper) continue;
    const InstrumentId iid = instrument_id(static_cast<std::int32_t>(ii));

    if (!now_closed) {
      // release: one event per tissue, in tissue order
      for (std::size_t ti = 0; ti < tissues.size(); ++ti) {
        std::int32_t n = 0;
        for (const detail::GraspRecord& g : inst.grasps) {
          if (g.tissue == static_cast<std::int32_t>(ti)) {
            ++n;
            --tissues[ti].held[static_cast<std::size_t>(g.node)];
          }
        }
        if (n > 0) {
          ev_release.push_back({iid, tissue_id(static_cast<std::int32_t>(ti)), n, time});
          ++inst.counts.release;
          ++counts.release;
        }
      }
      inst.grasps.clear();
      inst.grasped_public.clear();
      continue;
    }

    // close: the jaws take one tissue layer, the one with a node nearest their axis (a flap lying
    // on the wall is grasped without the wall); its nodes between the still-open jaws are held
    std::int32_t layer = -1;
    double layer_dist = 0.0;
    for (std::size_t ti = 0; ti < tissues.size(); ++ti) {
      const detail::TissueRuntime& t = tissues[ti];
      for (const std::int32_t node : t.surface_nodes) {
        if (t.model.node_kind[static_cast<std::size_t>(node)] != NodeKind::kFree) continue;
        detail::GraspRecord rec;
        if (!between_jaws(inst.def, inst.pose, t.state.pos[static_cast<std::size_t>(node)], &rec)) {
          continue;
        }
        const double d = std::hypot(rec.y, rec.z);
        if (layer < 0 || d < layer_dist) {
          layer = static_cast<std::int32_t>(ti);
          layer_dist = d;
        }
      }
    }
    if (layer >= 0) {
      detail::TissueRuntime& t = tissues[static_cast<std::size_t>(layer)];
      std::int32_t n = 0;
      for (const std::int32_t node : t.surface_nodes) {
        if (t.model.node_kind[static_cast<std::size_t>(node)] != NodeKind::kFree) continue;
        detail::GraspRecord rec;
        if (!between_jaws(inst.def, inst.pose, t.state.pos[static_cast<std::size_t>(node)], &rec)) {
          continue;
        }
        rec.tissue = layer;
        rec.node = node;
        inst.grasps.push_back(rec);
        inst.grasped_public.push_back({tissue_id(layer), node});
        ++t.held[static_cast<std::size_t>(node)];
        ++n;
      }
      ev_grasp.push_back({iid, tissue_id(layer), n, time});
      ++inst.counts.grasp;
      ++counts.grasp;
    }
    if (inst.grasps.empty()) {
      ev_grasp_missed.push_back({iid, inst.pose.tip, time});
      ++inst.counts.grasp_missed;
      ++counts.grasp_missed;
    }
  }
}

}  // namespace trocar
