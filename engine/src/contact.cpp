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

void World::Impl::detect_contacts(double h) {
  contacts.clear();
  for (detail::TissueRuntime& t : tissues) {
    if (!t.collide || t.sample_pos.empty()) continue;
    update_sample_positions(t);
    t.tree->refit(t.sample_pos);
  }
  for (std::size_t ii = 0; ii < instruments.size(); ++ii) {
    detail::InstrumentRuntime& inst = instruments[ii];
    Capsule caps[3];
    const int ncap = detail::instrument_capsules(inst.def, inst.pose, prev_poses[ii], h, caps);
    // one box around all capsules of the instrument
    Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
            std::numeric_limits<double>::max()};
    Vec3 hi = -lo;
    for (int c = 0; c < ncap; ++c) {
      for (const Vec3& p : {caps[c].p0, caps[c].p1}) {
        for (int k = 0; k < 3; ++k) {
          lo[k] = std::min(lo[k], p[k] - caps[c].radius);
          hi[k] = std::max(hi[k], p[k] + caps[c].radius);
        }
      }
    }
    for (std::size_t ti = 0; ti < tissues.size(); ++ti) {
      detail::TissueRuntime& t = tissues[ti];
      if (!t.collide || t.sample_pos.empty()) continue;
      const double pad = t.node_radius + t.contact_margin;
      const std::int32_t ns = static_cast<std::int32_t>(t.surface_nodes.size());
      candidates.clear();
      t.tree->query(lo - Vec3{pad, pad, pad}, hi + Vec3{pad, pad, pad}, candidates);
      // sorted so contact order (and float sums) do not depend on the tree's insertion history
      std::sort(candidates.begin(), candidates.end());
      for (const std::int32_t sample : candidates) {
        // the nodes the sample's force goes to, with weights
        std::int32_t nodes[3] = {0, 0, 0};
        double weight = 1.0;
        int nn = 1;
        if (sample < ns) {
          nodes[0] = t.surface_nodes[static_cast<std::size_t>(sample)];
        } else {
          const Triangle& tri = t.model.surface_triangles[static_cast<std::size_t>(sample - ns)];
          nodes[0] = tri.v[0];
          nodes[1] = tri.v[1];
          nodes[2] = tri.v[2];
          nn = 3;
          weight = 1.0 / 3.0;
        }
        bool held = false;
        for (int k = 0; k < nn; ++k) held = held || t.held[static_cast<std::size_t>(nodes[k])] != 0;
        if (held) continue;  // held by jaws: no contact
        // Projected penalty: the sample is pushed along the surface normal (inwards for a volume,
        // away from the side the tool came from for a sheet) until it clears the capsule. Pushing
        // along the normal, not radially from the tool, keeps a sheet from sliding off a thin tip
        // and opening a hole; the side is taken from the previous sub-step so a tool that has
        // pushed a sample past its own axis keeps pushing it forwards, never through.
        const Vec3& x = t.sample_pos[static_cast<std::size_t>(sample)];
        const Vec3& nrm = t.sample_normal[static_cast<std::size_t>(sample)];
        double best_depth = 0.0;
        Vec3 best_vel, best_n;
        for (int c = 0; c < ncap; ++c) {
          double s = 0.0;
          const Vec3 q = detail::closest_on_segment(caps[c].p0, caps[c].p1, x, &s);
          const double reach = caps[c].radius + pad;
          const Vec3 r = x - q;
          if (norm2(r) > 4.0 * reach * reach) continue;  // far: cheap reject
          Vec3 push = -1.0 * nrm;
          if (!t.closed_surface) {
            const Vec3 q_prev = q - h * ((1.0 - s) * caps[c].v0 + s * caps[c].v1);
            push = dot(x - q_prev, nrm) >= 0.0 ? nrm : -1.0 * nrm;
          }
          const double along = dot(r, push);
          const double lateral2 = norm2(r - along * push);
          if (lateral2 >= reach * reach || along < -reach) continue;
          // clearance along the push direction from the capsule's cross-section at this lateral offset
          const double clear = std::sqrt(reach * reach - lateral2);
          const double depth = clear - along;
          if (depth > best_depth) {
            best_depth = depth;
            best_vel = (1.0 - s) * caps[c].v0 + s * caps[c].v1;
            best_n = push;
          }
        }
        if (best_depth <= 0.0) continue;
        const Vec3 n = best_n;
        for (int k = 0; k < nn; ++k) {
          ContactRecord rec;
          rec.instrument = static_cast<std::int32_t>(ii);
          rec.tissue = static_cast<std::int32_t>(ti);
          rec.node = nodes[k];
          rec.normal = n;
          rec.depth = best_depth;
          rec.primary = k == 0;
          // force k*w*depth along n: a spring of stiffness k*w to the node pushed out by depth
          rec.spring.node = nodes[k];
          rec.spring.anchor = t.state.pos[static_cast<std::size_t>(nodes[k])] + best_depth * n;
          rec.spring.anchor_vel = best_vel;
          rec.spring.stiffness = weight * t.contact_stiffness;
          rec.spring.damping = weight * t.contact_damping;
          contacts.push_back(rec);
        }
      }
    }
  }
  cap_contact_stiffness(h);
}

void World::Impl::cap_contact_stiffness(double h) {
  // A contact spring is found at the start of a collision sub-step and then held, its anchor fixed,
  // for the whole sub-step h (s). On a node of mass m (kg) a summed contact stiffness k (N/m)
  // swings the node at w = sqrt(k/m) rad/s. An explicit integrator follows that swing: started at
  // depth d, the node is at d*cos(w*t), so for w*h > pi/2 the held spring carries it through the
  // surface and out the other side within the sub-step, and for w*h > pi it comes back towards the
  // tool before the contact is looked at again and lands deeper the next sub-step. On the flap
  // drill's 12.5 mg sheet nodes, 200 N/m at h = 1 ms is w*h = 4: the depth grew about 2.4x every 2
  // ms from some 10 um until a spring tore, and whether it started hung on 0.1 ms or float32
  // changes of the tool path. Holding the summed stiffness of a free node to (pi/2)^2 m/h^2 keeps
  // w*h <= pi/2: the spring only pushes the node out, never through (about 31 N/m on those nodes at
  // 1 ms; the 0.125-1 g abdominal-wall nodes keep their 200 N/m). Damping is scaled alike. Backward
  // Euler damps the swing within its own step (it cannot overshoot), so implicit tissues keep
  // theirs.
  if (contacts.empty() || !(h > 0.0)) return;
  constexpr double kQuarterTurn2 = 2.4674011002723395;  // (pi/2)^2
  const double k_per_kg = kQuarterTurn2 / (h * h);      // N/m per kg of node mass
  for (const detail::ContactRecord& c : contacts)
    tissues[static_cast<std::size_t>(c.tissue)].contact_k[static_cast<std::size_t>(c.node)] +=
        c.spring.stiffness;
  for (detail::ContactRecord& c : contacts) {
    detail::TissueRuntime& t = tissues[static_cast<std::size_t>(c.tissue)];
    const std::size_t n = static_cast<std::size_t>(c.node);
    const double k_sum = t.contact_k[n];
    const double k_max = t.model.node_mass[n] * k_per_kg;
    if (t.settings.integrator != Integrator::kImplicitEuler &&
        t.model.node_kind[n] == NodeKind::kFree && k_max > 0.0 && k_sum > k_max) {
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
