#include "core/run/SceneRunner.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <numbers>
#include <numeric>
#include <sstream>

#include <omp.h>
#include <unistd.h>

#include "core/io/Checkpoint.hpp"
#include "core/engine/Integrator.hpp"
#include "core/io/JsonReader.hpp"
#include "core/engine/MemoryUse.hpp"
#include "core/run/MoistureSetup.hpp"
#include "core/io/ParticleFile.hpp"
#include "core/run/Provenance.hpp"
#include "core/run/StabilityMonitor.hpp"
#include "core/io/Results.hpp"
#include "generators/GranulePlacement.hpp"
#include "generators/RandomInsertion.hpp"
#include "generators/Rng.hpp"
#include "core/io/GranuleTemplateFile.hpp"

#include "Version.hpp"

namespace gp {

namespace {

std::string packing_report(const GranuleReport& r, const std::vector<Material>& mats) {
  std::ostringstream o;
  o << std::setprecision(4);
  o << "granule      " << r.count << " primary particles (size cut " << r.d_min * 1e6 << "-" << r.d_max * 1e6
    << " um), porosity " << r.porosity << " (core " << r.core_porosity << "), largest overlap " << r.max_overlap
    << " of a radius, " << r.iterations << " sweeps, " << r.seconds << " s\n";
  for (const auto& c : r.components)
    o << "             " << mats[c.material].name << ": " << c.count << " particles, mass fraction " << c.mass_fraction_generated
      << " (asked " << c.mass_fraction << "), d10/d50/d90 " << c.d10 * 1e6 << "/" << c.d50 * 1e6 << "/" << c.d90 * 1e6
      << " um (log-normal fit sigma " << c.fit.sigma << ")\n";
  for (const auto& w : r.warnings) o << "             note: " << w << "\n";
  return o.str();
}

std::string bond_report(const BondReport& r) {
  std::ostringstream o;
  o << std::setprecision(4);
  o << "bond network " << r.bonds << " bonds, " << r.bonds_per_particle_mean << " per particle (" << r.bonds_per_particle_min
    << "-" << r.bonds_per_particle_max << "), L0/(ri+rj) median " << r.length0_ratio.q50 << " (" << r.length0_ratio.min
    << "-" << r.length0_ratio.max << "), " << (r.connected ? "one connected piece" : "NOT connected: ") ;
  if (!r.connected) o << r.components << " pieces, the largest " << r.largest_component << " particles, " << r.isolated << " without a bond";
  o << "\n";
  return o.str();
}

std::string hms(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--:--";
  const long t = long(s + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

// The state kept at the last monitor check that passed (written out if the run goes unstable).
struct GoodState {
  Particles p;
  double time = 0;
  long step = 0;
};

}  // namespace

CostModel estimated_cost(int threads) {
  // Measured with `granupress bench` on the 2-core development machine (see tests/benchmarks/README.md):
  // 8e6 particle-steps/s and 3e7 bond-updates/s on one thread (the bond kernel of 2026-12-25: 2.0e7
  // out of cache, 3.6e7 in cache); two threads 1.6 times that.
  CostModel c;
  const double more = std::max(1.0, threads / 2.0);
  c.particle_steps_per_s = threads <= 1 ? 8e6 : 8e6 * 1.6 * more;
  c.bond_updates_per_s = threads <= 1 ? 3e7 : 3e7 * 1.6 * more;
  return c;
}

namespace {

// Each material a source brings (used[m] & 1, scene indices) meets the others present (any used[m])
// and every wall: each such pair needs an interaction. Throws naming the source's file.
void require_interactions(const SceneSpec& spec, const std::vector<char>& used, const std::string& file, const std::string& what) {
  for (std::size_t a = 0; a < used.size(); ++a) {
    if (!(used[a] & 1)) continue;
    for (std::size_t c = 0; c < used.size(); ++c)
      if (used[c] && !spec.interactions.has(int(a), int(c)))
        throw std::runtime_error(file + ": /interactions: no interaction for the pair " + spec.materials[a].name + "-" +
                                 spec.materials[c].name + " (materials of the " + what + ")");
    for (const auto& w : spec.walls)
      if (!spec.interactions.has(int(a), w.material))
        throw std::runtime_error(file + ": /interactions: no interaction for the pair " + spec.materials[a].name + "-" +
                                 spec.materials[w.material].name + " (wall \"" + w.name + "\")");
  }
}

}  // namespace

GranuleTemplate make_granule_type(const GranuleSource& g, const SceneSpec& spec, std::vector<std::string>& info) {
  GranuleTemplate t;
  const std::size_t info0 = info.size();
  if (g.generate) {
    Particles p;
    const GranuleReport rep = pack_granule(*g.generate, p);
    info.push_back(packing_report(rep, spec.materials));
    if (const double eps = g.generate->represented_porosity; eps >= 0) {
      // The packed spheres carry the mass of the real, denser granule: (1 - eps) of the granule's
      // volume over the spheres' own (GranuleTemplate::density_factor).
      const double D = g.generate->diameter, V = std::numbers::pi / 6 * D * D * D;
      t.density_factor = (1 - eps) * V / rep.solid_volume;
      std::ostringstream o;
      o << std::setprecision(4) << "             represents a granule of porosity " << eps << ": primary densities x "
        << t.density_factor << " (the spheres fill " << rep.solid_volume / V << " of the granule)\n";
      info.push_back(o.str());
    }
    if (spec.bond_generate) {
      BondSpec bs = *spec.bond_generate;
      bs.material = spec.bond_file_material;
      info.push_back(bond_report(generate_bonds(p, bs, t.bonds)));
    }
    t.x = p.x;
    t.r = p.r;
    t.material = p.material;
    for (const auto& m : spec.materials) t.material_names.push_back(m.name);
    for (const auto& m : spec.bond_materials) t.bond_material_names.push_back(m.name);
    for (std::size_t k = info0; k < info.size(); ++k) t.report += info[k];
    return t;
  }
  t = load_granule_template(g.template_file);
  // Template materials are matched to the scene's by name.
  std::vector<int> to_scene(t.material_names.size(), -1);
  for (std::size_t a = 0; a < t.material_names.size(); ++a)
    for (std::size_t q = 0; q < spec.materials.size(); ++q)
      if (spec.materials[q].name == t.material_names[a]) to_scene[a] = int(q);
  std::vector<char> used(spec.materials.size(), 0);  // scene indices the template uses
  for (int& m : t.material) {
    if (m < 0 || std::size_t(m) >= to_scene.size() || to_scene[m] < 0)
      throw std::runtime_error(g.template_file + ": the template's material \"" +
                               (m >= 0 && std::size_t(m) < t.material_names.size() ? t.material_names[m] : "?") +
                               "\" is not in /materials");
    m = to_scene[m];
    used[std::size_t(m)] = 1;
  }
  require_interactions(spec, used, g.template_file, "template");
  info.push_back("granule      " + std::to_string(t.r.size()) + " particles and " + std::to_string(t.bonds.size()) +
                 " bonds from " + g.template_file + "\n");
  return t;
}

namespace {

constexpr double kPi = std::numbers::pi;

// Particles [first, first + count) of a granule whose densities are its materials' times f
// (GranuleTemplate::density_factor); the list stays empty while every factor is 1.
void mark_density_factor(BuiltScene& b, std::size_t first, std::size_t count, double f) {
  if (f == 1) return;
  b.density_factor.resize(std::max(b.density_factor.size(), first + count), 1.0);
  std::fill_n(b.density_factor.begin() + std::ptrdiff_t(first), count, f);
}

std::vector<double> densities(const SceneSpec& spec) {
  std::vector<double> d;
  for (const auto& m : spec.materials) d.push_back(m.density);
  return d;
}

void place_granule_bed(const GranuleBedSpec& bed, const SceneSpec& spec, System& s, BuiltScene& b) {
  std::vector<GranuleTemplate> types;
  for (std::size_t k = 0; k < bed.types.size(); ++k) {
    b.info.push_back("granule type " + std::to_string(k + 1) + " (" + std::to_string(bed.counts[k]) + " copies)\n");
    types.push_back(make_granule_type(bed.types[k], spec, b.info));
  }
  std::vector<const GranuleTemplate*> ptrs;
  for (const auto& t : types) ptrs.push_back(&t);
  const Wall* die = nullptr;
  const Wall* floor = nullptr;
  for (const auto& w : s.walls) {
    if (w.name == bed.die) die = &w;
    if (w.name == bed.floor) floor = &w;
  }
  PlacementSpec ps;
  ps.die_radius = die->radius;
  ps.axis_x = die->point.x;
  ps.axis_y = die->point.y;
  ps.floor_z = floor->point.z;
  ps.counts = bed.counts;
  ps.random_orientation = bed.random_orientation;
  ps.candidates = bed.candidates;
  ps.clearance = bed.clearance;
  ps.seed = bed.seed;
  // Each type's mass with its water (the scene's moisture), and its bounding volume.
  const std::vector<double> rho = densities(spec);
  const double wet = 1 + (spec.moisture ? spec.moisture->X : 0.0);
  std::vector<double> mass(types.size(), 0.0);
  for (std::size_t k = 0; k < types.size(); ++k)
    for (std::size_t q = 0; q < types[k].r.size(); ++q)
      mass[k] += 4.0 / 3.0 * kPi * std::pow(types[k].r[q], 3) * rho[types[k].material[q]] * types[k].density_factor * wet;
  if (bed.fill_mass > 0) {
    // As many granules as make the fill mass, the types in the proportions of their counts.
    double share_sum = 0, mix_mass = 0;
    for (int c : bed.counts) share_sum += c;
    for (std::size_t k = 0; k < types.size(); ++k) mix_mass += bed.counts[k] / share_sum * mass[k];
    const double n = bed.fill_mass / mix_mass;
    for (std::size_t k = 0; k < types.size(); ++k) ps.counts[k] = std::max(0, int(std::lround(n * bed.counts[k] / share_sum)));
    if (std::accumulate(ps.counts.begin(), ps.counts.end(), 0) == 0) ps.counts[0] = 1;
  }
  if (bed.pour) {
    // The spheres' density: the granules' mean mass over their mean bounding volume (only the ratio
    // of weight to stiffness matters for where they come to rest).
    double m = 0, v = 0;
    for (std::size_t k = 0; k < types.size(); ++k)
      m += ps.counts[k] * mass[k], v += ps.counts[k] * 4.0 / 3.0 * kPi * std::pow(bounding_radius(types[k]), 3);
    ps.pour = *bed.pour;
    ps.pour->density = v > 0 ? m / v : 1000;
    ps.pour->gravity = std::max(norm(spec.gravity), 1e-3);
  }
  const PlacementReport rep = place_granules(ptrs, ps, rho, spec.bond_file_material, s.p, s.bonds);
  b.granules = rep.granules;
  for (const auto& g : rep.granules) mark_density_factor(b, g.first, g.count, types[std::size_t(g.type)].density_factor);
  double fill = 0;
  for (std::size_t k = 0; k < types.size(); ++k) fill += ps.counts[k] * mass[k];
  std::ostringstream o;
  o << std::setprecision(4) << "granule bed  " << rep.granules.size() << " granules (" << fill * 1e3 << " g with water) "
    << (rep.pour ? "poured" : "placed") << " in the die (diameter " << 2 * ps.die_radius * 1e3 << " mm) in " << rep.seconds
    << " s, " << (ps.random_orientation ? "random orientations" : "as generated") << "; bed top "
    << (rep.bed_top - ps.floor_z) * 1e3 << " mm above the floor, bounding-sphere packing fraction " << rep.bounding_packing
    << ", fill density " << fill / (kPi * ps.die_radius * ps.die_radius * (rep.bed_top - ps.floor_z)) / 1e3 << " g/cm3\n";
  if (rep.pour)
    o << "             poured as spheres to rest in " << rep.pour->time << " s (" << rep.pour->steps
      << " steps, fastest sphere " << rep.pour->fastest << " m/s), largest overlap " << rep.pour->max_overlap
      << " of the clearance\n";
  b.info.push_back(o.str());
}

}  // namespace

BuiltScene build_scene(const SceneSpec& spec, std::unique_ptr<SceneController> controller) {
  BuiltScene b;
  System& s = b.sys;
  s.materials = spec.materials;
  s.interactions = spec.interactions;
  s.walls = spec.walls;
  s.gravity = spec.gravity;
  s.sort_particles = true;
  Diagnostics d;
  d.file = spec.file;
  std::vector<long> ids;  // the particle file's ids, which the bond file names
  try {
    for (std::size_t k = 0; k < spec.insertions.size(); ++k) {
      const InsertionSpec& ins = spec.insertions[k];
      const int shape = k < spec.insertion_clump.size() ? spec.insertion_clump[k] : -1;
      if (shape < 0) {
        insert_random(ins, s.p);
        continue;
      }
      // Clumps in the bounding spheres placed, each turned at random (uniform over rotations, Shoemake 1992).
      Rng rng(ins.seed ^ 0x9E3779B97F4A7C15ULL);
      constexpr double kTwoPi = 6.283185307179586476925;
      // In plane strain each is turned about y only (uniform angle), so its members stay in the plane.
      for (const auto& [x, r] : place_random(ins)) {
        const double u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform();
        const std::array<double, 4> q =
            spec.plane_strain ? turn_about_y(kTwoPi * u1)
                              : std::array<double, 4>{std::sqrt(1 - u1) * std::sin(kTwoPi * u2), std::sqrt(1 - u1) * std::cos(kTwoPi * u2),
                                                      std::sqrt(u1) * std::sin(kTwoPi * u3), std::sqrt(u1) * std::cos(kTwoPi * u3)};
        add_clump(s, spec.clump_shapes[shape], x, q, ins.density, ins.material);
      }
    }
    if (spec.granule) {
      // One granule, as generated (or as saved), centred where the scene says.
      const std::size_t first = s.p.size();
      const GranuleTemplate t = make_granule_type(*spec.granule, spec, b.info);
      append_granule(t, spec.granule->center, kNoRotation, densities(spec), spec.bond_file_material, s.p, s.bonds);
      mark_density_factor(b, first, s.p.size() - first, t.density_factor);
    }
    if (spec.granule_bed) place_granule_bed(*spec.granule_bed, spec, s, b);
    for (const auto& lp : spec.listed_particles) {
      s.p.add(lp.x, lp.radius, spec.materials[lp.material].density, lp.material, lp.v);
      s.p.w.back() = lp.w;
      if (lp.fixed) s.p.fix(s.p.size() - 1);
    }
    if (!spec.particle_file.empty()) {
      const std::size_t first = s.p.size();
      ParticleFileMaterials table;
      for (const auto& m : spec.materials) table.names.push_back(m.name), table.density.push_back(m.density);
      table.fallback = spec.particle_file_material;  // -1: the file's material column names each row's
      read_particle_csv(spec.particle_file, table, s.p, &ids);
      // Every material the file uses meets the others and the walls: each pair needs an interaction.
      std::vector<char> used(spec.materials.size(), 0);
      for (std::size_t k = first; k < s.p.size(); ++k) used[std::size_t(s.p.material[k])] = 1;
      for (const auto& ins : spec.insertions) used[std::size_t(ins.material)] |= 2;
      require_interactions(spec, used, spec.particle_file, "particle file");
      bool swelled = false;
      for (std::size_t k = first; k < s.p.size(); ++k) {
        // Swollen grains: radii grow by f at the swollen density (read_particle_csv used it), so mass by f^3.
        const double f = spec.radius_factor(s.p.material[k]);
        if (f == 1.0) continue;
        swelled = true;
        s.p.r[k] *= f;
        s.p.m[k] *= f * f * f;
        if (s.p.fixed(k)) continue;  // held in place: no 1/m to update
        s.p.inv_m[k] = 1 / s.p.m[k];
        s.p.inv_inertia[k] = 1 / (0.4 * s.p.m[k] * s.p.r[k] * s.p.r[k]);
      }
      if (swelled) {
        b.warnings.push_back("note: particles of " + spec.particle_file + " swelled by their materials' radius factors "
                             "in place: they may overlap");
      }
    }
  } catch (const std::exception& e) {
    d.error("/particles", e.what());
    d.throw_if_any();
  }
  // Outside the particles' try: its message names /bonds and the bond file once.
  if (!spec.bond_file.empty()) {
    try {
      read_bond_csv(spec.bond_file, ids, s.p, spec.bond_file_material, s.bonds, &b.warnings);
    } catch (const std::runtime_error& e) {
      d.error("/bonds", e.what());
      d.throw_if_any();
    }
  }
  if (spec.plane_strain) {
    // Discs in one x-z plane: inserted particles are; granules and particle files must be too.
    s.planar = true;
    for (std::size_t i = 0; i < s.p.size(); ++i)
      if (std::abs(s.p.x[i].y - s.p.x[0].y) > 1e-9 * std::max(s.p.r[i], 1e-300)) {
        d.error("/plane_strain", "particle " + std::to_string(s.p.id[i]) + " lies off the plane y = " + std::to_string(s.p.x[0].y) +
                                     " m of the first particle: plane strain needs every centre in one x-z plane");
        d.throw_if_any();
      }
    for (std::size_t i = 0; i < s.p.size(); ++i) { s.p.v[i].y = 0; s.p.w[i].x = 0; s.p.w[i].z = 0; }
  }
  s.bond_materials = spec.bond_materials;
  s.p.shrink_to_fit();  // paper scale: 2.4 million bonds grown one by one leave ~100 B/bond unused
  s.bonds.shrink_to_fit();
  std::vector<double> X_of_particle;
  if (spec.moisture && spec.granule_bed && spec.moisture->granule_std_percent > 0) {
    const std::vector<double> w = draw_granule_moisture(*spec.moisture, b.granules.size());
    for (const auto& line : apply_granule_moisture(spec, b.granules, w, s)) b.info.push_back(line);
    b.granule_moisture_percent = w;
    X_of_particle.assign(s.p.size(), 0.0);
    for (std::size_t g = 0; g < b.granules.size(); ++g)
      for (std::size_t k = 0; k < b.granules[g].count; ++k) X_of_particle[b.granules[g].first + k] = spec.moisture->to_dry(w[g]);
  }
  b.density_factor.resize(b.density_factor.empty() ? 0 : s.p.size(), 1.0);  // particles added after the granules
  mass_balance(spec, X_of_particle, s, b.density_factor);
  if (spec.mass_scale != 1) {
    s.mass_scale = spec.mass_scale;
    for (std::size_t k = 0; k < s.clumps.size(); ++k) {
      s.clumps.m[k] *= spec.mass_scale;
      s.clumps.inertia[k] *= spec.mass_scale;
    }
    for (std::size_t i = 0; i < s.p.size(); ++i) {
      s.p.m[i] *= spec.mass_scale;
      s.p.inv_m[i] /= spec.mass_scale;
      s.p.inv_inertia[i] /= spec.mass_scale;
    }
    b.warnings.push_back("note: mass scaling: particle masses x " + std::to_string(spec.mass_scale) +
                         " (time step x " + std::to_string(std::sqrt(spec.mass_scale)) +
                         "); inertia is exaggerated by the same factor: watch the inertial number");
  }
  if (s.bonds.size() > 0) b.bond_kernel = make_bond_kernel(spec.bond_model);
  ContactLawVariant law;
  make_contact_law(spec.contact_model, spec.rolling_model, law);
  s.contact_between_bonded = spec.contact_between_bonded;
  b.kernel = make_force_kernel(law, s, spec.contact_options);
  b.controller = std::move(controller);
  b.controller->start(s);
  double rmax = 0;
  for (double r : s.p.r) rmax = std::max(rmax, r);
  s.search.skin = spec.skin > 0 ? spec.skin : spec.skin_fraction * 2 * rmax;
  const double v = spec.impact_speed > 0 ? spec.impact_speed : b.controller->expected_impact_speed(s);
  const TimeStepReport probe = time_step_report(s, *b.kernel, v, 1.0);
  const double dt = spec.dt > 0 ? spec.dt : spec.dt_fraction * probe.critical;
  b.ts = time_step_report(s, *b.kernel, v, dt);
  s.dt = dt;
  if (b.ts.fraction > 1.0) {
    std::ostringstream m;
    m << "the time step " << dt << " s is " << std::setprecision(3) << b.ts.fraction
      << " times the stable limit " << b.ts.critical << " s (Rayleigh " << b.ts.rayleigh << " s, contact time/10 "
      << b.ts.contact_time / 10 << " s at " << v << " m/s)";
    if (!spec.allow_large_time_step) {
      d.error("/time_step", m.str() + "; allowed: at most the limit, or set \"allow_large_time_step\": true");
      d.throw_if_any();
    }
    b.warnings.push_back("warning: " + m.str() + "; running anyway (allow_large_time_step)");
  }
  return b;
}

namespace {

std::string percent(double x) {
  std::ostringstream o;
  o << std::setprecision(3) << 100 * x << " %";
  return o.str();
}

// What the error budget chose, what it predicts (measured on the benchmark bed), what the scene kept.
void describe_accuracy(const SceneSpec::AccuracyChoice& a, std::ostream& out) {
  const AccuracySetting& p = a.pick.setting;
  out << "accuracy     budget: stress-strain error <= " << (a.budget.stress_rel_error ? percent(*a.budget.stress_rel_error) : "any")
      << ", green density error <= " << (a.budget.density_rel_error ? percent(*a.budget.density_rel_error) : "any") << " (rules "
      << a.rules_file << ", measured on " << a.measured_on << ")\n";
  out << std::setprecision(6) << "             chosen: mass scaling " << p.mass_scaling_factor << ", time step " << p.fraction_of_critical
      << " of the limit, skin " << p.skin_fraction_of_diameter << " of the largest diameter, measured at " << p.punch_speed_m_s
      << " m/s\n";
  for (const auto& k : a.applied) out << "             set by the budget: " << k << "\n";
  for (const auto& k : a.explicit_) out << "             explicit in the scene (wins over the budget): " << k << "\n";
  out << "             predicted: stress-strain error " << percent(p.stress_rel_error) << " (over " << 100 * a.window_lo << "-"
      << 100 * a.window_hi << " % strain";
  if (a.also_hi > 0) out << " and over " << 100 * a.also_lo << "-" << 100 * a.also_hi << " %, the larger";
  out << "), green density error "
      << percent(p.density_rel_error) << "; cost " << percent(p.wall_s / a.reference_wall_s) << " of the finest setting's wall time ("
      << std::setprecision(3) << p.wall_s << " s against " << a.reference_wall_s << " s, " << p.steps << " steps against "
      << a.reference_steps << ", on the benchmark bed)\n";
  for (const auto& n : a.pick.notes) out << (a.pick.within_budget ? "note: accuracy: " : "warning: accuracy: ") << n << "\n";
}

}  // namespace

void describe(const SceneSpec& spec, const BuiltScene& b, std::ostream& out, const CostModel& est) {
  const System& s = b.sys;
  out << "scene        " << spec.file << " (" << spec.type << ")\n";
  if (!spec.description.empty()) out << "             " << spec.description << "\n";
  out << "particles    " << s.p.size() << "\n";
  for (const auto& line : b.info) out << line;
  if (spec.moisture) {
    out << "moisture     " << std::setprecision(4) << spec.moisture->law_percent(spec.moisture->X) << " % ("
        << (spec.moisture->wet_basis ? "wet" : "dry") << " basis; dry basis X = " << spec.moisture->X << " kg water/kg solid)\n";
    for (const auto& line : spec.moisture_record) out << "             " << line << "\n";
  }
  out << "walls        " << s.walls.size() << ":";
  for (const auto& w : s.walls) out << " " << w.name;
  out << "\n";
  if (s.bonds.size() > 0)
    out << "bonds        " << s.bonds.size() << " (" << b.bond_kernel->name() << ", " << std::setprecision(3)
        << 2.0 * s.bonds.size() / s.p.size() << " per particle)\n";
  out << "contact law  " << b.kernel->name() << (spec.contact_options.clip_attractive ? " (attractive normal force clipped)" : "")
      << (spec.contact_options.spring_only_cap ? "; Coulomb cap on the spring part only (MUSEN/LIGGGHTS variant: |Ft| may exceed mu Fn)"
                                               : "; Coulomb cap on the whole tangential force") << "\n";
  if (s.bonds.size() > 0)
    out << "             bonded pairs: " << (s.contact_between_bonded ? "also touch (contact force where the spheres overlap)"
                                                                     : "no contact force while the bond holds") << "\n";
  out << std::setprecision(4);
  out << "time step    Rayleigh " << b.ts.rayleigh << " s; contact time " << b.ts.contact_time << " s at expected impact speed "
      << b.ts.impact_speed << " m/s\n";
  if (s.bonds.size() > 0)
    out << "             bonds: axial 2/omega_max (Gershgorin over each particle's bonds) " << b.ts.bond_axial << " s, rotational " << b.ts.bond_rotational
        << " s\n";
  out << "             stable limit min(Rayleigh, contact time/10" << (s.bonds.size() > 0 ? ", bond steps" : "") << ") = " << b.ts.critical << " s; chosen " << b.ts.chosen
      << " s (" << b.ts.fraction << " of the limit)\n";
  const double T = b.controller->expected_duration();
  const double steps = T / b.ts.chosen;
  out << "duration     about " << T << " s simulated, " << std::setprecision(3) << steps << " steps\n";
  out << "skin         " << s.search.skin << " m\n";
  out << "memory       " << memory_line(s) << " at set-up (pairs exist from the first step)\n";
  const double secs = steps * (double(s.p.size()) / est.particle_steps_per_s + double(s.bonds.size()) / est.bond_updates_per_s);
  out << "estimate     about " << hms(secs) << " on " << omp_get_max_threads() << " threads (cost model: "
      << est.particle_steps_per_s << " particle-steps/s" << (s.bonds.size() > 0 ? ", " : "")
      << (s.bonds.size() > 0 ? std::to_string(long(est.bond_updates_per_s)) + " bond-updates/s" : "") << ")\n";
  if (spec.accuracy) describe_accuracy(*spec.accuracy, out);
  for (const auto& w : b.warnings) out << w << "\n";
}

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void on_stop_signal(int sig) {
  g_stop_signal = sig;
  const char msg[] = "\ngranupress: signal received: writing a checkpoint and the results at the next step (a second signal kills at once)\n";
  [[maybe_unused]] const auto n = write(2, msg, sizeof msg - 1);
}

}  // namespace

int stop_signal_received() { return g_stop_signal; }

void install_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;  // the second signal takes the default action
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

namespace {

// The end of a finished run: the scene's summary and the run's own figures, into /summary and the log.
// This session's step loop: its wall time and steps (the phases' shares are of that time).
struct LoopTiming {
  double seconds = 0;
  long steps = 0;
};

// "time per step 0.87 ms ...: contacts 35 %, bonds 45 %, ..." for the summary, and the same figures
// into /run_info (before the summary closes the file).
std::string report_phase_times(const PhaseTimes& t, const LoopTiming& loop, Results& res) {
  if (loop.steps <= 0 || loop.seconds <= 0) return "";
  const std::pair<const char*, double> phases[] = {{"contacts", t.contacts},         {"bonds", t.bonds},
                                                   {"integration", t.integration},   {"neighbour search", t.neighbours},
                                                   {"output", t.output},             {"monitor", t.monitor},
                                                   {"other", loop.seconds - t.total()}};
  std::ostringstream o;
  o << "  time per step " << std::setprecision(3) << 1e3 * loop.seconds / double(loop.steps) << " ms over this session's "
    << loop.steps << " steps:";
  res.run_info("time_per_step_s", loop.seconds / double(loop.steps));
  bool first = true;
  for (const auto& [name, sec] : phases) {
    if (std::string(name) == "bonds" && sec == 0) continue;  // no bonds in the scene
    o << (first ? " " : ", ") << name << " " << std::setprecision(1) << std::fixed << 100 * std::max(sec, 0.0) / loop.seconds
      << std::defaultfloat << " %";
    first = false;
    std::string key = std::string("time_share_") + name;
    for (char& ch : key) if (ch == ' ') ch = '_';
    res.run_info(key, std::max(sec, 0.0) / loop.seconds);
  }
  return o.str() + "\n";
}

void finish_run(const SceneSpec& spec, BuiltScene& b, Results& res, const RunLoopState& L, const RunOptions& opt,
                RunOutcome& outcome, const LoopTiming& loop, std::ostream& log) {
  const System& s = b.sys;
  const SceneController& c = *b.controller;
  std::map<std::string, double> values{{"steps", double(s.step)}, {"time_step_s", s.dt},
                                       {"neighbor_rebuilds", double(s.search.rebuilds)}};
  std::ostringstream sum;
  c.summary(s, values, sum);
  values["mass_scale"] = s.mass_scale;
  std::map<std::string, std::string> text;
  if (spec.moisture) {
    values["moisture_percent"] = spec.moisture->law_percent(spec.moisture->X);
    values["moisture_dry_basis"] = spec.moisture->X;
    text["moisture_basis"] = spec.moisture->wet_basis ? "wet" : "dry";
    std::string rec;
    for (const auto& line : spec.moisture_record) rec += line + "\n";
    text["moisture_parameters_used"] = rec;
    if (!b.granule_moisture_percent.empty()) {
      std::ostringstream o;
      o << std::setprecision(6);
      for (double w : b.granule_moisture_percent) o << w << " ";
      text["granule_moisture_percent"] = o.str();
    }
  }
  // The wall time goes to /run_info, not /summary: /summary is the same for two identical runs.
  res.run_info("wall_time_s", outcome.wall_seconds);
  res.run_info("resumes", L.resumes);
  if (opt.max_overlap >= 0) res.run_info("max_overlap_override", opt.max_overlap);
  res.run_info("state_bytes", double(memory_use(s, b.kernel->scratch_bytes()).total()));
  res.run_info("peak_resident_bytes", double(peak_resident_bytes()));
  const std::string phase_line = report_phase_times(s.times, loop, res);
  res.summary(values, text);
  values["wall_time_s"] = outcome.wall_seconds;
  outcome.summary = values;
  outcome.columns = res.columns();
  outcome.rows = res.rows();
  log << "\nsummary\n" << sum.str();
  if (b.ts.fraction > 1)
    log << "  warning: the time step was " << std::setprecision(3) << b.ts.fraction
        << " times the stable limit (allow_large_time_step): a run that stays finite can still be wrong (in the stability "
           "stress test, 2 times the limit gave a final stress 40 % low); rerun at 1 or less to check\n";
  log << "  " << s.p.size() << " particles, " << s.step << " steps of " << s.dt << " s, " << s.search.rebuilds
      << " neighbour rebuilds, run time " << hms(outcome.wall_seconds) << " (" << std::setprecision(4) << outcome.wall_seconds
      << " s)" << (L.resumes ? ", over " + std::to_string(L.resumes + 1) + " sessions" : "") << "\n";
  log << phase_line;
  log << "  memory: " << memory_line(s, b.kernel->scratch_bytes()) << "; peak resident " << std::setprecision(4)
      << double(peak_resident_bytes()) / 1e6 << " MB\n";
  log << "  results: " << res.h5_path() << ", " << res.dir() << "/series.csv, " << res.dir() << "/snapshots.xdmf\n";
}

// The run's output files, and the loop's state: continued from a checkpoint, or started here with
// the first force pass, the first series row, the first snapshot and the monitor's energy budget.
std::unique_ptr<Results> open_results(const SceneSpec& spec, BuiltScene& b, const Provenance& prov, const RunOptions& opt,
                                      const Checkpoint* from, double series_dt, double snap_dt, RunLoopState& L,
                                      std::ostream& log) {
  System& s = b.sys;
  const SceneController& c = *b.controller;
  ForceKernel& k = *b.kernel;
  BondKernel* bk = b.bond_kernel.get();
  // The scene type's columns, then those every scene type can add (ExtraSeries).
  std::vector<std::string> cols = c.columns(s);
  for (std::string& x : spec.extra_series.columns(s)) cols.push_back(std::move(x));
  if (from) {
    // The state was restored: no initial force pass (the forces of the last step are in it).
    L = from->loop;
    L.resumes += 1;
    log << "resumed at step " << s.step << " (t = " << s.time << " s) from " << opt.out_dir << "/checkpoint.h5, resume "
        << L.resumes << "\n";
    return std::make_unique<Results>(opt.out_dir, cols, prov, &from->results);
  }
  rebuild_neighbors(s);
  k.compute(s);
  if (bk) bk->compute(s);
  if (s.planar) constrain_to_plane(s);
  if (s.clumps.size()) clumps_gather(s);  // the first half kick of the clumps needs their forces
  auto res = std::make_unique<Results>(opt.out_dir, cols, prov);
  std::vector<double> row;
  c.row(s, row);
  spec.extra_series.append(s, row);
  res->add_row(row);
  L.next_series = series_dt;
  L.next_snap = snap_dt;
  res->snapshot(s.time, s.p, "initial", &s.bonds);
  // Energy bookkeeping for the monitor: kinetic energy can never exceed what went in.
  L.e_kin0 = kinetic_energy(s);
  L.e_el0 = k.contact_energy(s) + (bk ? bk->bond_energy(s) : 0.0);
  L.pe0 = gravity_potential(s);
  return res;
}

}  // namespace

RunOutcome run_scene(const SceneSpec& spec, BuiltScene& b, const RunOptions& opt, std::ostream& log, const Checkpoint* from) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  System& s = b.sys;
  ForceKernel& k = *b.kernel;
  SceneController& c = *b.controller;
  BondKernel* bk = b.bond_kernel.get();
  for (const auto& w : b.warnings) log << w << "\n";

  Provenance prov{spec.text, spec.file, settings_used_json(spec, b, omp_get_max_threads()), omp_get_max_threads()};
  const double T = c.expected_duration();
  const double series_dt = spec.series_interval > 0 ? spec.series_interval : T / 1000.0;
  const double snap_dt = spec.snapshot_interval > 0 ? spec.snapshot_interval : 1e300;
  RunLoopState L;
  std::vector<double> row;
  const std::unique_ptr<Results> res_ptr = open_results(spec, b, prov, opt, from, series_dt, snap_dt, L, log);
  Results& res = *res_ptr;
  GoodState good{s.p, s.time, s.step};

  auto elapsed = [&] { return std::chrono::duration<double>(clock::now() - t0).count(); };
  auto total_wall = [&] { return L.wall_seconds + elapsed(); };
  double last_progress = 0, last_checkpoint = 0;
  long last_progress_step = s.step;
  const double frac0 = from ? std::clamp(c.progress(s), 0.0, 1.0) : 0.0;
  RunOutcome outcome;
  const std::string ckpt_path = opt.out_dir + "/checkpoint.h5";
  auto save_checkpoint = [&] {
    Checkpoint ck;
    ck.scene_text = spec.text;
    ck.scene_file = spec.file.empty() ? "" : std::filesystem::absolute(spec.file).string();
    ck.threads = omp_get_max_threads();
    ck.checkpoint_every_s = opt.checkpoint_every_s;
    ck.loop = L;
    ck.loop.wall_seconds = total_wall();
    c.save_state(ck.controller);
    ck.results = res.state();
    res.run_info("wall_time_s", total_wall());
    res.run_info("resumes", L.resumes);
    res.flush();
    const auto w0 = clock::now();
    write_checkpoint(ckpt_path, s, ck);
    last_checkpoint = elapsed();
    if (!opt.quiet)
      log << "checkpoint   step " << s.step << " written to " << ckpt_path << " in " << std::setprecision(3)
          << std::chrono::duration<double>(clock::now() - w0).count() << " s\n" << std::flush;
  };

  StabilityMonitor monitor;
  monitor.max_overlap_fraction = spec.max_overlap_fraction;
  monitor.time_step_fraction = b.ts.fraction;

  auto fail = [&](const std::string& why) {
    outcome.exit_code = 3;
    outcome.diagnosis = why;
    res.flush();
    res.snapshot(good.time, good.p, "last_good_state", &s.bonds);
    std::map<std::string, double> v{{"unstable", 1}, {"last_good_time_s", good.time}, {"last_good_step", double(good.step)}};
    res.run_info("wall_time_s", total_wall());
    res.summary(v, {{"diagnosis", why}});
    log << "\nerror: run stopped, unstable: " << why << "\n"
        << "       the last good state (t = " << good.time << " s, step " << good.step << ") is snapshot '"
        << "last_good_state' in " << res.h5_path() << "\n";
  };

  if (!from) {
    // A run must not start with an explosion: overlaps the generator or a particle file left are
    // elastic energy the first steps turn into speed (a 10 % overlap of Hertz spheres: tens of m/s),
    // which the time step, chosen for the scene's impact speed, may not resolve.
    const Overlap o = worst_overlap(s);
    if (const std::string why = monitor.check_start(o, L.e_el0); !why.empty()) {
      fail(why);
      return outcome.wall_seconds = total_wall(), outcome;
    }
    if (o.fraction > 0.05)
      log << "warning: the run starts with an overlap of " << std::setprecision(3) << o.fraction << " of the radius between "
          << o.between << "; the contacts hold " << L.e_el0 << " J of elastic energy, released as speed in the first steps\n";
  }

  s.times = PhaseTimes{};
  const long loop_step0 = s.step;
  const double loop_t0 = elapsed();
  bool done = false;
  while (!done) {
    step(s, k, bk);
    for (const Wall& w : s.walls) L.wall_work_in += std::max(w.power, 0.0) * s.dt;
    done = c.after_step(s);
    const int signal_now = g_stop_signal;
    const bool stop_now = !done && (signal_now != 0 || (opt.stop_at_step >= 0 && s.step >= opt.stop_at_step));
    bool checked = false;

    // A series row or snapshot is written only from a checked state: between the monitor's full
    // checks, the step a row is due gets all but the overlap pass (finite particles, kinetic energy
    // and wall forces, the energy balance), so that a blow-up stops the run before it writes inf or
    // NaN (the stability stress test at 5 x the time-step limit wrote such rows for 40 steps before
    // the full check caught it).
    const bool row_due = s.time >= L.next_series || done || c.take_row_request();
    const bool snap_due = s.time >= L.next_snap && !done;
    const bool full_check = s.step % spec.monitor_every == 0 || done || stop_now;
    if (full_check || row_due || snap_due) {
      std::string why;
      {
        const PhaseTimer timer(s.times.monitor);
        why = monitor.check(s, L, full_check);
      }
      if (!why.empty()) {
        fail(why);
        return outcome.wall_seconds = total_wall(), outcome;
      }
    }
    if (full_check) {  // the last good state and checkpoints come from fully checked states only
      const PhaseTimer timer(s.times.monitor);
      checked = true;
      good.p = s.p;
      good.time = s.time;
      good.step = s.step;
    }

    const PhaseTimer output_timer(s.times.output);  // rows, snapshots, progress, checkpoints
    if (row_due) {
      c.row(s, row);
      spec.extra_series.append(s, row);
      res.add_row(row);
      if (s.time >= L.next_series) {  // a requested row leaves the regular ones where they were
        L.next_series += series_dt;
        while (L.next_series <= s.time) L.next_series += series_dt;
      }
    }
    if (snap_due) {
      res.snapshot(s.time, s.p, "", &s.bonds);
      L.next_snap += snap_dt;
    }
    const double now = elapsed();
    if (!opt.quiet && (now - last_progress >= spec.progress_interval || done)) {
      const double frac = std::clamp(c.progress(s), 0.0, 1.0);
      const double sps = (s.step - last_progress_step) / std::max(now - last_progress, 1e-9);
      const double eta = frac > frac0 ? (1 - frac) * now / (frac - frac0) : -1;  // from this session's pace
      char buf[256];
      std::snprintf(buf, sizeof buf, "[%-8s] t = %.5e s  %5.1f %%  step %ld  %.3g steps/s  ETA %s", c.phase().c_str(),
                    s.time, 100 * frac, s.step, sps, hms(eta).c_str());
      log << buf << "\n" << std::flush;
      last_progress = now;
      last_progress_step = s.step;
      res.run_info("wall_time_s", total_wall());
      res.flush();
    }
    // Checkpoints at the end of a step that passed the monitor: a resumed run starts with the next step.
    const double loop_end = elapsed();  // a stopped run's timing leaves out its final checkpoint
    if (checked && (stop_now || (opt.checkpoint_every_s > 0 && now - last_checkpoint >= opt.checkpoint_every_s))) save_checkpoint();
    if (stop_now) {
      outcome.exit_code = signal_now ? 128 + signal_now : kExitStoppedAtStep;
      outcome.wall_seconds = total_wall();
      outcome.diagnosis = signal_now ? "stopped by signal " + std::to_string(signal_now) : "stopped at step " + std::to_string(s.step) + " as asked";
      const std::string phase_line = report_phase_times(s.times, LoopTiming{loop_end - loop_t0, s.step - loop_step0}, res);
      res.summary({{"interrupted", 1}, {"interrupted_at_step", double(s.step)}, {"interrupted_at_time_s", s.time}},
                  {{"resume", "granupress resume " + opt.out_dir}});
      log << phase_line << "  memory: " << memory_line(s, b.kernel->scratch_bytes()) << "; peak resident " << std::setprecision(4)
          << double(peak_resident_bytes()) / 1e6 << " MB\n";
      outcome.columns = res.columns();
      outcome.rows = res.rows();
      log << "\n" << outcome.diagnosis << " at t = " << s.time << " s; checkpoint " << ckpt_path << "\n"
          << "continue with:  granupress resume " << opt.out_dir << "\n";
      return outcome;
    }
  }
  res.snapshot(s.time, s.p, "final", &s.bonds);
  outcome.wall_seconds = total_wall();
  finish_run(spec, b, res, L, opt, outcome, LoopTiming{elapsed() - loop_t0, s.step - loop_step0}, log);
  // Finished: a checkpoint of this run is no longer needed (it can be as large as the state).
  std::error_code ec;
  std::filesystem::remove(ckpt_path, ec);
  return outcome;
}

RunOutcome resume_run(const std::string& dir, RunOptions opt, int threads, SceneTypes types, std::ostream& log) {
  const Checkpoint ck = read_checkpoint(dir + "/checkpoint.h5");
  if (ck.git_commit != kGitCommit)
    log << "note: the checkpoint was written by granupress " << ck.version << " (" << ck.git_commit << "), this is " << kVersion
        << " (" << kGitCommit << ")\n";
  omp_set_num_threads(threads > 0 ? threads : ck.threads);
  if (threads > 0 && threads != ck.threads)
    log << "note: resuming on " << threads << " threads, the run had " << ck.threads
        << ": the results differ from an uninterrupted run by round-off (the order of additions)\n";
  SceneSpec spec = read_scene_text(ck.scene_text, ck.scene_file, types);
  if (opt.max_overlap >= 0) {
    log << "note: monitor overlap limit " << opt.max_overlap << " (--max-overlap) instead of the scene's " << spec.max_overlap_fraction
        << "\n";
    spec.max_overlap_fraction = opt.max_overlap;
  }
  BuiltScene b = build_scene(spec, spec.scene_type->make(spec));
  restore_state(dir + "/checkpoint.h5", b.sys);
  b.controller->load_state(ck.controller);
  b.controller->resumed(b.sys);
  opt.out_dir = dir;
  if (opt.checkpoint_every_s < 0) opt.checkpoint_every_s = ck.checkpoint_every_s;
  return run_scene(spec, b, opt, log, &ck);
}

}  // namespace gp
