#include <numbers>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "Version.hpp"
#include "core/run/AccuracyRules.hpp"
#include "core/io/JsonInclude.hpp"
#include "core/io/JsonReader.hpp"
#include "core/run/SceneSpec.hpp"
#include "core/run/SectionReading.hpp"
#include "models/BondLaws.hpp"
#include "models/ContactLaw.hpp"
#include "models/SwellingBed.hpp"

namespace gp {

namespace {


// Paths in a scene file are relative to the scene file's folder.
std::string relative_to(const std::string& scene_file, const std::string& path) {
  if (path.empty() || path[0] == '/') return path;
  const auto slash = scene_file.find_last_of('/');
  return slash == std::string::npos ? path : scene_file.substr(0, slash + 1) + path;
}


int material_index(const std::vector<Material>& mats, const std::string& name, JsonObject& o, const std::string& key) {
  for (std::size_t i = 0; i < mats.size(); ++i)
    if (mats[i].name == name) return int(i);
  if (!name.empty()) {
    std::vector<std::string> names;
    for (const auto& m : mats) names.push_back(m.name);
    const std::string near = closest_word(name, names);
    o.diag().error(o.path() + "/" + key, "found \"" + name + "\", which is not a material of /materials" +
                                             (near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
  }
  return 0;
}

void read_moisture(JsonObject& root, SceneSpec& s) {
  auto mo = root.object("moisture");
  if (!mo) return;
  MoistureSpec m;
  m.wet_basis = mo->string("basis", {"wet", "dry"}, "wet") == "wet";
  const double top = m.wet_basis ? 99.0 : 1e4;
  m.X = m.to_dry(mo->number("value_percent", 0, top, std::nullopt, false, "%"));
  m.clamp = mo->boolean("allow_clamping", false);
  if (auto pg = mo->object("per_granule")) {
    m.granule_std_percent = pg->number("std_percent", 0, 100, std::nullopt, false, "%");
    m.granule_min_percent = pg->number("min_percent", 0, top, 0.0, false, "%");
    m.granule_max_percent = pg->number("max_percent", m.granule_min_percent, top, top, false, "%");
    m.granule_seed = std::uint64_t(pg->integer("seed", 0, 1L << 62, 1));
    pg->finish();
  }
  mo->finish();
  s.moisture = m;
}

MoistureLaw read_law(JsonObject& o) {
  MoistureLaw law;
  const std::string kind = o.string("law", {"constant", "steps", "linear", "exponential"});
  auto range = [&](double lo, double hi) {
    if (!o.has("range_percent")) return std::pair{lo, hi};
    const auto r = o.numbers("range_percent", 2);
    if (!(r[1] > r[0])) o.diag().error(o.path() + "/range_percent", "found [" + format_number(r[0]) + ", " + format_number(r[1]) + "]; allowed: [lo, hi] with hi > lo");
    return std::pair{r[0], r[1]};
  };
  if (kind == "constant") {
    law.kind = MoistureLaw::Kind::Constant;
    law.value = o.number("value", -kInf, kInf);
    std::tie(law.lo, law.hi) = range(0, 100);
  } else if (kind == "steps") {
    // Table 4 of the porcelain paper: {"upper_bounds_percent": [5, 10], "values": [v1, v2, v3]}.
    law.kind = MoistureLaw::Kind::Steps;
    law.bounds = o.number_array("upper_bounds_percent", 1);
    law.y = o.number_array("values", 2);
    std::tie(law.lo, law.hi) = range(0, 100);
    if (!law.y.empty() && law.y.size() != law.bounds.size() + 1)
      o.diag().error(o.path() + "/values", "found " + std::to_string(law.y.size()) + " values for " + std::to_string(law.bounds.size()) +
                                               " bounds; allowed: one value more than bounds");
    for (std::size_t k = 1; k < law.bounds.size(); ++k)
      if (!(law.bounds[k] > law.bounds[k - 1])) o.diag().error(o.path() + "/upper_bounds_percent", "the bounds must increase");
  } else if (kind == "linear") {
    law.kind = MoistureLaw::Kind::Linear;
    law.x = o.number_array("w_percent", 1);
    law.y = o.number_array("values", 1);
    if (law.x.size() != law.y.size())
      o.diag().error(o.path() + "/values", "found " + std::to_string(law.y.size()) + " values for " + std::to_string(law.x.size()) +
                                               " moistures; allowed: one value per entry of w_percent");
    for (std::size_t k = 1; k < law.x.size(); ++k)
      if (!(law.x[k] > law.x[k - 1])) o.diag().error(o.path() + "/w_percent", "the moistures must increase");
    if (!law.x.empty()) law.lo = law.x.front(), law.hi = law.x.back();
  } else {
    law.kind = MoistureLaw::Kind::Exponential;  // y = a exp(b w), w in %
    law.a = o.number("a", -kInf, kInf);
    law.b = o.number("b", -kInf, kInf);
    std::tie(law.lo, law.hi) = range(0, 100);
  }
  if (law.y.empty() && (law.kind == MoistureLaw::Kind::Steps || law.kind == MoistureLaw::Kind::Linear)) law.y = {0.0};
  if (law.kind == MoistureLaw::Kind::Steps && law.y.size() != law.bounds.size() + 1) law.y.resize(law.bounds.size() + 1, 0.0);
  o.finish();
  return law;
}

// A parameter that is a number, or a moisture law ({"law": ...}) evaluated at the scene's moisture.
double parameter(JsonObject& o, const std::string& key, double lo, double hi, std::optional<double> def, bool lo_open,
                 const std::string& unit, SceneSpec& s, MoistureParameter::Target target, int a, int b = 0) {
  if (!o.is_object(key)) return o.number(key, lo, hi, def, lo_open, unit);
  const std::string path = o.path() + "/" + key;
  auto lo_obj = o.object(key);
  const std::size_t errors_before = o.diag().errors.size();
  const MoistureLaw law = read_law(*lo_obj);
  const double fallback = def.value_or(lo_open ? lo + 1 : lo);
  if (o.diag().errors.size() > errors_before) return fallback;  // the law itself is malformed
  const double vmin = law.min_value(), vmax = law.max_value();
  if (vmin < lo || (lo_open && vmin <= lo) || vmax > hi) {
    o.diag().error(path, "the law's values run from " + format_number(vmin) + " to " + format_number(vmax) + "; allowed: " + (lo_open ? "> " : ">= ") +
                             format_number(lo) + (std::isfinite(hi) ? " and <= " + format_number(hi) : "") + (unit.empty() ? "" : " [" + unit + "]"));
    return fallback;
  }
  if (!s.moisture) {
    o.diag().error(path, "a moisture law needs the scene's moisture: add \"moisture\": {\"value_percent\": ...}");
    return fallback;
  }
  const double w = s.moisture->law_percent(s.moisture->X);
  double v = fallback;
  try {
    v = law(w, s.moisture->clamp);
  } catch (const std::out_of_range& e) {
    o.diag().error(path, std::string(e.what()) + "; allowed: a moisture inside the range, or \"allow_clamping\": true in /moisture");
    return fallback;
  }
  s.moisture_parameters.push_back({target, a, b, law, path});
  s.moisture_record.push_back(path + " = " + format_number(v) + " (w = " + format_number(w) + " %)");
  return v;
}

void read_materials(JsonObject& root, SceneSpec& s) {
  for (JsonObject& m : root.objects("materials", true, 1)) {
    Material mat;
    mat.name = m.string("name");
    mat.density = m.number("density_kg_m3", 0, 1e5, std::nullopt, true, "kg/m^3");
    mat.young = parameter(m, "young_Pa", 0, 1e13, std::nullopt, true, "Pa", s, MoistureParameter::Target::Young, int(s.materials.size()));
    mat.poisson = m.number("poisson", -0.99, 0.4999);
    mat.rigid = m.boolean("rigid", false);
    s.swollen.resize(s.materials.size() + 1);
    if (auto so = m.object("swelling")) {
      const double coefficient = so->number("coefficient", 0, 10, 1.0);
      const double water_density = so->number("water_density_kg_m3", 0, 1e5, 1000.0, true, "kg/m^3");
      const bool halving = so->string("modulus_law", {"linear", "halving"}, "linear") == "halving";
      const double drop = so->number("modulus_drop_per_percent", 0, 1, 0.05);
      so->finish();
      if (!s.moisture) m.diag().error(m.path() + "/swelling", "the swelling model needs the scene's moisture: add \"moisture\": {\"value_percent\": ...}");
      else {
        const double w = s.moisture->law_percent(s.moisture->X);
        try {
          const SwollenGrain g = swell(mat.density, s.moisture->X, w, coefficient, water_density, halving, drop);
          s.moisture_record.push_back(m.path() + "/swelling: radius x " + format_number(g.radius_factor) + ", density " + format_number(mat.density) +
                                      " -> " + format_number(g.density) + " kg/m^3, moduli x " + format_number(g.modulus_factor) + " (w = " + format_number(w) + " %)");
          mat.density = g.density;
          mat.young *= g.modulus_factor;
          s.swollen[s.materials.size()] = g;
        } catch (const std::domain_error& e) {
          m.diag().error(m.path() + "/swelling", e.what());
        }
      }
    }
    m.finish();
    for (const auto& other : s.materials)
      if (other.name == mat.name && !mat.name.empty()) m.diag().error(m.path() + "/name", "material \"" + mat.name + "\" is defined twice");
    s.materials.push_back(mat);
  }
}

void read_interactions(JsonObject& root, SceneSpec& s) {
  const int nm = int(s.materials.size());
  s.interactions.resize(nm);
  const ElasticModelNeeds needs = elastic_model_needs(s.contact_model);
  const bool linear = needs.spring_constants;
  for (JsonObject& o : root.objects("interactions", true, 1)) {
    const auto names = o.strings("materials", 2);
    const int a = material_index(s.materials, names[0], o, "materials/0");
    const int b = material_index(s.materials, names[1], o, "materials/1");
    Interaction ia;
    ia.restitution = parameter(o, "restitution", 0, 1, std::nullopt, true, "", s, MoistureParameter::Target::Restitution, a, b);
    ia.sliding_friction = parameter(o, "sliding_friction", 0, 100, 0.5, false, "", s, MoistureParameter::Target::SlidingFriction, a, b);
    ia.rolling_friction = parameter(o, "rolling_friction", 0, 100, 0.0, false, "", s, MoistureParameter::Target::RollingFriction, a, b);
    // The elastic-plastic law's limiting contact pressure (models/ThorntonPlastic.hpp); 0 or absent: elastic.
    if (needs.yield_pressure)
      ia.yield_pressure = parameter(o, "yield_pressure_Pa", 0, kInf, 0.0, false, "Pa", s, MoistureParameter::Target::YieldPressure, a, b);
    if (linear) {
      ia.kn = o.number("kn_N_m", 0, kInf, std::nullopt, true, "N/m");
      ia.ks = o.number("ks_N_m", 0, kInf, ia.kn * 0.8, false, "N/m");
      // Swollen grains are softer: their springs in series, each scaled by its grain's factor.
      const double fa = s.modulus_factor(a), fb = s.modulus_factor(b);
      if (fa != 1.0 || fb != 1.0) {
        const double k = 2 / (1 / fa + 1 / fb);
        ia.kn *= k;
        ia.ks *= k;
        s.moisture_record.push_back(o.path() + ": kn, ks x " + format_number(k) + " (swelling)");
      }
    }
    o.finish();
    if (nm > 0 && s.interactions.has(a, b) && !names[0].empty())
      o.diag().error(o.path(), "the interaction " + names[0] + "-" + names[1] + " is defined twice");
    if (nm > 0) s.interactions.set(a, b, ia);
  }
}

SizeDistribution read_size(JsonObject& o) {
  SizeDistribution d;
  const std::string kind = o.string("distribution", {"constant", "uniform", "normal", "lognormal"});
  if (kind == "constant") {
    d.kind = SizeDistribution::Kind::Constant;
    d.a = o.number("value_m", 0, 1, std::nullopt, true, "m");
  } else if (kind == "uniform") {
    d.kind = SizeDistribution::Kind::Uniform;
    d.a = o.number("min_m", 0, 1, std::nullopt, true, "m");
    d.b = o.number("max_m", d.a, 1, std::nullopt, false, "m");
  } else if (kind == "normal") {
    d.kind = SizeDistribution::Kind::Normal;
    d.a = o.number("mean_m", 0, 1, std::nullopt, true, "m");
    d.b = o.number("std_m", 0, d.a, std::nullopt, false, "m");
    d.min = o.number("min_m", 0, d.a, std::max(d.a - 3 * d.b, 0.1 * d.a), true, "m");
    d.max = o.number("max_m", d.a, 1, d.a + 3 * d.b, false, "m");
  } else if (kind == "lognormal") {
    d.kind = SizeDistribution::Kind::LogNormal;
    d.a = o.number("median_m", 0, 1, std::nullopt, true, "m");
    d.b = o.number("sigma_ln", 0, 3, std::nullopt);
    d.min = o.number("min_m", 0, d.a, d.a * std::exp(-3 * d.b), true, "m");
    d.max = o.number("max_m", d.a, 1, d.a * std::exp(3 * d.b), false, "m");
  }
  o.finish();
  return d;
}

GranuleSpec read_granule_spec(JsonObject& go, const SceneSpec& s) {
  GranuleSpec spec;
  spec.diameter = go.number("diameter_m", 0, 1, std::nullopt, true, "m");
  spec.porosity = go.number("porosity", 0.2, 0.95, 0.4);
  if (go.has("represented_porosity")) spec.represented_porosity = go.number("represented_porosity", 0.0, 0.95, std::nullopt, true);
  spec.target_count = go.integer("target_count", 0, 5000000, 0);
  spec.d_min = go.number("d_min_m", 0, spec.diameter, 0.0, false, "m");
  spec.d_max = go.number("d_max_m", 0, spec.diameter, 0.0, false, "m");
  if (spec.target_count == 0 && spec.d_min == 0)
    go.diag().error(go.path(), "give \"target_count\" or \"d_min_m\" (the coarse-graining: the real sizes would put millions of particles in a granule)");
  spec.seed = std::uint64_t(go.integer("seed", 0, 1L << 62, 1));
  spec.quantile_basis = go.string("size_basis", {"volume", "number"}, "volume") == "number" ? SizeBasis::Number : SizeBasis::Volume;
  spec.overlap_tolerance = go.number("overlap_tolerance", 0, 0.5, 0.01, true);
  for (JsonObject& c : go.objects("components", true, 1)) {
    GranuleComponent gc;
    gc.material = material_index(s.materials, c.string("material"), c, "material");
    if (!s.materials.empty()) gc.density = s.materials[gc.material].density;
    gc.mass_fraction = c.number("mass_fraction", 0, 1e6, std::nullopt, true);
    gc.d10 = c.number("d10_m", 0, 1, std::nullopt, true, "m");
    // Each size above the one before, when that one was given (a missing one is reported alone).
    gc.d50 = c.number("d50_m", c.has("d10_m") ? gc.d10 : 0.0, 1, std::nullopt, true, "m");
    gc.d90 = c.number("d90_m", c.has("d50_m") ? gc.d50 : 0.0, 1, std::nullopt, true, "m");
    c.finish();
    spec.components.push_back(gc);
  }
  go.finish();
  return spec;
}

// Generated granule types of the scene (single granule or bed).
std::vector<const GranuleSpec*> generated_granules(const SceneSpec& s) {
  std::vector<const GranuleSpec*> out;
  if (s.granule && s.granule->generate) out.push_back(&*s.granule->generate);
  if (s.granule_bed)
    for (const auto& t : s.granule_bed->types)
      if (t.generate) out.push_back(&*t.generate);
  return out;
}

void read_particles(JsonObject& root, SceneSpec& s) {
  auto po = root.object("particles", true);
  if (!po) return;
  if (po->has("granule") || po->has("template")) {
    GranuleSource g;
    g.center = po->vec3("center_m", Vec3{});
    if (po->has("template")) g.template_file = relative_to(s.file, po->string("template"));
    if (auto go = po->object("granule")) g.generate = read_granule_spec(*go, s);
    if (g.generate.has_value() == !g.template_file.empty())
      po->diag().error(po->path(), "give exactly one of \"granule\" (generate one) and \"template\" (a granule.h5)");
    po->finish();
    s.granule = g;
    return;
  }
  if (auto bo = po->object("granule_bed")) {
    GranuleBedSpec bed;
    for (JsonObject& t : bo->objects("types", true, 1)) {
      GranuleSource g;
      if (t.has("template")) g.template_file = relative_to(s.file, t.string("template"));
      if (auto go = t.object("granule")) g.generate = read_granule_spec(*go, s);
      if (g.generate.has_value() == !g.template_file.empty())
        t.diag().error(t.path(), "give exactly one of \"granule\" (generate one) and \"template\" (a granule.h5)");
      bed.counts.push_back(int(t.integer("count", 1, 1000000)));
      t.finish();
      bed.types.push_back(g);
    }
    bed.die = bo->string("die_wall", {}, "");
    bed.floor = bo->string("floor_wall", {}, "");
    bed.random_orientation = bo->string("orientation", {"random", "as_generated"}, "random") == "random";
    bed.candidates = int(bo->integer("candidates", 1, 10000, 24));
    bed.clearance = bo->number("clearance_fraction", 0, 1, 0.01);
    bed.seed = std::uint64_t(bo->integer("seed", 0, 1L << 62, 1));
    // How the die is filled: "drop" (each granule dropped straight down where it rests lowest of
    // `candidates` tries) or "pour" (that stack then poured to rest under gravity, as spheres).
    if (auto fo = bo->object("fill")) {
      if (fo->string("method", {"drop", "pour"}, "drop") == "pour") {
        PourSpec ps;
        ps.friction = fo->number("friction", 0, 10, ps.friction);
        ps.restitution = fo->number("restitution", 0.01, 1, ps.restitution);
        ps.rest_speed = fo->number("rest_speed_m_s", 1e-9, 10, ps.rest_speed);
        ps.max_time = fo->number("max_time_s", 1e-6, 1e3, ps.max_time);
        bed.pour = ps;
      }
      fo->finish();
    }
    bed.fill_mass = bo->number("fill_mass_kg", 1e-12, 1e6, 0.0);
    bo->finish();
    po->finish();
    s.granule_bed = bed;
    return;
  }
  if (po->has("list")) {
    // Each particle by hand: position, radius, material, and optionally its initial velocity and
    // spin and whether it is held in place (Particles::fix: it still receives forces).
    for (JsonObject& q : po->objects("list", true, 1)) {
      SceneSpec::ListedParticle lp;
      lp.x = q.vec3("position_m");
      lp.radius = q.number("radius_m", 0, 1, std::nullopt, true, "m");
      lp.material = material_index(s.materials, q.string("material"), q, "material");
      lp.v = q.vec3("velocity_m_s", Vec3{});
      lp.w = q.vec3("angular_velocity_rad_s", Vec3{});
      lp.fixed = q.boolean("fixed", false);
      q.finish();
      s.listed_particles.push_back(lp);
    }
    po->finish();
    return;
  }
  if (po->has("file")) {
    s.particle_file = relative_to(s.file, po->string("file"));
    // Optional when the file has a material column (then it is the material of rows that name none).
    s.particle_file_material = po->has("material") ? material_index(s.materials, po->string("material"), *po, "material") : -1;
    po->finish();
    return;
  }
  po->string("generator", {"random_insertion"});
  InsertionSpec ins;
  ins.count = po->integer("count", 1, 50000000);
  ins.material = material_index(s.materials, po->string("material"), *po, "material");
  if (!s.materials.empty()) ins.density = s.materials[ins.material].density;
  ins.seed = std::uint64_t(po->integer("seed", 0, 1L << 62, 1));
  int clump = -1;
  if (auto co = po->object("clump")) {
    // Rigid multi-sphere grains: a preset, or the spheres as x, y, z, r quadruples [m].
    std::vector<std::array<double, 4>> spheres;
    std::string name = "custom";
    if (co->has("preset") == co->has("spheres_m")) {
      co->diag().error(co->path(), "give exactly one of \"preset\" (\"wheat_4\", \"wheat_8\") and \"spheres_m\"");
    } else if (co->has("preset")) {
      name = co->string("preset", {"wheat_4", "wheat_8"});
      clump_preset(name, spheres);
    } else {
      const std::vector<double> v = co->number_array("spheres_m", 4);
      if (v.size() % 4 != 0) co->diag().error(co->path() + "/spheres_m", "x, y, z, r for each sphere: a multiple of 4 numbers");
      for (std::size_t k = 0; k + 3 < v.size(); k += 4) {
        if (!(v[k + 3] > 0)) co->diag().error(co->path() + "/spheres_m", "sphere " + std::to_string(k / 4) + ": radius must be > 0");
        spheres.push_back({v[k], v[k + 1], v[k + 2], v[k + 3]});
      }
    }
    co->finish();
    bool ok = !spheres.empty();
    for (const auto& q : spheres) ok = ok && q[3] > 0;
    if (ok) {
      try {
        s.clump_shapes.push_back(make_clump_shape(spheres, name, 160, s.plane_strain));
      } catch (const std::invalid_argument& e) {  // plane strain: the spheres off one x-z plane
        co->diag().error(co->path() + (name == "custom" ? "/spheres_m" : "/preset"),
                         e.what() + std::string(name == "custom" ? "" : ": give \"spheres_m\" with y = 0"));
        ok = false;
      }
    }
    if (ok) {
      clump = int(s.clump_shapes.size()) - 1;
      ins.clumps = true;
      ins.size.kind = SizeDistribution::Kind::Constant;  // each clump in its bounding sphere
      ins.size.a = ins.size.min = ins.size.max = s.clump_shapes.back().bounding_radius;
    }
    if (po->has("radius_m")) po->diag().error(po->path() + "/radius_m", "clumps have the size of their spheres: remove radius_m");
  } else if (auto so = po->object("radius_m", true)) {
    ins.size = read_size(*so);
  }
  if (clump >= 0 && s.radius_factor(ins.material) != 1.0)
    po->diag().error(po->path() + "/clump", "swelling grains are spheres: the swelling model does not grow clumps");
  if (const double f = s.radius_factor(ins.material); f != 1.0 && clump < 0) {
    // Swollen grains: every size of the (dry) distribution grows by the same factor.
    ins.size.a *= f;
    if (ins.size.kind != SizeDistribution::Kind::LogNormal) ins.size.b *= f;
    ins.size.min *= f;
    ins.size.max *= f;
  }
  if (auto ro = po->object("region", true)) {
    const std::string kind = ro->string("type", {"box", "cylinder"});
    if (kind == "box") {
      ins.region.kind = InsertionRegion::Kind::Box;
      ins.region.lo = ro->vec3("min_m");
      ins.region.hi = ro->vec3("max_m");
      for (int d = 0; d < 3; ++d)
        if (ins.region.hi[d] <= ins.region.lo[d])
          ro->diag().error(ro->path() + "/max_m", "each component must exceed the one of min_m");
    } else if (kind == "cylinder") {
      ins.region.kind = InsertionRegion::Kind::Cylinder;
      const auto c = ro->numbers("center_xy_m", 2);
      ins.region.cx = c[0];
      ins.region.cy = c[1];
      ins.region.radius = ro->number("radius_m", 0, kInf, std::nullopt, true, "m");
      ins.region.zmin = ro->number("z_min_m", -kInf, kInf, std::nullopt, false, "m");
      ins.region.zmax = ro->number("z_max_m", ins.region.zmin, kInf, std::nullopt, true, "m");
    }
    ro->finish();
  }
  po->finish();
  s.insertions.push_back(ins);
  s.insertion_clump.push_back(clump);
}

MotionStage read_stage(JsonObject& o) {
  MotionStage st;
  st.label = o.string("label", {}, "");
  const int kinds = int(o.has("move_m_s")) + int(o.has("hold_s")) + int(o.has("move_back_m_s"));
  if (kinds != 1) {
    o.diag().error(o.path(), "a motion stage needs exactly one of \"move_m_s\", \"hold_s\", \"move_back_m_s\"");
    return st;
  }
  if (o.has("hold_s")) {
    st.kind = MotionStage::Kind::Hold;
    st.until = MotionStage::Until::Time;
    st.value = o.number("hold_s", 0, kInf, std::nullopt, false, "s");
  } else if (o.has("move_back_m_s")) {
    st.kind = MotionStage::Kind::MoveBack;
    st.speed = o.number("move_back_m_s", 0, 1e3, std::nullopt, true, "m/s");
  } else {
    st.kind = MotionStage::Kind::Move;
    st.velocity = o.vec3("move_m_s");
    if (auto u = o.object("until", true)) {
      const int n = int(u->has("time_s")) + int(u->has("force_N")) + int(u->has("travel_m")) + int(u->has("x_m")) +
                    int(u->has("y_m")) + int(u->has("z_m"));
      if (n != 1) u->diag().error(u->path(), "needs exactly one of \"time_s\", \"force_N\", \"travel_m\", \"x_m\", \"y_m\", \"z_m\"");
      if (u->has("time_s")) { st.until = MotionStage::Until::Time; st.value = u->number("time_s", 0, kInf, std::nullopt, true, "s"); }
      if (u->has("force_N")) { st.until = MotionStage::Until::Force; st.value = u->number("force_N", 0, kInf, std::nullopt, true, "N"); }
      if (u->has("travel_m")) { st.until = MotionStage::Until::Travel; st.value = u->number("travel_m", 0, kInf, std::nullopt, true, "m"); }
      const char* axes[3] = {"x_m", "y_m", "z_m"};
      for (int a = 0; a < 3; ++a)
        if (u->has(axes[a])) {
          st.until = MotionStage::Until::Coordinate;
          st.axis = a;
          st.value = u->number(axes[a], -kInf, kInf, std::nullopt, false, "m");
          if (st.velocity[a] == 0) u->diag().error(u->path() + "/" + axes[a], "the stage does not move along this axis, so the coordinate is never reached");
        }
      u->finish();
    }
  }
  o.finish();
  return st;
}

// A Jenike shear cell (Sarnavi et al. 2013, Fig. 1; ASTM D6128) standing on the plane z = base_z, axis vertical:
//   NAME/base        the cell's floor (plane, normal +z)
//   NAME/lower_ring  cylinder from the base up to the shear plane z = base_z + lower_height
//   NAME/lower_rim   the lower ring's top face (annulus at the shear plane, normal +z)
//   NAME/upper_ring  cylinder from the shear plane up to the cell top plus the filling ring
//   NAME/upper_rim   the upper ring's bottom face (annulus at the shear plane, normal -z)
//   NAME/lid         disc, normal -z, parked at the top of the filling ring
// The rings are open outside and the rims keep grains from crossing the shear plane outside the
// ring they are in once the rings are offset; each ring's edge at the shear plane is a corner the
// grains of the other ring meet (Wall::partner).
void add_ring_cell(JsonObject& o, const Wall& proto, const Vec3& c, SceneSpec& s) {
  const double d = o.number("diameter_m", 0, kInf, std::nullopt, true, "m");
  const double h1 = o.number("lower_height_m", 0, kInf, std::nullopt, true, "m");
  const double h2 = o.number("upper_height_m", 0, kInf, std::nullopt, true, "m");
  const double hf = o.number("filling_height_m", 0, kInf, h2, false, "m");
  const double rim = o.number("rim_width_m", 0, kInf, 0.15 * d, true, "m");
  const double clearance = o.number("lid_clearance_m", 0, 0.5 * d, 0.0, false, "m");
  o.finish();
  s.shear_cells.push_back({proto.name, false, d, 0.25 * std::numbers::pi * d * d});
  const double r = 0.5 * d, z1 = c.z + h1;
  auto part = [&](const char* name, Wall::Type type, Vec3 point, Vec3 normal) {
    Wall w = proto;
    w.name = proto.name + "/" + name;
    w.type = type;
    w.point = point;
    w.normal = normal;
    w.radius = r;
    return w;
  };
  Wall base = part("base", Wall::Type::Plane, c, {0, 0, 1});
  Wall lower = part("lower_ring", Wall::Type::Cylinder, c, {0, 0, 1});
  lower.axial_min = -0.5 * rim;  // below the base: harmless, and no gap at the floor's corner
  lower.axial_max = h1;
  lower.open_outside = true;
  Wall lower_rim = part("lower_rim", Wall::Type::Disc, {c.x, c.y, z1}, {0, 0, 1});
  lower_rim.inner_radius = r;
  lower_rim.radius = r + rim;
  Wall upper = part("upper_ring", Wall::Type::Cylinder, c, {0, 0, 1});
  upper.axial_min = h1;
  upper.axial_max = h1 + h2 + hf;
  upper.open_outside = true;
  Wall upper_rim = part("upper_rim", Wall::Type::Disc, {c.x, c.y, z1}, {0, 0, -1});
  upper_rim.inner_radius = r;
  upper_rim.radius = r + rim;
  Wall lid = part("lid", Wall::Type::Disc, {c.x, c.y, z1 + h2 + hf}, {0, 0, -1});
  lid.radius = r - clearance;
  const int first = int(s.walls.size());
  lower.partner = first + 3;  // the upper ring
  upper.partner = first + 1;  // the lower ring
  for (const Wall& w : {base, lower, lower_rim, upper, upper_rim, lid}) s.walls.push_back(w);
  update_wall_partners(s.walls);
}

// A box shear cell: the 2D Jenike chamber of Przywara et al. 2024 (Fig. 1a, PFC2D: 60 x 30 mm, two halves of
// 15 mm) in plane strain, or a square-section box in 3D (a Casagrande shear box), shearing along x:
//   NAME/base                      the floor (plane, normal +z)
//   NAME/lower_ring/{left,right}   the lower box's side plates, base to shear plane
//   NAME/upper_ring/{left,right}   the upper box's, shear plane to the top of the filling frame
//   NAME/lower_rim/{left,right}    strips at the shear plane outside the lower box (normal +z)
//   NAME/upper_rim/{left,right}    the same outside the upper box (normal -z)
//   NAME/lid                       a plate, normal -z, parked at the top of the filling frame
// and in 3D also /front and /back plates (normal along y) of both boxes and rims on all four sides.
// A plate's edge at the shear plane is a corner for the grains of the other box only where it lies
// inside that box (Wall::partner); the rims have no edges of their own.
void add_box_cell(JsonObject& o, const Wall& proto, const Vec3& c, SceneSpec& s) {
  const double L = o.number("length_m", 0, kInf, std::nullopt, true, "m");
  const double D = o.number("depth_m", 0, kInf, std::nullopt, true, "m");
  const double h1 = o.number("lower_height_m", 0, kInf, std::nullopt, true, "m");
  const double h2 = o.number("upper_height_m", 0, kInf, std::nullopt, true, "m");
  const double hf = o.number("filling_height_m", 0, kInf, h2, false, "m");
  const double rim = o.number("rim_width_m", 0, kInf, 0.15 * L, true, "m");
  const double clearance = o.number("lid_clearance_m", 0, 0.5 * std::min(L, D), 0.0, false, "m");
  o.finish();
  s.shear_cells.push_back({proto.name, true, L, L * D});
  const bool planar = s.plane_strain;  // the grains stay on y = base_center y: no front and back
  const double z1 = c.z + h1, top = z1 + h2 + hf;
  const Vec3 ex{1, 0, 0}, ey{0, 1, 0}, ez{0, 0, 1};
  auto plate = [&](const std::string& name, Vec3 point, Vec3 normal, Vec3 edge, double half_length, double half_width) {
    Wall w = proto;
    w.name = proto.name + "/" + name;
    w.type = Wall::Type::Rectangle;
    w.point = point;
    w.normal = normal;
    w.edge_axis = edge;
    w.side_axis = cross(normal, edge);
    w.radius = half_length;
    w.half_width = half_width;
    return w;
  };
  const int first = int(s.walls.size());
  Wall base = proto;
  base.name = proto.name + "/base";
  base.type = Wall::Type::Plane;
  base.point = c;
  base.normal = ez;
  s.walls.push_back(base);
  // Side plates of one box between heights z_lo and z_hi; `partner_first` is where the other box's
  // plates are (same order), -1 while they are not built yet.
  auto sides = [&](const std::string& box, double z_lo, double z_hi) {
    const double zm = 0.5 * (z_lo + z_hi), hl = 0.5 * (z_hi - z_lo);
    std::vector<Wall> v = {plate(box + "/left", {c.x - 0.5 * L, c.y, zm}, ex, ez, hl, 0.5 * D),
                           plate(box + "/right", {c.x + 0.5 * L, c.y, zm}, -ex, ez, hl, 0.5 * D)};
    if (!planar) {
      v.push_back(plate(box + "/front", {c.x, c.y - 0.5 * D, zm}, ey, ez, hl, 0.5 * L));
      v.push_back(plate(box + "/back", {c.x, c.y + 0.5 * D, zm}, -ey, ez, hl, 0.5 * L));
    }
    return v;
  };
  // Strips at the shear plane round a box, facing `normal` (+z: the lower rim, -z: the upper).
  auto rims = [&](const std::string& name, Vec3 normal) {
    const double wy = planar ? 0.5 * D : 0.5 * D + rim;
    std::vector<Wall> v = {plate(name + "/left", {c.x - 0.5 * L - 0.5 * rim, c.y, z1}, normal, ex, 0.5 * rim, wy),
                           plate(name + "/right", {c.x + 0.5 * L + 0.5 * rim, c.y, z1}, normal, ex, 0.5 * rim, wy)};
    if (!planar) {
      v.push_back(plate(name + "/front", {c.x, c.y - 0.5 * D - 0.5 * rim, z1}, normal, ex, 0.5 * L, 0.5 * rim));
      v.push_back(plate(name + "/back", {c.x, c.y + 0.5 * D + 0.5 * rim, z1}, normal, ex, 0.5 * L, 0.5 * rim));
    }
    for (Wall& w : v) w.face_only = true;
    return v;
  };
  std::vector<Wall> lower = sides("lower_ring", c.z - 0.5 * rim, z1), upper = sides("upper_ring", z1, top);
  const int lower_first = first + 1, upper_first = lower_first + int(lower.size());
  for (std::size_t k = 0; k < lower.size(); ++k) {
    lower[k].partner = upper_first + int(k);
    upper[k].partner = lower_first + int(k);
  }
  for (auto* group : {&lower, &upper}) s.walls.insert(s.walls.end(), group->begin(), group->end());
  for (const Wall& w : rims("lower_rim", ez)) s.walls.push_back(w);
  for (const Wall& w : rims("upper_rim", -ez)) s.walls.push_back(w);
  s.walls.push_back(plate("lid", {c.x, c.y, top}, -ez, ex, 0.5 * L - clearance, planar ? 0.5 * D : 0.5 * D - clearance));
  update_wall_partners(s.walls);
}

void add_shear_cell(JsonObject& o, const Wall& proto, const std::vector<MotionStage>& stages, SceneSpec& s) {
  if (!stages.empty()) o.diag().error(o.path() + "/motion", "a shear cell is moved by the direct_shear scene: remove \"motion\"");
  const Vec3 c = o.vec3("base_center_m", Vec3{0, 0, 0});
  const std::string shape = o.string("shape", {"ring", "box"}, "ring");
  if (shape == "box") add_box_cell(o, proto, c, s);
  else add_ring_cell(o, proto, c, s);
}

void read_walls(JsonObject& root, SceneSpec& s) {
  for (JsonObject& o : root.objects("walls", false)) {
    Wall w;
    w.name = o.string("name");
    const std::string type = o.string("type", {"plane", "disc", "rectangle", "cylinder", "box", "shear_cell"});
    w.material = material_index(s.materials, o.string("material"), o, "material");
    std::vector<MotionStage> stages;
    for (JsonObject& m : o.objects("motion", false)) stages.push_back(read_stage(m));
    if (type == "box") {
      const Vec3 lo = o.vec3("min_m"), hi = o.vec3("max_m");
      o.finish();
      // Inside of an axis-aligned box = six planes facing inwards.
      const char* side[6] = {"x-", "x+", "y-", "y+", "z-", "z+"};
      for (int k = 0; k < 6; ++k) {
        Wall p = w;
        p.type = Wall::Type::Plane;
        p.name = w.name + "/" + side[k];
        const int ax = k / 2;
        p.point = (k % 2 == 0) ? lo : hi;
        p.normal = {};
        p.normal[ax] = (k % 2 == 0) ? 1.0 : -1.0;
        p.motion.stages = stages;
        s.walls.push_back(p);
      }
      continue;
    }
    if (type == "shear_cell") {
      add_shear_cell(o, w, stages, s);
      continue;
    }
    w.point = o.vec3("point_m");
    if (type == "plane" || type == "disc") {
      w.type = type == "plane" ? Wall::Type::Plane : Wall::Type::Disc;
      w.normal = o.vec3("normal", std::nullopt, true);
      if (type == "disc") {
        w.radius = o.number("radius_m", 0, kInf, std::nullopt, true, "m");
        // An annulus (a silo's flat bottom round its orifice): the inner edge is touched as well.
        w.inner_radius = o.number("inner_radius_m", 0, w.radius, 0.0, false, "m");
        w.inner_edge = w.inner_radius > 0;
      }
    } else if (type == "rectangle") {
      w.type = Wall::Type::Rectangle;
      w.normal = o.vec3("normal", std::nullopt, true);
      const Vec3 e = o.vec3("edge_axis", std::nullopt, true);
      w.edge_axis = e - w.normal * dot(e, w.normal);
      if (norm(w.edge_axis) < 1e-6) o.diag().error(o.path() + "/edge_axis", "must not be parallel to the normal");
      else w.edge_axis = w.edge_axis / norm(w.edge_axis);
      w.side_axis = cross(w.normal, w.edge_axis);
      w.radius = o.number("half_length_m", 0, kInf, std::nullopt, true, "m");
      w.half_width = o.number("half_width_m", 0, kInf, std::nullopt, true, "m");
    } else {
      w.type = Wall::Type::Cylinder;
      w.normal = o.vec3("axis", std::nullopt, true);
      w.radius = o.number("radius_m", 0, kInf, std::nullopt, true, "m");
      w.axial_min = o.number("axial_min_m", -kInf, kInf, -kInf, false, "m");
      w.axial_max = o.number("axial_max_m", w.axial_min, kInf, kInf, false, "m");
    }
    w.motion.stages = stages;
    o.finish();
    for (const auto& other : s.walls)
      if (other.name == w.name) o.diag().error(o.path() + "/name", "wall \"" + w.name + "\" is defined twice");
    s.walls.push_back(w);
  }
  for (Wall& w : s.walls) { w.initial_point = w.point; w.motion.stage_start = w.point; }
}

void read_bonds(JsonObject& root, SceneSpec& s) {
  for (JsonObject& o : root.objects("bond_materials", false)) {
    BondMaterial m;
    m.name = o.string("name");
    const int bm = int(s.bond_materials.size());
    m.young = parameter(o, "young_Pa", 0, 1e13, std::nullopt, true, "Pa", s, MoistureParameter::Target::BondYoung, bm);
    m.poisson = o.number("poisson", -0.99, 0.4999);
    const double never = BondMaterial::kNever;
    m.normal_strength = o.number("normal_strength_Pa", 0, kInf, never, true, "Pa");
    m.shear_strength = o.number("shear_strength_Pa", 0, kInf, never, true, "Pa");
    m.yield_strength = parameter(o, "yield_strength_Pa", 0, kInf, never, true, "Pa", s, MoistureParameter::Target::BondYield, bm);
    m.compression_yield_ratio = o.number("compression_yield_ratio", 0, 1e6, 1.0, true);
    m.tangential_yield = parameter(o, "tangential_yield_Pa", 0, kInf, never, true, "Pa", s, MoistureParameter::Target::BondTangentialYield, bm);
    m.bending_yield = parameter(o, "bending_yield_Pa", 0, kInf, never, true, "Pa", s, MoistureParameter::Target::BondBendingYield, bm);
    m.torsion_yield = parameter(o, "torsion_yield_Pa", 0, kInf, never, true, "Pa", s, MoistureParameter::Target::BondTorsionYield, bm);
    m.fracture_strain_tension = parameter(o, "fracture_strain_tension", 0, kInf, never, true, "", s, MoistureParameter::Target::BondFractureTension, bm);
    m.fracture_strain_compression = o.number("fracture_strain_compression", 0, kInf, never, true);
    o.finish();
    s.bond_materials.push_back(m);
  }
  auto b = root.object("bonds");
  if (!b) return;
  s.bond_model = b->string("model", bond_law_names());
  s.contact_between_bonded = b->boolean("contact_between_bonded", true);
  if (b->has("generate")) {
    if (auto go = b->object("generate")) {
      BondSpec bs;
      bs.gap_unit = BondSpec::GapUnit::FractionOfSmallerDiameter;
      bs.max_gap = go->number("max_gap_fraction", -1, 10, 0.8);
      bs.min_gap = go->number("min_gap_fraction", -1e300, bs.max_gap, -1e300);
      bs.diameter_fraction = go->number("diameter_fraction", 0, 1, 1.0, true);
      bs.require_connected = go->boolean("require_connected", false);
      go->finish();
      s.bond_generate = bs;
    }
    if (generated_granules(s).empty())
      b->diag().error(b->path() + "/generate", "bonds are generated only for generated granules (/particles/granule or a /particles/granule_bed type with \"granule\")");
  } else if (!(s.granule && !s.granule->template_file.empty()) && !s.granule_bed) {
    s.bond_file = relative_to(s.file, b->string("file"));
  }
  const std::string mat = b->string("material");
  bool found = false;
  for (std::size_t k = 0; k < s.bond_materials.size(); ++k)
    if (s.bond_materials[k].name == mat) { s.bond_file_material = int(k); found = true; }
  if (!found && !mat.empty()) b->diag().error(b->path() + "/material", "found \"" + mat + "\", which is not in /bond_materials");
  if (!s.bond_file.empty() && s.particle_file.empty())
    b->diag().error(b->path(), "bonds from a file need particles from a file (/particles/file)");
  b->finish();
}







// "accuracy": the cheapest measured setting within the budget sets the knobs the scene leaves out;
// a knob the scene sets itself wins (the pick is then made among the settings that have it).
void read_accuracy(JsonObject& a, SceneSpec& s, const AccuracyFixed& fixed, bool explicit_dt_s, bool explicit_skin_m) {
  Diagnostics& d = a.diag();
  AccuracyBudget b;
  // Both keys are read even when absent, so that a misspelt one gets its "did you mean".
  constexpr double kAbsent = 2;  // outside the allowed range: never a budget
  const double stress = a.number("stress_rel_error", 0, 1, kAbsent, true);
  const double density = a.number("density_rel_error", 0, 1, kAbsent, true);
  if (stress != kAbsent) b.stress_rel_error = stress;
  if (density != kAbsent) b.density_rel_error = density;
  const std::string rules_file = a.has("rules_file") ? relative_to(s.file, a.string("rules_file"))
                                                     : std::string(kSourceDir) + "/data/accuracy_rules.json";
  a.finish();
  if (!a.has("stress_rel_error") && !a.has("density_rel_error"))
    d.error(a.path(), "give \"stress_rel_error\" and/or \"density_rel_error\"; allowed: relative errors, numbers > 0 and <= 1");
  const double loading_speed = s.section ? s.section->accuracy_loading_speed() : 0.0;
  if (!(loading_speed > 0))
    d.error(a.path(), "the accuracy rules were measured on die pressing; allowed only with \"scene\": \"die_pressing\"");
  if (!d.errors.empty()) return;
  AccuracyRules rules;
  try {
    rules = read_accuracy_rules(rules_file);
  } catch (const SceneError& e) {
    std::string why = e.what();
    if (!why.empty() && why.back() == '\n') why.pop_back();
    return d.error(a.path() + "/rules_file", "the rules file cannot be used: " + why);
  }
  SceneSpec::AccuracyChoice c;
  try {
    c.pick = pick_accuracy_setting(rules, b, loading_speed, fixed);
  } catch (const AccuracyError& e) {
    return d.error(a.path() + (e.field.empty() ? "" : "/" + e.field), e.what());
  }
  c.budget = b;
  c.rules_file = rules_file;
  c.measured_on = rules.measured_on;
  c.reference_wall_s = rules.reference_wall_s;
  c.reference_steps = rules.reference_steps;
  c.window_lo = rules.window_lo;
  c.window_hi = rules.window_hi;
  c.also_lo = rules.also_lo;
  c.also_hi = rules.also_hi;
  const AccuracySetting& p = c.pick.setting;
  auto knob = [&](const char* name, bool is_explicit, double scene_value, double picked, double& target) {
    if (is_explicit) return c.explicit_.push_back(std::string(name) + " = " + format_number(scene_value));
    target = picked;
    c.applied.push_back(std::string(name) + " = " + format_number(picked));
  };
  knob("/mass_scaling/factor", bool(fixed.mass_scaling_factor), s.mass_scale, p.mass_scaling_factor, s.mass_scale);
  if (explicit_dt_s) c.explicit_.push_back("/time_step/dt_s = " + format_number(s.dt) + " (not a fraction of the limit: not in the table)");
  else knob("/time_step/fraction_of_critical", bool(fixed.fraction_of_critical), s.dt_fraction, p.fraction_of_critical, s.dt_fraction);
  if (explicit_skin_m) c.explicit_.push_back("/neighbor/skin_m = " + format_number(s.skin) + " (absolute: not in the table)");
  else knob("/neighbor/skin_fraction_of_diameter", bool(fixed.skin_fraction_of_diameter), s.skin_fraction,
            p.skin_fraction_of_diameter, s.skin_fraction);
  s.accuracy = std::move(c);
}

}  // namespace

SceneSpec read_scene_text(const std::string& text, const std::string& name, SceneTypes types) {
  Diagnostics d;
  d.file = name;
  json j = parse_json_text(text, d);
  // Shared tables included by reference ({"$include": "FILE#/pointer"}, relative to the scene file):
  // replaced before anything is read; the text kept for the results and checkpoints is then the
  // resolved scene, so that they need no other file.
  const std::vector<IncludeRecord> included = resolve_includes(j, name, d);
  d.throw_if_any();
  SceneSpec s;
  s.file = name;
  s.text = text;
  if (!included.empty()) {
    record_includes(j, included);
    s.text = j.dump(1);
  }
  JsonObject root(&j, "", &d);
  d.throw_if_any();
  if (types.empty()) throw std::logic_error("read_scene_text: no scene types given (pass scene_types(), scenes/SceneTypes.hpp)");
  std::vector<std::string> type_names;
  for (const SceneType& t : types) type_names.push_back(t.name);
  s.type = root.string("scene", type_names);
  s.description = root.string("description", {}, "");
  read_moisture(root, s);
  read_materials(root, s);
  if (auto cl = root.object("contact_law")) {
    s.contact_model = cl->string("model", elastic_model_names(), HertzMindlin::kName);
    s.rolling_model = cl->string("rolling", rolling_model_names(), NoRolling::kName);
    s.contact_options.clip_attractive = cl->boolean("clip_attractive_normal_force", false);
    // "total" (the default) caps the whole tangential force at mu Fn; "spring" caps only its spring
    // part, as MUSEN and LIGGGHTS do (a damped sliding contact then carries more than mu Fn).
    s.contact_options.spring_only_cap = cl->string("tangential_cap", {"total", "spring"}, "total") == "spring";
    cl->finish();
  }
  read_interactions(root, s);
  s.gravity = root.vec3("gravity_m_s2", Vec3{0, 0, -9.81});
  s.plane_strain = root.boolean("plane_strain", false);
  if (s.plane_strain && s.gravity.y != 0) d.error("/gravity_m_s2", "plane strain: gravity must lie in the x-z plane (y component 0)");
  read_walls(root, s);
  read_particles(root, s);
  for (auto& ins : s.insertions) ins.planar = s.plane_strain;
  read_bonds(root, s);
  // Every material pair that can meet needs an interaction.
  const int nm = int(s.materials.size());
  if (d.errors.empty()) {
    std::vector<int> used_p;
    for (const auto& ins : s.insertions) used_p.push_back(ins.material);
    for (const GranuleSpec* g : generated_granules(s))
      for (const auto& c : g->components) used_p.push_back(c.material);
    for (const auto& lp : s.listed_particles) used_p.push_back(lp.material);
    // A file's material column is checked when the file is read (build_scene).
    if (!s.particle_file.empty() && s.particle_file_material >= 0) used_p.push_back(s.particle_file_material);
    for (int a : used_p) {
      for (int b : used_p)
        if (!s.interactions.has(a, b))
          d.error("/interactions", "no interaction for the pair " + s.materials[a].name + "-" + s.materials[b].name);
      for (const auto& w : s.walls)
        if (!s.interactions.has(a, w.material))
          d.error("/interactions", "no interaction for the pair " + s.materials[a].name + "-" + s.materials[w.material].name +
                                       " (wall \"" + w.name + "\")");
    }
  }
  (void)nm;
  // With an error budget the time step, mass scaling and skin may come from the accuracy rules.
  const bool has_accuracy = root.has("accuracy");
  AccuracyFixed fixed;
  bool explicit_dt_s = false, explicit_skin_m = false;
  if (auto ts = root.object("time_step", !has_accuracy)) {
    if (ts->has("dt_s") == ts->has("fraction_of_critical"))
      d.error(ts->path(), "give exactly one of \"dt_s\" and \"fraction_of_critical\"");
    s.dt = ts->has("dt_s") ? ts->number("dt_s", 0, 1, std::nullopt, true, "s") : 0.0;
    s.dt_fraction = ts->has("fraction_of_critical") ? ts->number("fraction_of_critical", 0, 10, std::nullopt, true) : 0.0;
    if (ts->has("fraction_of_critical")) fixed.fraction_of_critical = s.dt_fraction;
    explicit_dt_s = ts->has("dt_s");
    s.allow_large_time_step = ts->boolean("allow_large_time_step", false);
    s.impact_speed = ts->number("expected_impact_speed_m_s", 0, 1e4, 0.0, false, "m/s");
    ts->finish();
  }
  if (auto ms = root.object("mass_scaling")) {
    s.mass_scale = ms->number("factor", 1, 1e8, 1.0);
    if (ms->has("factor")) fixed.mass_scaling_factor = s.mass_scale;
    ms->finish();
  }
  if (auto nb = root.object("neighbor")) {
    s.skin = nb->number("skin_m", 0, 1, 0.0, false, "m");
    s.skin_fraction = nb->number("skin_fraction_of_diameter", 0, 10, 0.2, true);
    if (nb->has("skin_fraction_of_diameter")) fixed.skin_fraction_of_diameter = s.skin_fraction;
    explicit_skin_m = nb->has("skin_m");
    nb->finish();
  }
  if (auto mo = root.object("monitor")) {
    s.max_overlap_fraction = mo->number("max_overlap_fraction", 0, 1, s.max_overlap_fraction, true);
    s.monitor_every = mo->integer("check_every_steps", 1, 1000000, s.monitor_every);
    mo->finish();
  }
  if (auto out = root.object("output")) {
    s.series_interval = out->number("series_interval_s", 0, kInf, 0.0, false, "s");
    s.snapshot_interval = out->number("snapshot_interval_s", 0, kInf, 0.0, false, "s");
    s.progress_interval = out->number("progress_interval_s", 0, kInf, 2.0, true, "s");
    s.extra_series.wall_forces = out->boolean("wall_forces", false);
    for (double id : out->has("track_particles") ? out->number_array("track_particles", 1) : std::vector<double>{}) {
      if (id != std::floor(id) || id < 0 || id > 2e9)
        out->diag().error(out->path() + "/track_particles", "found " + format_number(id) + ", allowed: particle ids (whole numbers >= 0)");
      else
        s.extra_series.tracked.push_back(long(id));
    }
    out->finish();
  }
  // The scene type's own section, by its registry row's reader.
  s.scene_type = find_scene_type(types, s.type);
  if (const SceneType* t = s.scene_type; t && t->section && t->read)
    if (auto o = root.object(t->section, true)) s.section = t->read(*o, s);
  if (auto acc = root.object("accuracy"))
    if (d.errors.empty()) read_accuracy(*acc, s, fixed, explicit_dt_s, explicit_skin_m);
  for (const GranuleSpec* g : generated_granules(s))
    for (const auto& c : g->components)
      if (c.material < int(s.swollen.size()) && s.swollen[c.material])
        d.error("/materials/" + std::to_string(c.material) + "/swelling",
                "the swelling model is for loose grains (biomass); granule components cannot swell: give their moisture laws instead");
  if (s.granule_bed) {
    // The bed is placed in the die above the floor: by default the pressing scene's.
    GranuleBedSpec& bed = *s.granule_bed;
    // (A scene type that fills a die, die pressing, has already named its walls here.)
    auto check = [&](const std::string& name, const char* key, bool cylinder) {
      const std::string path = "/particles/granule_bed/" + std::string(key);
      if (name.empty()) return d.error(path, "name the wall (required where the scene type does not name it: outside die_pressing)");
      for (const auto& w : s.walls)
        if (w.name == name) {
          if (cylinder && w.type != Wall::Type::Cylinder) d.error(path, "\"" + name + "\" must be a \"cylinder\" wall");
          if (!cylinder && w.type != Wall::Type::Plane && w.type != Wall::Type::Disc)
            d.error(path, "\"" + name + "\" must be a \"plane\" or \"disc\" wall");
          if (!cylinder && !(w.normal.z > 0.999)) d.error(path, "the floor's normal must point up (0, 0, 1)");
          return;
        }
      d.error(path, "found \"" + name + "\", which is not a wall; allowed: " + [&] {
        std::string a;
        for (const auto& w : s.walls) a += (a.empty() ? "" : ", ") + w.name;
        return a;
      }());
    };
    check(bed.die, "die_wall", true);
    check(bed.floor, "floor_wall", false);
  }
  root.finish();
  d.throw_if_any();
  return s;
}

SceneSpec read_scene(const std::string& path, SceneTypes types) {
  std::ifstream in(path);
  if (!in) throw SceneError(path + ": cannot open the scene file\n");
  std::stringstream ss;
  ss << in.rdbuf();
  return read_scene_text(ss.str(), path, types);
}

}  // namespace gp
