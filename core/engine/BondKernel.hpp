// BondKernel: forces of all intact solid bonds for one bond model, added to the particle forces
// after the contact pass. Each thread updates one contiguous run of bonds and adds their forces
// straight onto the particles it owns; the few ends on another thread's particles are added after, in
// thread order (the same result for the same thread count; between thread counts, round-off). A scene
// without bonds creates no bond kernel and runs no bond code.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "core/engine/System.hpp"

namespace gp {

class BondKernel {
 public:
  virtual ~BondKernel() = default;
  // Adds the bond forces; the stored vectors grow by what dt of relative motion adds (dt = 0: none).
  virtual void compute(System& s, double dt) = 0;
  void compute(System& s) { compute(s, s.dt); }
  virtual std::string name() const = 0;
  // Elastic energy of the intact bonds in normal, shear, torsion and bending springs [J].
  virtual double bond_energy(const System& s) const = 0;
};

// model: a name of the bond-law registry (models/BondLaws.hpp); returns nullptr for an unknown name.
std::unique_ptr<BondKernel> make_bond_kernel(const std::string& model);

// Stable time-step estimates of the bonds (models/README.md, "Time step"): 2 / omega_max, with omega_max
// bounded by Gershgorin's theorem on the mass-weighted stiffness matrix, row by row:
//   axial      omega_i^2 <= sum over i's bonds of Kb (1/m_i + 1/sqrt(m_i m_j)),  Kb = max(E A, G A)/L0
//   rotational omega_i^2 <= sum over i's bonds of k_rot (1/I_i + 1/sqrt(I_i I_j)), k_rot = E I / L0
// so a particle with many bonds (15 in a porcelain granule) gets the step its bonds together allow,
// not the one of its stiffest bond alone (the stability stress test went unstable at 0.3 of that).
struct BondTimeSteps {
  double axial = 1e300, rotational = 1e300;
};
BondTimeSteps bond_time_steps(const System& s);

}  // namespace gp
