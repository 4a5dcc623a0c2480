// bullet_softbody_step_time(): the btSoftBody peer of `trocar bench scene` (trocar/bench/scene_peer.h).
//
// Configuration: btSoftRigidDynamicsWorld with the default soft-body solver; per tissue one
// btSoftBody with the tissue's nodes and lumped masses (pinned and kinematic nodes mass 0, Bullet's
// way of fixing them) and one link per spring; piterations = 10 (the "stiffer cloth" advice the
// accuracy peer uses), kLST = 1, kDP = 0.01, no collision (the bench times the deformable update at
// equal node count; the scene's tool contact is not modelled here).
#include "trocar/bench/scene_peer.h"

#include <BulletSoftBody/btDefaultSoftBodySolver.h>
#include <BulletSoftBody/btSoftBody.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <chrono>
#include <memory>

namespace trocar::bench {

PeerStepTime bullet_softbody_step_time(const std::vector<const TissueModel*>& models, int steps,
                                       double dt) {
  btSoftBodyRigidBodyCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDefaultSoftBodySolver soft_solver;
  btSoftRigidDynamicsWorld world(&dispatcher, &broadphase, &solver, &config, &soft_solver);
  btSoftBodyWorldInfo info;
  world.setGravity(btVector3(0, 0, btScalar(-9.81)));
  info.m_gravity.setValue(0, 0, btScalar(-9.81));
  info.m_dispatcher = &dispatcher;
  info.m_broadphase = &broadphase;
  info.air_density = 0;
  info.water_density = 0;
  info.m_sparsesdf.Initialize();
  std::vector<std::unique_ptr<btSoftBody>> bodies;
  PeerStepTime out;
  for (const TissueModel* m : models) {
    const int n = m->node_count();
    std::vector<btVector3> x(static_cast<std::size_t>(n));
    std::vector<btScalar> mass(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const Vec3& p = m->node_rest_pos[u];
      x[u] = btVector3(static_cast<btScalar>(p.x), static_cast<btScalar>(p.y), static_cast<btScalar>(p.z));
      mass[u] = m->node_kind[u] == NodeKind::kFree ? static_cast<btScalar>(m->node_mass[u]) : btScalar(0);
    }
    auto sb = std::make_unique<btSoftBody>(&info, n, x.data(), mass.data());
    for (const SpringEnds& e : m->spring_nodes) sb->appendLink(e.a, e.b);
    sb->m_cfg.piterations = 10;
    sb->m_cfg.kDP = btScalar(0.01);
    sb->m_cfg.collisions = 0;
    sb->m_materials[0]->m_kLST = 1;
    world.addSoftBody(sb.get());
    out.nodes += n;
    out.links += m->spring_count();
    bodies.push_back(std::move(sb));
  }
  std::vector<double> t;
  t.reserve(static_cast<std::size_t>(steps));
  for (int s = 0; s < steps; ++s) {
    const auto t0 = std::chrono::steady_clock::now();
    world.stepSimulation(static_cast<btScalar>(dt), 1, static_cast<btScalar>(dt));
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  for (auto& sb : bodies) world.removeSoftBody(sb.get());
  std::sort(t.begin(), t.end());
  out.steps = steps;
  if (!t.empty()) {
    out.median_s = t[t.size() / 2];
    out.p99_s = t[static_cast<std::size_t>(0.99 * static_cast<double>(t.size() - 1))];
  }
  return out;
}

}  // namespace trocar::bench
