// System: the complete simulation state (particles, walls, contact lists, clock). Plain data; the
// force kernel, integrator and scene runner act on it.
#pragma once
#include <vector>

#include "core/NeighborList.hpp"
#include "core/Particles.hpp"
#include "core/Wall.hpp"
#include "models/Material.hpp"

namespace gp {

struct System {
  Particles p;
  std::vector<Material> materials;
  InteractionTable interactions;
  std::vector<Wall> walls;

  PairList pairs;
  std::vector<WallContactList> wall_contacts;  // one per wall
  NeighborSearch search;

  // Per-pair results of the last force pass (gathered into particle forces without races).
  std::vector<Vec3> pair_force;     // force on the first particle
  std::vector<Vec3> pair_torque_i;  // torque on the first particle
  std::vector<Vec3> pair_torque_j;  // torque on the second particle

  Vec3 gravity;
  double dt = 0;
  double time = 0;
  long step = 0;

  // Wall travel since the last rebuild (largest over walls) [m].
  double wall_travel = 0;
  int contacts_pp = 0;  // particle-particle contacts at the last force pass
};

}  // namespace gp
