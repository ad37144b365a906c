// System: the complete simulation state (particles, walls, contact lists, clock). Plain data; the
// force kernel, integrator and scene runner act on it.
#pragma once
#include <vector>

#include "core/engine/Bonds.hpp"
#include "core/engine/Clumps.hpp"
#include "core/engine/NeighborList.hpp"
#include "core/engine/Particles.hpp"
#include "core/engine/PhaseTimes.hpp"
#include "core/engine/Wall.hpp"
#include "models/BondMaterial.hpp"
#include "models/Material.hpp"

namespace gp {

struct System {
  Particles p;
  std::vector<Material> materials;
  std::vector<int> material_base;  // per-granule material copies: the scene material each copies (empty: none)
  InteractionTable interactions;
  std::vector<Wall> walls;

  // Solid bonds (empty in scenes without bonds: then no bond code runs).
  BondList bonds;
  ClumpList clumps;  // rigid multi-sphere grains (empty: every particle is a free sphere)
  std::vector<BondMaterial> bond_materials;
  // Bonded particles also touch (MUSEN's "contact between connected particles", its default): a
  // bonded pair whose spheres overlap gets the ordinary contact force as well as the bond's. Off,
  // an intact bond replaces the contact (the pair passes through each other once the bond yields).
  bool contact_between_bonded = true;
  long bonds_broken = 0;

  PhaseTimes times;  // wall seconds per phase of the step loop (not saved in checkpoints)

  PairList pairs;
  std::vector<WallContactList> wall_contacts;  // one per wall
  NeighborSearch search;

  // Sort particles in space (cell order) at each neighbour rebuild, so that neighbours are near in
  // memory. Scenes switch it on; tests that follow particles by index leave it off.
  bool sort_particles = false;
  // Plane strain: forces along y and torques about x and z are dropped (constrain_to_plane), so the
  // particles stay in their x-z plane and behave as discs.
  bool planar = false;
  long particles_removed = 0;  // taken out of the run (a silo's discharge), see remove_particles

  // Mass balance of the bed, set up once (outputs: green density wet and dry, porosity).
  double solid_mass = 0;    // dry solid [kg]
  double water_mass = 0;    // water held by the particles [kg] (in the particle mass only if they swelled)
  double solid_volume = 0;  // the solid's own volume: solid mass over the minerals' densities [m^3]

  // Mass scaling: particle masses and inertias are this times the real ones (the stable time step
  // grows by its square root). Outputs of density use the real masses (solid_mass).
  double mass_scale = 1;

  Vec3 gravity;
  double dt = 0;
  double time = 0;
  long step = 0;

  // Wall travel since the last rebuild (largest over walls) [m].
  double wall_travel = 0;
  int contacts_pp = 0;  // particle-particle contacts at the last force pass
};

// Whether pair k of the pair list is held by an intact bond that replaces its contact.
inline bool contact_replaced_by_bond(const System& s, std::size_t k) {
  return !s.contact_between_bonded && !s.pairs.bond.empty() && s.pairs.bond[k] >= 0 && !s.bonds.broken[s.pairs.bond[k]];
}

}  // namespace gp
