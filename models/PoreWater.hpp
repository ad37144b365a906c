// PoreWater: the water held in a compact's pores, undrained (it cannot leave the die), and its
// share of the load once the air is gone. Terzaghi's effective stress (Terzaghi 1943, Theoretical
// Soil Mechanics): the total stress on a boundary is the grains' (effective) stress plus the pore
// pressure, sigma = sigma' + u. While air is left in the pores, u = 0 (the air escapes past the
// punch). Once the pores hold less volume than the water, the water itself is compressed:
//   V_pores = V - V_solid,   u = K_w (V_water - V_pores) / V_water  when V_pores < V_water, else 0,
// K_w the water's bulk modulus (2.2 GPa at 20 C). The pressure acts equally on the grains from all
// sides, so it moves no grain; it loads the punch, the floor and the die.
// Mass conservation follows: the compact cannot become denser than its solids with its water in
// every pore (the no-air bound) by more than the water's own compression, u / K_w.
#pragma once
#include <algorithm>

namespace gp {

struct PoreWater {
  double bulk_modulus = 2.2e9;  // K_w [Pa]
  double water_volume = 0;      // V_water = water mass / water density [m^3]
  double solid_volume = 0;      // V_solid = solid mass / the minerals' densities [m^3]

  // The degree of saturation, V_water / V_pores (above 1 once the water is compressed).
  inline double saturation(double compact_volume) const {
    const double pores = compact_volume - solid_volume;
    return pores > 0 ? water_volume / pores : (water_volume > 0 ? 1e300 : 0.0);
  }
  // The pore pressure u [Pa] of a compact of this volume [m^3].
  inline double pressure(double compact_volume) const {
    if (water_volume <= 0) return 0;
    const double squeezed = water_volume - (compact_volume - solid_volume);
    return squeezed > 0 ? bulk_modulus * squeezed / water_volume : 0.0;
  }
};

}  // namespace gp
