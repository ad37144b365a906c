// Material and interaction properties as plain data (SI units). No JSON here: the scene reader fills them.
#pragma once
#include <string>
#include <vector>

namespace gp {

struct Material {
  std::string name;
  double density = 0;   // [kg/m^3]
  double young = 0;     // Young's modulus [Pa]
  double poisson = 0;   // Poisson ratio [-]
  double shear() const { return young / (2.0 * (1.0 + poisson)); }
};

// Properties of one pair of materials (symmetric).
struct Interaction {
  double restitution = 0.5;       // [-], 0 < e <= 1
  double sliding_friction = 0.5;  // mu [-]
  double rolling_friction = 0.0;  // mu_r [-] (dimensionless: torque = mu_r |Fn| R)
  double kn = 0;                  // linear law only: normal stiffness [N/m]
  double ks = 0;                  // linear law only: tangential stiffness [N/m]
};

// Symmetric table of interactions indexed by material pair.
struct InteractionTable {
  int n = 0;
  std::vector<Interaction> table;
  std::vector<bool> defined;
  void resize(int nmat) { n = nmat; table.assign(nmat * nmat, {}); defined.assign(nmat * nmat, false); }
  void set(int a, int b, const Interaction& ia) {
    table[a * n + b] = ia; table[b * n + a] = ia; defined[a * n + b] = defined[b * n + a] = true;
  }
  const Interaction& get(int a, int b) const { return table[a * n + b]; }
  bool has(int a, int b) const { return defined[a * n + b]; }
};

}  // namespace gp
