// DiePressingScene: uniaxial die pressing. Phases: settle under gravity (punch parked above the
// bed), press (punch moves down at constant speed to a target strain or stress), optional hold,
// withdraw (punch moves back to where pressing began), optional relaxation with the punch parked.
// After the withdrawal the compact is measured as the experiment measures a green body: its height
// is the top of its highest particle (the compact springs back once the punch leaves it).
//   strain = punch travel / bed height at the start of pressing
//   stress = punch force / die cross-section + pore pressure (the total stress the press reads)
// The pore water (models/PoreWater.hpp, undrained, on by default) carries load once the compact
// has no air left; until then its pressure is zero and the stress is the grains' alone.
#pragma once
#include <utility>
#include <cmath>

#include "core/run/SceneController.hpp"
#include "core/run/SceneSpec.hpp"
#include "scenes/DiePressingSpec.hpp"
#include "models/PoreWater.hpp"

namespace gp {

class DiePressingScene final : public SceneController {
 public:
  explicit DiePressingScene(const DiePressingSpec& spec) : d_(spec) {}
  void start(System& s) override;
  void series(const System& s, SeriesColumns& out) const override;
  bool after_step(System& s) override;
  double progress(const System& s) const override;
  std::string phase() const override;
  double expected_duration() const override;
  double expected_impact_speed(const System& s) const override;
  void summary(const System& s, std::map<std::string, double>& values, std::ostream& out) const override;
  void archive(StateArchive& a) override;
  bool take_row_request() override { return std::exchange(row_request_, false); }

  double strain(const System& s) const;
  double stress(const System& s) const;          // total: the grains' plus the pore water's
  double pore_pressure(const System& s) const;   // u [Pa], 0 while air is left or without pore water
  double bed_height() const { return h0_; }

 private:
  void begin_pressing(System& s);
  double after_press_duration(double travel) const;  // hold, withdrawal and relaxation [s]
  enum class Phase { Settle, Press, Hold, Withdraw, Done };
  void measure_unloaded(const System& s);
  DiePressingSpec d_;
  Vec3 gravity_;
  Phase phase_ = Phase::Settle;
  // The press just stopped on its target stress: that state is the loading curve's last row (set and
  // taken within one step, so no checkpoint holds it).
  bool row_request_ = false;
  int die_ = -1, punch_ = -1, floor_ = -1;
  double area_ = 0, h0_ = 0, z0_ = 0, floor_z_ = 0, t_press_ = 0, est_total_ = 0;
  double max_stress_ = 0, strain_at_max_ = 0, settle_time_ = 0, settle_vmax_ = 0;
  double mean_diameter_ = 0, mean_density_ = 0, punch_work_ = 0, last_strain_ = 0, last_stress_ = 0;
  double max_inertial_ = -1, strain_at_max_inertial_ = 0;  // -1: never checked (the stress stayed low)
  std::vector<double> stress_at_ = std::vector<double>(d_.report_strains.size(), std::nan(""));
  struct AtStress { double strain = std::nan(""), density_wet = 0, density_dry = 0, porosity = 0; } at_stress_;
  // The compact after the withdrawal (and relaxation): height = top of the highest particle.
  struct Unloaded { double height = std::nan(""), density_wet = 0, density_dry = 0, porosity = 0, height_at_peak = 0; } unloaded_;
  // The compact's height when the lifting punch last carried load (NaN until it lets go): what the
  // compact rose after that, it rose on its own momentum, not by quasi-static recovery.
  double height_at_release_ = std::nan("");
  double compact_height(const System& s) const;
  double inertial_number(const System& s) const;
  PoreWater pore_water(const System& s) const;
  double confined_volume(const System& s) const;  // die cross-section x (punch - floor) [m^3]
  // Pore water: the largest pressure, the strain at which the pores first filled, the pressure at
  // the report stress; drained, the water the compact held when pressing began and the least since.
  double max_pore_pressure_ = 0, strain_saturated_ = std::nan(""), pore_pressure_at_stress_ = 0;
  double water_at_start_ = 0;
  bool undrained() const { return d_.pore_water == DiePressingSpec::PoreWaterModel::Undrained; }
  bool drained() const { return d_.pore_water == DiePressingSpec::PoreWaterModel::Drained; }
  bool has_pore_water() const { return d_.pore_water != DiePressingSpec::PoreWaterModel::None; }
  void drain(System& s);
};

}  // namespace gp
