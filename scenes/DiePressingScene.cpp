#include "scenes/DiePressingScene.hpp"

#include <numbers>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <stdexcept>

#include "core/engine/Integrator.hpp"
#include "core/io/JsonReader.hpp"

namespace gp {

namespace {
constexpr double kPi = std::numbers::pi;
std::string fmt_mpa(double pa) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g MPa", pa / 1e6);
  return b;
}
std::string fmt_time(double t) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g s", t);
  return b;
}
std::string fmt_stress(double pa) {  // kPa below 1 MPa, else MPa
  if (std::abs(pa) >= 1e6) return fmt_mpa(pa);
  char b[32];
  std::snprintf(b, sizeof b, "%.4g kPa", pa / 1e3);
  return b;
}
}  // namespace

void DiePressingScene::start(System& s) {
  gravity_ = s.gravity;
  s.gravity = gravity_ * d_.settle.gravity_factor;
  die_ = find_wall(s, d_.die, "die_pressing");
  punch_ = find_wall(s, d_.punch, "die_pressing");
  floor_ = find_wall(s, d_.floor, "die_pressing");
  area_ = kPi * s.walls[die_].radius * s.walls[die_].radius;
  floor_z_ = s.walls[floor_].point.z;
  const double top = particles_top(s);
  if (d_.park_punch_above_bed && s.walls[punch_].point.z < top) {
    // A generated bed: its height is known only now. Park the punch one largest diameter above it.
    double rmax = 0;
    for (double r : s.p.r) rmax = std::max(rmax, r);
    s.walls[punch_].point.z = top + 2 * rmax;
    s.walls[punch_].initial_point = s.walls[punch_].point;
    s.walls[punch_].motion.stage_start = s.walls[punch_].point;
  }
  if (s.walls[punch_].point.z < top)
    throw SceneError("die_pressing: the punch \"" + d_.punch + "\" starts at z = " + std::to_string(s.walls[punch_].point.z) +
                     " m, below the top of the particles (" + std::to_string(top) + " m): place it above them\n");
  const Vec3 n = s.walls[punch_].normal;
  if (!(n.z < -0.999)) throw SceneError("die_pressing: the punch normal must point down (0, 0, -1)\n");
  double dsum = 0, rho = 0;
  for (std::size_t i = 0; i < s.p.size(); ++i) dsum += 2 * s.p.r[i], rho += s.materials[s.p.material[i]].density;
  mean_diameter_ = s.p.size() ? dsum / double(s.p.size()) : 0;
  mean_density_ = s.p.size() ? s.mass_scale * rho / double(s.p.size()) : 0;  // the density the dynamics see
  // Pressed to a stress, granule beds reach 25 MPa at 45-60 % strain: half the bed's height.
  const double strain = d_.target_strain > 0 ? std::max(d_.target_strain, 0.3) : 0.5;
  est_total_ = d_.settle.max_time + 2 * 0.6 * (top - floor_z_) * strain / d_.punch_speed + d_.hold_time;
}

void DiePressingScene::archive(StateArchive& a) {
  a(gravity_, phase_, area_, h0_, z0_, floor_z_, t_press_, est_total_, max_stress_, strain_at_max_, settle_time_, settle_vmax_,
    mean_diameter_, mean_density_, punch_work_, last_strain_, last_stress_, max_inertial_, strain_at_max_inertial_);
  a(at_stress_.strain, at_stress_.density_wet, at_stress_.density_dry, at_stress_.porosity);
  a.series({&stress_at_});
  a(unloaded_.height, unloaded_.density_wet, unloaded_.density_dry, unloaded_.porosity, unloaded_.height_at_peak);
  a(max_pore_pressure_, strain_saturated_, pore_pressure_at_stress_, water_at_start_);
  a.added_later()(height_at_release_);
}

double DiePressingScene::strain(const System& s) const {
  if (phase_ == Phase::Settle || h0_ <= 0) return 0;
  return (z0_ - s.walls[punch_].point.z) / h0_;
}
double DiePressingScene::stress(const System& s) const { return s.walls[punch_].normal_force / area_ + pore_pressure(s); }

PoreWater DiePressingScene::pore_water(const System& s) const {
  PoreWater pw;
  pw.bulk_modulus = d_.water_bulk_modulus;
  pw.water_volume = has_pore_water() ? s.water_mass / d_.water_density : 0.0;
  pw.solid_volume = s.solid_volume;
  return pw;
}

double DiePressingScene::confined_volume(const System& s) const { return area_ * (s.walls[punch_].point.z - floor_z_); }

void DiePressingScene::drain(System& s) {
  // The water the pores under the punch cannot hold leaves the die; it never comes back.
  const double room = (confined_volume(s) - s.solid_volume) * d_.water_density;
  if (s.water_mass > room) s.water_mass = std::max(room, 0.0);
}

double DiePressingScene::pore_pressure(const System& s) const {
  // The water is confined by the punch once pressing begins; while the bed settles it is open.
  if (!undrained() || phase_ == Phase::Settle) return 0;
  return pore_water(s).pressure(confined_volume(s));
}

double DiePressingScene::compact_height(const System& s) const {
  if (phase_ == Phase::Press || phase_ == Phase::Hold) return s.walls[punch_].point.z - floor_z_;
  // Settling, or the punch lifting off: the top of the bed, below the punch.
  const double top = particles_top(s);
  return (phase_ == Phase::Settle ? top : std::min(top, s.walls[punch_].point.z)) - floor_z_;
}

void DiePressingScene::measure_unloaded(const System& s) {
  const double h = particles_top(s) - floor_z_;
  const double V = area_ * h;
  unloaded_.height = h;
  unloaded_.density_wet = (s.solid_mass + s.water_mass) / V;
  unloaded_.density_dry = s.solid_mass / V;
  unloaded_.porosity = 1 - s.solid_volume / V;
}

double DiePressingScene::inertial_number(const System& s) const {
  // I = strain rate x d sqrt(rho / P) (GDR MiDi 2004): below about 1e-3 the bed is quasi-static.
  const double P = stress(s), h = s.walls[punch_].point.z - floor_z_;
  if (phase_ != Phase::Press || P <= 0 || h <= 0) return std::nan("");
  return d_.punch_speed / h * mean_diameter_ * std::sqrt(mean_density_ / P);
}

void DiePressingScene::series(const System& s, SeriesColumns& out) const {
  const Wall& die = s.walls[die_];
  int wc = 0;
  for (const auto& w : s.walls) wc += w.contacts;
  const double V = area_ * compact_height(s);
  long broken = 0, yielded = 0;
  for (std::size_t k = 0; k < s.bonds.size(); ++k) broken += s.bonds.broken[k], yielded += s.bonds.yielded[k];
  const long intact = long(s.bonds.size()) - broken;
  const double ek = kinetic_energy(s);
  out("time_s", s.time)("phase", double(int(phase_)))("punch_position_m", s.walls[punch_].point.z)
     ("punch_force_N", s.walls[punch_].normal_force)("stress_Pa", stress(s))("strain", strain(s))
     ("die_wall_force_N", die.normal_force)("die_wall_axial_force_N", dot(die.force, die.normal))
     ("floor_force_N", s.walls[floor_].normal_force)("kinetic_energy_J", ek)("contacts", double(s.contacts_pp))
     ("wall_contacts", double(wc))("green_density_wet_kg_m3", (s.solid_mass + s.water_mass) / V)
     ("green_density_dry_kg_m3", s.solid_mass / V)("porosity", 1 - s.solid_volume / V)("bonds_intact", double(intact))
     ("bonds_broken", double(broken))("bonds_yielded", double(yielded))
     ("coordination", s.p.size() > 0 ? 2.0 * double(s.contacts_pp + intact) / double(s.p.size()) : 0.0)
     ("inertial_number", inertial_number(s))("kinetic_to_work_ratio", punch_work_ > 0 ? ek / punch_work_ : std::nan(""))
     ("pore_pressure_Pa", pore_pressure(s))
     ("saturation", pore_water(s).saturation(V));  // of the compact (its volume as above), in every phase
}

void DiePressingScene::begin_pressing(System& s) {
  const double top = particles_top(s);
  settle_time_ = s.time;
  water_at_start_ = s.water_mass;
  s.gravity = gravity_;
  h0_ = top - floor_z_;
  z0_ = top;
  Wall& punch = s.walls[punch_];
  punch.point.z = top;  // lowered onto the bed (it touched nothing above it)
  std::vector<MotionStage> stages;
  MotionStage press;
  press.kind = MotionStage::Kind::Move;
  press.velocity = {0, 0, -d_.punch_speed};
  press.label = "press";
  if (d_.target_strain > 0) {
    press.until = MotionStage::Until::Coordinate;
    press.axis = 2;
    press.value = top - d_.target_strain * h0_;
  } else {
    // The scene ends the stage itself when the total stress (grains + pore water) reaches the target.
    press.until = MotionStage::Until::Forever;
  }
  stages.push_back(press);
  if (d_.hold_time > 0) {
    MotionStage hold;
    hold.kind = MotionStage::Kind::Hold;
    hold.until = MotionStage::Until::Time;
    hold.value = d_.hold_time;
    stages.push_back(hold);
  }
  if (d_.withdraw) {
    MotionStage back;
    if (d_.withdraw_distance > 0) {  // lifted off the compact, not all the way back
      back.kind = MotionStage::Kind::Move;
      back.velocity = {0, 0, d_.withdraw_speed};
      back.until = MotionStage::Until::Travel;
      back.value = d_.withdraw_distance;
    } else {
      back.kind = MotionStage::Kind::MoveBack;
      back.speed = d_.withdraw_speed;
    }
    back.label = "withdraw";
    stages.push_back(back);
    if (d_.relax_time > 0) {
      MotionStage relax;
      relax.kind = MotionStage::Kind::Hold;
      relax.until = MotionStage::Until::Time;
      relax.value = d_.relax_time;
      relax.label = "relax";
      stages.push_back(relax);
    }
  }
  restart_motion(punch, std::move(stages));
  // To a stress the travel is not known: about half the bed's height (granule beds reach 25 MPa
  // at 45-60 % strain); the estimate is redone when the press ends.
  const double travel = d_.target_strain > 0 ? d_.target_strain * h0_ : 0.5 * h0_;
  t_press_ = travel / d_.punch_speed;
  est_total_ = s.time + t_press_ + after_press_duration(travel);
  phase_ = Phase::Press;
  rebuild_neighbors(s);  // the punch jumped
}

bool DiePressingScene::after_step(System& s) {
  switch (phase_) {
    case Phase::Settle: {
      if (d_.settle.max_time > 0 && (s.time < d_.settle.min_time || s.step % 20 != 0)) return false;
      double vmax2 = 0;
      for (const auto& v : s.p.v) vmax2 = std::max(vmax2, norm2(v));
      if (vmax2 < d_.settle.speed * d_.settle.speed || s.time >= d_.settle.max_time) {
        settle_vmax_ = std::sqrt(vmax2);
        begin_pressing(s);
      }
      return false;
    }
    case Phase::Press:
    case Phase::Hold:
    case Phase::Withdraw: {
      const double st = stress(s), e = strain(s);
      if (phase_ == Phase::Press) {
        punch_work_ += std::max(s.walls[punch_].power, 0.0) * s.dt;
        if (st > max_stress_) { max_stress_ = st; strain_at_max_ = e; }
        // Readings at the standard strains and at the report stress (first crossing, interpolated).
        for (std::size_t k = 0; k < d_.report_strains.size(); ++k)
          if (std::isnan(stress_at_[k]) && e >= d_.report_strains[k])
            stress_at_[k] = e > last_strain_ ? last_stress_ + (st - last_stress_) * (d_.report_strains[k] - last_strain_) / (e - last_strain_) : st;
        if (std::isnan(at_stress_.strain) && st >= d_.report_stress) {
          const double t = st > last_stress_ ? (d_.report_stress - last_stress_) / (st - last_stress_) : 1.0;
          at_stress_.strain = last_strain_ + t * (e - last_strain_);
          const double V = area_ * h0_ * (1 - at_stress_.strain);
          at_stress_.density_wet = (s.solid_mass + s.water_mass) / V;
          at_stress_.density_dry = s.solid_mass / V;
          at_stress_.porosity = 1 - s.solid_volume / V;
          pore_pressure_at_stress_ = pore_pressure(s);
        }
        // The quasi-static check counts once the bed carries load (1 % of the report stress): at
        // the first touches the stress is near zero and I = ... sqrt(rho / P) means nothing.
        if (s.step % 100 == 0 && st > 0.01 * d_.report_stress) {
          const double I = inertial_number(s);
          if (I > max_inertial_) { max_inertial_ = I; strain_at_max_inertial_ = e; }
        }
        const double u = pore_pressure(s);
        if (u > max_pore_pressure_) max_pore_pressure_ = u;
        if (std::isnan(strain_saturated_) && has_pore_water() &&
            pore_water(s).saturation(confined_volume(s)) >= 1)
          strain_saturated_ = e;
        if (drained()) drain(s);
        last_strain_ = e;
        last_stress_ = st;
      }
      Wall& punch = s.walls[punch_];
      if (phase_ == Phase::Press && d_.target_stress > 0 && st >= d_.target_stress && punch.motion.active() &&
          punch.motion.active()->label == "press") {
        punch.motion.end_stage(punch.point);
        est_total_ = s.time + after_press_duration(z0_ - punch.point.z);  // the press's travel is known now
        row_request_ = true;
      }
      if (phase_ != Phase::Withdraw) {
        unloaded_.height_at_peak = punch.point.z - floor_z_;  // the last loaded height
        height_at_release_ = unloaded_.height_at_peak;  // the punch lets go on its first lift, if not later
      }
      // While the punch lifts and still carries load, the compact follows it: its height is the punch's.
      else if (s.walls[punch_].normal_force > 0 && punch.motion.active() && punch.motion.active()->label == "withdraw")
        height_at_release_ = punch.point.z - floor_z_;
      if (punch.motion.done()) {
        if (d_.withdraw) measure_unloaded(s);
        phase_ = Phase::Done;
        return true;
      }
      const MotionStage* a = punch.motion.active();
      // The relaxation (a hold after the withdrawal) counts as the withdraw phase: the punch is off the compact.
      const bool lifting = a->kind == MotionStage::Kind::MoveBack || (a->kind == MotionStage::Kind::Move && a->velocity.z > 0);
      // The step the press stopped on its target stays a press row: the loading curve ends on it.
      phase_ = lifting || phase_ == Phase::Withdraw ? Phase::Withdraw
               : a->kind == MotionStage::Kind::Move || row_request_ ? Phase::Press
               : Phase::Hold;
      return false;
    }
    case Phase::Done: return true;
  }
  return true;
}

double DiePressingScene::after_press_duration(double travel) const {
  const double lift = d_.withdraw_distance > 0 ? d_.withdraw_distance : travel;
  return d_.hold_time + (d_.withdraw ? lift / d_.withdraw_speed + d_.relax_time : 0);
}

double DiePressingScene::progress(const System& s) const { return est_total_ > 0 ? s.time / est_total_ : 0; }

std::string DiePressingScene::phase() const {
  switch (phase_) {
    case Phase::Settle: return "settle";
    case Phase::Press: return "press";
    case Phase::Hold: return "hold";
    case Phase::Withdraw: return "withdraw";
    default: return "done";
  }
}

double DiePressingScene::expected_duration() const { return est_total_; }

double DiePressingScene::expected_impact_speed(const System& s) const {
  // Free fall from the top of the particles to the floor (settling gravity), or the punch speed,
  // whichever is larger. A placed granule bed already rests on itself: its particles fall at most
  // about two primary diameters.
  double top = -1e300, rmax = 0, g = norm(s.gravity);
  for (std::size_t i = 0; i < s.p.size(); ++i) top = std::max(top, s.p.x[i].z), rmax = std::max(rmax, s.p.r[i]);
  const double height = d_.park_punch_above_bed ? std::min(4 * rmax, top - floor_z_) : top - floor_z_;
  const double fall = std::sqrt(2 * g * std::max(height, 0.0));
  return std::max({fall, d_.punch_speed, 0.01});
}

void DiePressingScene::summary(const System& s, std::map<std::string, double>& v, std::ostream& out) const {
  const double packing0 = s.solid_volume / (area_ * h0_);
  const double packing_max = s.solid_volume / (area_ * h0_ * (1 - strain_at_max_));
  v["bed_height_m"] = h0_;
  v["settle_time_s"] = settle_time_;
  v["max_stress_Pa"] = max_stress_;
  v["strain_at_max_stress"] = strain_at_max_;
  v["packing_fraction_initial"] = packing0;
  v["packing_fraction_at_max_stress"] = packing_max;
  v["final_strain"] = strain(s);
  v["final_stress_Pa"] = stress(s);
  v["settle_fastest_particle_m_s"] = settle_vmax_;
  out << std::setprecision(4);
  out << "  bed height at the start of pressing " << h0_ * 1e3 << " mm, packing fraction " << packing0 << "\n";
  if (d_.settle.max_time == 0)
    out << "  no settling phase: pressed as placed\n";
  else if (settle_vmax_ < d_.settle.speed)
    out << "  settled after " << settle_time_ << " s (fastest particle " << settle_vmax_ << " m/s)\n";
  else
    out << "  warning: NOT settled after " << settle_time_ << " s: the fastest particle moved at " << settle_vmax_
        << " m/s (> " << d_.settle.speed << " m/s, /die_pressing/settle/speed_m_s) when pressing began; give more max_time_s\n";
  out << "  peak punch stress " << fmt_stress(max_stress_) << " at strain " << strain_at_max_ << " (packing fraction " << packing_max
      << ")\n";
  out << "  final strain " << strain(s) << ", final stress " << fmt_stress(stress(s)) << "\n";
  out << "  stress at strain";
  for (std::size_t k = 0; k < d_.report_strains.size(); ++k) {
    char key[64];
    std::snprintf(key, sizeof key, "stress_at_strain_%.2f_Pa", d_.report_strains[k]);
    v[key] = stress_at_[k];
    out << (k ? ", " : " ") << d_.report_strains[k] * 100 << " %: "
        << (std::isnan(stress_at_[k]) ? std::string("not reached") : fmt_mpa(stress_at_[k]));
  }
  out << "\n";
  char tag[32];
  std::snprintf(tag, sizeof tag, "%gMPa", d_.report_stress / 1e6);
  const std::string at = std::string("_at_") + tag;
  if (!std::isnan(at_stress_.strain)) {
    v["strain" + at] = at_stress_.strain;
    v["green_density_wet" + at + "_kg_m3"] = at_stress_.density_wet;
    v["green_density_dry" + at + "_kg_m3"] = at_stress_.density_dry;
    v["porosity" + at] = at_stress_.porosity;
    out << "  at " << d_.report_stress / 1e6 << " MPa (strain " << at_stress_.strain << "): green density " << at_stress_.density_wet / 1e3
        << " g/cm3 wet, " << at_stress_.density_dry / 1e3 << " g/cm3 dry, porosity " << at_stress_.porosity * 100 << " %\n";
  } else {
    out << "  " << d_.report_stress / 1e6 << " MPa not reached (peak " << max_stress_ / 1e6 << " MPa): no green density at "
        << d_.report_stress / 1e6 << " MPa\n";
  }
  if (!std::isnan(unloaded_.height)) {
    // The green body as the experiment measures it: after the punch has left it.
    const double spring = unloaded_.height_at_peak > 0 ? unloaded_.height / unloaded_.height_at_peak - 1 : std::nan("");
    v["compact_height_after_unloading_m"] = unloaded_.height;
    v["spring_back"] = spring;
    v["green_density_wet_after_unloading_kg_m3"] = unloaded_.density_wet;
    v["green_density_dry_after_unloading_kg_m3"] = unloaded_.density_dry;
    v["porosity_after_unloading"] = unloaded_.porosity;
    out << "  after unloading" << (d_.relax_time > 0 ? " and " + fmt_time(d_.relax_time) + " of relaxation" : std::string())
        << ": compact " << unloaded_.height * 1e3 << " mm high (spring-back " << spring * 100
        << " % of its height under load), green density " << unloaded_.density_wet / 1e3 << " g/cm3 wet, "
        << unloaded_.density_dry / 1e3 << " g/cm3 dry, porosity " << unloaded_.porosity * 100 << " %\n";
    // Rising after the punch let go, the compact expanded on the momentum its elastic energy gave it
    // (mass scaling multiplies that momentum): a static unloading would have stopped where the punch
    // left it. The rise is in the summary, and a warning when it is most of the spring-back.
    if (!std::isnan(height_at_release_) && unloaded_.height_at_peak > 0) {
      const double at_release = height_at_release_ / unloaded_.height_at_peak - 1;
      v["spring_back_at_release"] = at_release;
      out << "  the punch carried load up to a spring-back of " << at_release * 100 << " %; the compact rose "
          << (spring - at_release) * 100 << " % more after the punch let go\n";
      if (spring - at_release > 0.01 && spring - at_release > 0.5 * spring)
        out << "  warning: most of the spring-back came after the punch let go: the compact expanded on its own momentum, "
               "not by quasi-static recovery; lift the punch slower (/die_pressing/withdraw_speed_m_s, now "
            << d_.withdraw_speed << " m/s) or scale masses less\n";
    }
    // Measured with the punch still pressing on it, the compact was not unloaded.
    if (stress(s) > 1e-3 * max_stress_)
      out << "  warning: the punch still presses on the compact (" << fmt_stress(stress(s)) << ", " << 100 * stress(s) / max_stress_
          << " % of the peak) when it is measured: it springs back further than the punch was lifted; raise withdraw_m\n";
  }
  if (d_.experiment) {
    // Beside the experiment: its measured laws at this moisture, and the bound mass conservation
    // sets (every pore filled with water: no air left).
    const CompactionReference& x = *d_.experiment;
    const double w = x.w_wet_percent, X = w / (100 - w);
    const double rho = 1e3 * x.density_a * std::exp(x.density_b * w), phi = 0.01 * x.porosity_a * std::exp(x.porosity_b * w);
    const double rho_s = s.solid_volume > 0 ? s.solid_mass / s.solid_volume : 0;
    const double bound = (1 + X) / (1 / rho_s + X / d_.water_density);
    v["experiment_green_density_wet_kg_m3"] = rho;
    v["experiment_porosity"] = phi;
    v["no_air_green_density_wet_kg_m3"] = bound;
    out << "  experiment at " << w << " wt.% and " << x.pressure / 1e6 << " MPa (the measured laws): green density " << rho / 1e3
        << " g/cm3 wet, porosity " << phi * 100 << " %" << (rho > bound ? " (above the no-air bound " : " (no-air bound ")
        << bound / 1e3 << " g/cm3" << (rho > bound ? ": the law breaks mass conservation here)" : ")") << "\n";
    const auto compare = [&](const char* what, double dens, double por) {
      out << "    this run " << what << ": " << dens / 1e3 << " g/cm3 (" << std::showpos << 100 * (dens / rho - 1) << " %), porosity "
          << std::noshowpos << por * 100 << " % (" << std::showpos << 100 * (por - phi) << " points)" << std::noshowpos << "\n";
    };
    if (!std::isnan(unloaded_.height)) compare("after unloading", unloaded_.density_wet, unloaded_.porosity);
    if (!std::isnan(at_stress_.strain) && d_.report_stress == x.pressure) compare("at peak load", at_stress_.density_wet, at_stress_.porosity);
  }
  // The bed's own no-air bound (its solids with its water filling every pore). With the pore water
  // the compact can pass it only by the water's own compression (u / K_w of the water's volume);
  // without it, a denser compact has lost volume it does not have (the overlaps of plastic
  // contacts do not conserve volume).
  if (s.solid_mass > 0 && s.solid_volume > 0) {
    const double X = s.water_mass / s.solid_mass;
    const double own_bound = (1 + X) / (s.solid_volume / s.solid_mass + X / d_.water_density);
    v["no_air_bound_of_the_bed_kg_m3"] = own_bound;
    const auto bound_at = [&](double u) {  // the no-air bound with the water compressed by u
      const double squeeze = undrained() ? std::max(0.0, 1 - u / d_.water_bulk_modulus) : 1.0;
      return (1 + X) / (s.solid_volume / s.solid_mass + squeeze * X / d_.water_density);
    };
    const auto beyond = [&](const char* when, double dens, double u) {
      if (!(dens > bound_at(u) * (1 + 1e-6))) return;
      out << "  warning: " << when << " the compact (" << dens / 1e3 << " g/cm3 wet) is denser than its no-air bound ("
          << own_bound / 1e3 << " g/cm3: its solids with its water in every pore): the contacts' overlaps took volume the bed "
          << "does not have"
          << (undrained() ? "\n"
              : drained() ? " (drained: the water that could carry the load left the die)\n"
                          : ", and the pore water that would carry the load is off (/die_pressing/pore_water)\n");
    };
    if (!std::isnan(at_stress_.strain)) beyond(("at " + fmt_mpa(d_.report_stress)).c_str(), at_stress_.density_wet, pore_pressure_at_stress_);
    if (!std::isnan(unloaded_.height)) beyond("after unloading", unloaded_.density_wet, 0.0);
  }
  if (drained() && water_at_start_ > 0) {
    const double lost = water_at_start_ - s.water_mass;
    v["water_squeezed_out_kg"] = lost;
    if (!std::isnan(strain_saturated_)) v["strain_saturated"] = strain_saturated_;
    if (std::isnan(strain_saturated_))
      out << "  pore water (drained): the pores never filled: the compact kept all its water\n";
    else
      out << "  pore water (drained): the pores filled at strain " << strain_saturated_ << "; " << 100 * lost / water_at_start_
          << " % of the water (" << lost * 1e6 << " mg) left the die, and the densities above are of the compact with what remained ("
          << 100 * s.water_mass / s.solid_mass << " % of the solids' mass, dry basis)\n";
  }
  if (undrained() && s.water_mass > 0) {
    v["max_pore_pressure_Pa"] = max_pore_pressure_;
    if (!std::isnan(strain_saturated_)) v["strain_saturated"] = strain_saturated_;
    if (!std::isnan(at_stress_.strain)) v["pore_pressure" + at + "_Pa"] = pore_pressure_at_stress_;
    if (std::isnan(strain_saturated_))
      out << "  pore water: the pores never filled (air was left at every strain): the grains carried all the load\n";
    else
      out << "  pore water: the pores filled at strain " << strain_saturated_ << "; from there the water carried load, up to "
          << fmt_stress(max_pore_pressure_)
          << (std::isnan(at_stress_.strain) ? std::string() : " (" + fmt_stress(pore_pressure_at_stress_) + " of the " + fmt_mpa(d_.report_stress) + ")")
          << ": the compact can densify no further than its water allows\n";
  }
  long broken = 0, yielded = 0;
  for (std::size_t k = 0; k < s.bonds.size(); ++k) broken += s.bonds.broken[k], yielded += s.bonds.yielded[k];
  if (s.bonds.size() > 0) {
    v["bonds_broken"] = double(broken);
    v["bonds_yielded"] = double(yielded);
    out << "  bonds: " << broken << " of " << s.bonds.size() << " broken (" << 100.0 * double(broken) / double(s.bonds.size())
        << " %), " << yielded << " yielded\n";
  }
  if (max_inertial_ >= 0) v["max_inertial_number"] = max_inertial_;
  if (max_inertial_ < 0)
    out << "  quasi-static: not checked: the stress never exceeded " << 0.01 * d_.report_stress / 1e6
        << " MPa, where the check begins\n";
  else if (max_inertial_ > 1e-3)
    out << "  warning: the bed left the quasi-static regime: inertial number up to " << max_inertial_ << " (at strain "
        << strain_at_max_inertial_ << ", stress above " << 0.01 * d_.report_stress / 1e6
        << " MPa) > 1e-3; the stress includes inertia: press slower or scale masses less\n";
  else
    out << "  quasi-static: inertial number at most " << max_inertial_ << " (< 1e-3) once the stress exceeded "
        << 0.01 * d_.report_stress / 1e6 << " MPa\n";
}

}  // namespace gp
