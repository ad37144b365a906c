// BondKernel: forces of all intact solid bonds for one bond model, added to the particle forces
// after the contact pass. Each bond writes its own slot (no races); each particle then gathers the
// slots of its bonds in a fixed order (results independent of the thread count). A scene without
// bonds creates no bond kernel and runs no bond code.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "core/System.hpp"

namespace gp {

class BondKernel {
 public:
  virtual ~BondKernel() = default;
  virtual void compute(System& s) = 0;
  virtual std::string name() const = 0;
  // Elastic energy of the intact bonds in normal, shear, torsion and bending springs [J].
  virtual double bond_energy(const System& s) const = 0;
};

// model: "elastic" or "elastic_plastic"; returns nullptr for an unknown name.
std::unique_ptr<BondKernel> make_bond_kernel(const std::string& model);

// Per-particle lists of bonds (CSR), rebuilt when the particle order or the bond list changes.
struct BondIndex {
  std::vector<int> offset, bond;  // bonds of particle p: bond[offset[p] .. offset[p+1])
  void build(const BondList& b, std::size_t nparticles);
};

// Stable time-step estimates of the bonds (physics.md, "Time step"): axial 2 sqrt(m_min / Kb) with
// Kb = max(E A, G A)/L0, and rotational 2 sqrt(I_p / k_rot) with k_rot = E I / L0; minimum over bonds.
struct BondTimeSteps {
  double axial = 1e300, rotational = 1e300;
};
BondTimeSteps bond_time_steps(const System& s);

}  // namespace gp
