// Tool-tissue contact: Bullet btDbvt broadphase over per-node spheres, capsule-vs-sphere narrow
// phase, penalty springs applied as step.h Attachments, reaction summed on the instrument.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "world_impl.h"

namespace trocar::detail {

namespace {

btDbvtVolume node_box(const Vec3& p, double r) {
  const btVector3 lo(static_cast<btScalar>(p.x - r), static_cast<btScalar>(p.y - r),
                     static_cast<btScalar>(p.z - r));
  const btVector3 hi(static_cast<btScalar>(p.x + r), static_cast<btScalar>(p.y + r),
                     static_cast<btScalar>(p.z + r));
  return btDbvtVolume::FromMM(lo, hi);
}

struct CollectLeaves : btDbvt::ICollide {
  std::vector<std::int32_t>* out = nullptr;
  void Process(const btDbvtNode* leaf) override { out->push_back(leaf->dataAsInt); }
};

}  // namespace

NodeTree::~NodeTree() { tree_.clear(); }

void NodeTree::build(const std::vector<Vec3>& sample_pos, double radius) {
  tree_.clear();
  radius_ = radius;
  // leaves are fattened by half a radius so small motions do not re-insert them
  fatten_ = 0.5 * radius;
  leaves_.assign(sample_pos.size(), nullptr);
  for (std::size_t i = 0; i < sample_pos.size(); ++i) {
    btDbvtNode* leaf = tree_.insert(node_box(sample_pos[i], radius + fatten_), nullptr);
    leaf->dataAsInt = static_cast<int>(i);
    leaves_[i] = leaf;
  }
  stack_.reserve(256);
}

void NodeTree::refit(const std::vector<Vec3>& sample_pos) {
  for (std::size_t i = 0; i < leaves_.size(); ++i) {
    btDbvtVolume box = node_box(sample_pos[i], radius_);
    // re-inserts the leaf only when the sample left its fattened box
    tree_.update(leaves_[i], box, static_cast<btScalar>(fatten_));
  }
}

void NodeTree::query(const Vec3& lo, const Vec3& hi, std::vector<std::int32_t>& out) {
  const btDbvtVolume box = btDbvtVolume::FromMM(
      btVector3(static_cast<btScalar>(lo.x), static_cast<btScalar>(lo.y), static_cast<btScalar>(lo.z)),
      btVector3(static_cast<btScalar>(hi.x), static_cast<btScalar>(hi.y), static_cast<btScalar>(hi.z)));
  CollectLeaves collect;
  collect.out = &out;
  tree_.collideTVNoStackAlloc(tree_.m_root, box, stack_, collect);
}

// WorldState::broadphase_boxes holds the boxes as float: exact for the single-precision Bullet build
static_assert(sizeof(btScalar) == sizeof(float), "Trocar uses Bullet's single-precision build");

void NodeTree::get_leaf_boxes(float* out) const {
  for (std::size_t i = 0; i < leaves_.size(); ++i) {
    const btVector3& lo = leaves_[i]->volume.Mins();
    const btVector3& hi = leaves_[i]->volume.Maxs();
    float* b = out + 6 * i;
    b[0] = lo.x();
    b[1] = lo.y();
    b[2] = lo.z();
    b[3] = hi.x();
    b[4] = hi.y();
    b[5] = hi.z();
  }
}

void NodeTree::set_leaf_boxes(const float* boxes) {
  for (std::size_t i = 0; i < leaves_.size(); ++i) {
    const float* b = boxes + 6 * i;
    btDbvtVolume box = btDbvtVolume::FromMM(btVector3(b[0], b[1], b[2]), btVector3(b[3], b[4], b[5]));
    tree_.update(leaves_[i], box);
  }
}

}  // namespace trocar::detail

namespace trocar {

using detail::Capsule;
using detail::ContactRecord;

namespace {

void update_sample_positions(detail::TissueRuntime& t) {
  const std::size_t ns = t.surface_nodes.size();
  for (std::size_t i = 0; i < ns; ++i) {
    t.sample_pos[i] = t.state.pos[static_cast<std::size_t>(t.surface_nodes[i])];
    t.sample_normal[i] = Vec3{};
  }
  for (std::size_t k = 0; k < t.model.surface_triangles.size(); ++k) {
    const Triangle& tri = t.model.surface_triangles[k];
    const Vec3& a = t.state.pos[static_cast<std::size_t>(tri.v[0])];
    const Vec3& b = t.state.pos[static_cast<std::size_t>(tri.v[1])];
    const Vec3& c = t.state.pos[static_cast<std::size_t>(tri.v[2])];
    t.sample_pos[ns + k] = (a + b + c) / 3.0;
    const Vec3 area_normal = cross(b - a, c - a);  // |.| = 2 area; outward for CCW-from-outside
    const double len = norm(area_normal);
    t.sample_normal[ns + k] = len > 0.0 ? area_normal / len : Vec3{0.0, 0.0, 1.0};
    for (int j = 0; j < 3; ++j) {
      const std::int32_t smp = t.node_sample[static_cast<std::size_t>(tri.v[j])];
      t.sample_normal[static_cast<std::size_t>(smp)] += area_normal;
    }
  }
  for (std::size_t i = 0; i < ns; ++i) {
    const double len = norm(t.sample_normal[i]);
    t.sample_normal[i] = len > 0.0 ? t.sample_normal[i] / len : Vec3{0.0, 0.0, 1.0};
  }
}

}  // namespace

}  // namespace trocar

namespace trocar::detail {

// Lumped rest surface area of every node (m^2): a third of each surface triangle it is a corner
// of; for a model without triangles (every node is a surface node) the square of the mean
// structural spring length. Allocates once, on the first sub-step of a tissue.
void prepare_contact_scratch(TissueRuntime& t) {
  const std::size_t n = static_cast<std::size_t>(t.model.node_count());
  if (t.node_area.size() == n) return;
  t.node_area.assign(n, 0.0);
  t.contact_f.assign(n, Vec3{});
  t.contact_cv.assign(n, Vec3{});
  t.contact_c.assign(n, 0.0);
  t.contact_depth.assign(n, 0.0);
  if (t.contact_k.size() != n) t.contact_k.assign(n, 0.0);
  t.contact_touched.clear();
  t.contact_touched.reserve(n);
  if (!t.model.surface_triangles.empty()) {
    for (const Triangle& tri : t.model.surface_triangles) {
      const Vec3& a = t.model.node_rest_pos[static_cast<std::size_t>(tri.v[0])];
      const Vec3& b = t.model.node_rest_pos[static_cast<std::size_t>(tri.v[1])];
      const Vec3& c = t.model.node_rest_pos[static_cast<std::size_t>(tri.v[2])];
      const double area = 0.5 * norm(cross(b - a, c - a));
      for (int k = 0; k < 3; ++k) t.node_area[static_cast<std::size_t>(tri.v[k])] += area / 3.0;
    }
  } else {
    const double edge = t.node_radius / 0.4;  // the mean structural edge (see create_world)
    for (std::size_t i = 0; i < n; ++i) t.node_area[i] = edge * edge;
  }
}

}  // namespace trocar::detail

namespace trocar {

namespace {

// The tool's penetration at one surface point x with surface normal nrm (unit; outward for a
// closed surface). Returns the depth (m, 0 if none) and sets the push direction and the tool's
// velocity there. The push is along the normal, not radially from the tool: inwards for a volume,
// away from the side the tool was on at the previous sub-step for a sheet, so a thin tip tents a
// sheet instead of slipping through it, and a tool that has pushed a point past its own axis keeps
// pushing it forwards, never back through.
double point_depth(const Capsule* caps, int ncap, const Vec3& x, const Vec3& nrm, bool closed,
                   double pad, double h, Vec3* push_out, Vec3* vel_out) {
  double best = 0.0;
  for (int c = 0; c < ncap; ++c) {
    double s = 0.0;
    const Vec3 q = detail::closest_on_segment(caps[c].p0, caps[c].p1, x, &s);
    const double reach = caps[c].radius + pad;
    const Vec3 r = x - q;
    if (norm2(r) > 4.0 * reach * reach) continue;  // far: cheap reject
    Vec3 push = -1.0 * nrm;
    if (!closed) {
      const Vec3 q_prev = q - h * ((1.0 - s) * caps[c].v0 + s * caps[c].v1);
      push = dot(x - q_prev, nrm) >= 0.0 ? nrm : -1.0 * nrm;
    }
    const double along = dot(r, push);
    const double lateral2 = norm2(r - along * push);
    if (lateral2 >= reach * reach || along < -reach) continue;
    // clearance along the push direction from the capsule's cross-section at this lateral offset
    const double depth = std::sqrt(reach * reach - lateral2) - along;
    if (depth > best) {
      best = depth;
      *push_out = push;
      *vel_out = (1.0 - s) * caps[c].v0 + s * caps[c].v1;
    }
  }
  return best;
}

}  // namespace

void World::Impl::detect_contacts(double h) {
  contacts.clear();
  for (detail::TissueRuntime& t : tissues) {
    if (!t.collide || t.sample_pos.empty()) continue;
    detail::prepare_contact_scratch(t);
    update_sample_positions(t);
    t.tree->refit(t.sample_pos);
    // how far a triangle reaches from its centroid (the broad phase holds the centroids)
    double reach2 = 0.0;
    const std::size_t ns = t.surface_nodes.size();
    for (std::size_t k = 0; k < t.model.surface_triangles.size(); ++k) {
      const Triangle& tri = t.model.surface_triangles[k];
      for (int j = 0; j < 3; ++j)
        reach2 = std::max(reach2, norm2(t.state.pos[static_cast<std::size_t>(tri.v[j])] - t.sample_pos[ns + k]));
    }
    t.centroid_reach = std::sqrt(reach2);
  }
  for (std::size_t ii = 0; ii < instruments.size(); ++ii) {
    detail::InstrumentRuntime& inst = instruments[ii];
    Capsule caps[3];
    const int ncap = detail::instrument_capsules(inst.def, inst.pose, prev_poses[ii], h, caps);
    // one box around all capsules of the instrument
    Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
            std::numeric_limits<double>::max()};
    Vec3 hi = -lo;
    double min_radius = std::numeric_limits<double>::max();
    for (int c = 0; c < ncap; ++c) {
      min_radius = std::min(min_radius, caps[c].radius);
      for (const Vec3& p : {caps[c].p0, caps[c].p1}) {
        for (int k = 0; k < 3; ++k) {
          lo[k] = std::min(lo[k], p[k] - caps[c].radius);
          hi[k] = std::max(hi[k], p[k] + caps[c].radius);
        }
      }
    }
    // quadrature spacing on a triangle: below the thinnest capsule's radius, so a capsule lying in
    // the surface always covers a quadrature point whatever the mesh spacing
    const double quad_spacing = 0.6 * min_radius;
    for (std::size_t ti = 0; ti < tissues.size(); ++ti) {
      detail::TissueRuntime& t = tissues[ti];
      if (!t.collide || t.sample_pos.empty()) continue;
      const std::int32_t ns = static_cast<std::int32_t>(t.surface_nodes.size());
      const bool has_triangles = !t.model.surface_triangles.empty();
      // Penalty pressure per depth (N/m^3): contact_stiffness is N/m per mm^2 of surface, so the
      // force is the integral of kappa * depth over the pressed surface, whatever the mesh.
      const double kappa = t.contact_stiffness / detail::kContactReferenceArea;
      const double c_area = t.contact_damping / detail::kContactReferenceArea;
      // the tool surface: capsule radius + the tissue's contact margin. A model without triangles
      // has only its nodes as samples and keeps the sample radius so a tool cannot slip between them
      const double pad = t.contact_margin + (has_triangles ? 0.0 : t.node_radius);
      const double query_pad = t.contact_margin + (has_triangles ? t.centroid_reach : t.node_radius);
      candidates.clear();
      t.tree->query(lo - Vec3{query_pad, query_pad, query_pad}, hi + Vec3{query_pad, query_pad, query_pad},
                    candidates);
      // sorted so contact order (and float sums) do not depend on the tree's insertion history
      std::sort(candidates.begin(), candidates.end());
      auto deposit = [&](std::int32_t node, double weight, double kq, double cq, double depth,
                         const Vec3& push, const Vec3& vel) {
        const auto u = static_cast<std::size_t>(node);
        if (t.held[u] != 0) return;  // held by jaws: no contact
        if (t.contact_k[u] == 0.0 && t.contact_c[u] == 0.0) t.contact_touched.push_back(node);
        t.contact_k[u] += weight * kq;
        t.contact_f[u] += (weight * kq * depth) * push;
        t.contact_c[u] += weight * cq;
        t.contact_cv[u] += (weight * cq) * vel;
        t.contact_depth[u] = std::max(t.contact_depth[u], depth);
      };
      for (const std::int32_t sample : candidates) {
        if (has_triangles) {
          if (sample < ns) continue;  // triangles are integrated from their centroid leaves
          const Triangle& tri = t.model.surface_triangles[static_cast<std::size_t>(sample - ns)];
          const Vec3& x0 = t.state.pos[static_cast<std::size_t>(tri.v[0])];
          const Vec3& x1 = t.state.pos[static_cast<std::size_t>(tri.v[1])];
          const Vec3& x2 = t.state.pos[static_cast<std::size_t>(tri.v[2])];
          const Vec3& centroid = t.sample_pos[static_cast<std::size_t>(sample)];
          const double cr = std::max({norm(x0 - centroid), norm(x1 - centroid), norm(x2 - centroid)});
          bool near = false;
          for (int c = 0; c < ncap && !near; ++c) {
            double s = 0.0;
            const Vec3 q = detail::closest_on_segment(caps[c].p0, caps[c].p1, centroid, &s);
            const double r = caps[c].radius + pad + cr;
            near = norm2(centroid - q) <= r * r;
          }
          if (!near) continue;
          const Vec3 area_normal = cross(x1 - x0, x2 - x0);
          const double area2 = norm(area_normal);
          if (!(area2 > 0.0)) continue;  // collapsed triangle: no normal, no area
          const Vec3 nrm = area_normal / area2;
          const double max_edge = std::max({norm(x1 - x0), norm(x2 - x1), norm(x0 - x2)});
          const int sub = std::clamp(static_cast<int>(std::ceil(max_edge / quad_spacing)), 1, 48);
          const double inv = 1.0 / sub;
          const double a_q = 0.5 * area2 * inv * inv;  // m^2 per quadrature point
          const double kq = kappa * a_q, cq = c_area * a_q;
          // centroids of the sub^2 triangles of a uniform subdivision: every point stands for the
          // same area and none is shared with a neighbouring triangle
          for (int i = 0; i < sub; ++i) {
            for (int j = 0; i + j < sub; ++j) {
              for (int up = 0; up < 2; ++up) {
                if (up == 1 && i + j > sub - 2) continue;
                const double third = up == 0 ? 1.0 / 3.0 : 2.0 / 3.0;
                const double b1 = (i + third) * inv, b2 = (j + third) * inv, b0 = 1.0 - b1 - b2;
                const Vec3 x = b0 * x0 + b1 * x1 + b2 * x2;
                Vec3 push, vel;
                const double depth = point_depth(caps, ncap, x, nrm, t.closed_surface, pad, h, &push, &vel);
                if (depth <= 0.0) continue;
                deposit(tri.v[0], b0, kq, cq, depth, push, vel);
                deposit(tri.v[1], b1, kq, cq, depth, push, vel);
                deposit(tri.v[2], b2, kq, cq, depth, push, vel);
              }
            }
          }
        } else {
          const std::int32_t node = t.surface_nodes[static_cast<std::size_t>(sample)];
          const Vec3& x = t.sample_pos[static_cast<std::size_t>(sample)];
          const Vec3& nrm = t.sample_normal[static_cast<std::size_t>(sample)];
          Vec3 push, vel;
          const double depth = point_depth(caps, ncap, x, nrm, t.closed_surface, pad, h, &push, &vel);
          if (depth <= 0.0) continue;
          const double a = t.node_area[static_cast<std::size_t>(node)];
          deposit(node, 1.0, kappa * a, c_area * a, depth, push, vel);
        }
      }
      // one penalty spring per touched node: its share of the pressure, anchored where the summed
      // force k (anchor - x) puts it, damped towards the tool's (weighted) velocity
      std::sort(t.contact_touched.begin(), t.contact_touched.end());
      for (const std::int32_t node : t.contact_touched) {
        const auto u = static_cast<std::size_t>(node);
        const double k = t.contact_k[u];
        if (k > 0.0) {
          ContactRecord rec;
          rec.instrument = static_cast<std::int32_t>(ii);
          rec.tissue = static_cast<std::int32_t>(ti);
          rec.node = node;
          const double fn = norm(t.contact_f[u]);
          rec.normal = fn > 0.0 ? t.contact_f[u] / fn : Vec3{0.0, 0.0, 1.0};
          rec.depth = t.contact_depth[u];
          rec.primary = true;
          rec.spring.node = node;
          rec.spring.anchor = t.state.pos[u] + t.contact_f[u] / k;
          rec.spring.anchor_vel = t.contact_c[u] > 0.0 ? t.contact_cv[u] / t.contact_c[u] : Vec3{};
          rec.spring.stiffness = k;
          rec.spring.damping = t.contact_c[u];
          contacts.push_back(rec);
        }
        t.contact_k[u] = 0.0;
        t.contact_f[u] = Vec3{};
        t.contact_c[u] = 0.0;
        t.contact_cv[u] = Vec3{};
        t.contact_depth[u] = 0.0;
      }
      t.contact_touched.clear();
    }
  }
  cap_contact_stiffness(h);
}

void World::Impl::cap_contact_stiffness(double h) {
  // A contact spring is found at the start of a collision sub-step and then held, its anchor fixed,
  // for the whole sub-step h (s). Symplectic Euler and backward Euler integrate attachments
  // implicitly (step.cpp, implicit_euler.cpp): the node relaxes towards the anchor and cannot
  // overshoot, whatever k/m, so their contact keeps its full stiffness. The thesis's forward Euler
  // and velocity Verlet apply attachments explicitly: a node of mass m (kg) swings on a summed
  // stiffness k (N/m) at w = sqrt(k/m), and for w*h > pi/2 the held spring carries it through the
  // surface within the sub-step (on the flap drill's 12.5 mg sheet nodes 200 N/m at 1 ms is
  // w*h = 4; the depth grew 2.4x every 2 ms until a spring tore). For those two integrators the
  // summed stiffness of a free node is held to (pi/2)^2 m/h^2, damping scaled alike.
  if (contacts.empty() || !(h > 0.0)) return;
  constexpr double kQuarterTurn2 = 2.4674011002723395;  // (pi/2)^2
  const double k_per_kg = kQuarterTurn2 / (h * h);      // N/m per kg of node mass
  auto explicit_attachments = [](Integrator i) {
    return i == Integrator::kForwardEulerWang || i == Integrator::kVelocityVerlet;
  };
  for (const detail::ContactRecord& c : contacts)
    tissues[static_cast<std::size_t>(c.tissue)].contact_k[static_cast<std::size_t>(c.node)] +=
        c.spring.stiffness;
  for (detail::ContactRecord& c : contacts) {
    detail::TissueRuntime& t = tissues[static_cast<std::size_t>(c.tissue)];
    const std::size_t n = static_cast<std::size_t>(c.node);
    const double k_sum = t.contact_k[n];
    const double k_max = t.model.node_mass[n] * k_per_kg;
    if (explicit_attachments(t.settings.integrator) && t.model.node_kind[n] == NodeKind::kFree &&
        k_max > 0.0 && k_sum > k_max) {
      const double scale = k_max / k_sum;
      c.spring.stiffness *= scale;
      c.spring.damping *= scale;
    }
    t.attachments.push_back(c.spring);
  }
  for (const detail::ContactRecord& c : contacts)
    tissues[static_cast<std::size_t>(c.tissue)].contact_k[static_cast<std::size_t>(c.node)] = 0.0;
}

namespace {
Vec3 spring_force_on_node(const Attachment& a, const TissueState& s) {
  const std::size_t i = static_cast<std::size_t>(a.node);
  return a.stiffness * (a.anchor - s.pos[i]) + a.damping * (a.anchor_vel - s.vel[i]);
}
void add_outer(Mat3& m, const Vec3& n, double k) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) -= k * n[r] * n[c];
}
}  // namespace

void World::Impl::accumulate_instrument_forces() {
  for (detail::InstrumentRuntime& inst : instruments) {
    inst.force = Vec3{};
    inst.contact_count = 0;
    inst.force_model.stiffness = Mat3{};
    std::fill(inst.contact_per_tissue.begin(), inst.contact_per_tissue.end(), 0);
  }
  // contacts: the node is pushed by k*(anchor - x); the instrument feels the opposite
  for (const ContactRecord& c : contacts) {
    detail::InstrumentRuntime& inst = instruments[static_cast<std::size_t>(c.instrument)];
    const TissueState& s = tissues[static_cast<std::size_t>(c.tissue)].state;
    inst.force -= spring_force_on_node(c.spring, s);
    if (c.primary) {
      ++inst.contact_count;
      ++inst.contact_per_tissue[static_cast<std::size_t>(c.tissue)];
    }
    add_outer(inst.force_model.stiffness, c.normal, c.spring.stiffness);
  }
  // grasps: zero-rest-length springs to points fixed in the jaw frame
  for (const detail::GraspSpring& g : grasp_springs) {
    detail::InstrumentRuntime& inst = instruments[static_cast<std::size_t>(g.instrument)];
    inst.force -= spring_force_on_node(g.spring, tissues[static_cast<std::size_t>(g.tissue)].state);
    for (int k = 0; k < 3; ++k) inst.force_model.stiffness(k, k) -= g.spring.stiffness;
  }
}

}  // namespace trocar
