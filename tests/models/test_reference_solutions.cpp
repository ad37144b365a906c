// The explicit integrator against SUNDIALS CVODE reference solutions of the same equations of
// motion, with the same force code (core/ReferenceIntegrator.hpp): order of convergence (error
// against time step, least-squares slope on log-log axes) and the error at the time steps the
// scenes use. Set GP_CONVERGENCE_CSV=path to write the points (tests/benchmarks/convergence.py plots them).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <vector>

#include "core/BondKernel.hpp"
#include "core/ReferenceIntegrator.hpp"
#include "core/TimeStep.hpp"
#include "tests/TestSystems.hpp"

using namespace gp;
using namespace gp::test;

namespace {

struct Point {
  double fraction, dt, error;
};

double slope(const std::vector<Point>& pts) {  // least squares of log error on log dt
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& p : pts) {
    const double x = std::log(p.dt), y = std::log(p.error);
    sx += x; sy += y; sxx += x * x; sxy += x * y;
  }
  const double n = double(pts.size());
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

void record(const std::string& name, const std::vector<Point>& pts) {
  const char* path = std::getenv("GP_CONVERGENCE_CSV");
  if (!path) return;
  const bool fresh = !std::ifstream(path).good();
  std::ofstream o(path, std::ios::app);
  if (fresh) o << "case,fraction_of_limit,dt_s,relative_error\n";
  o.precision(10);
  for (const auto& p : pts) o << name << "," << p.fraction << "," << p.dt << "," << p.error << "\n";
}

// Largest position error over particles, relative to `scale`.
double position_error(const System& a, const System& b, double scale) {
  double e = 0;
  for (std::size_t i = 0; i < a.p.size(); ++i) e = std::max(e, norm(a.p.x[i] - b.p.x[i]));
  return e / scale;
}

// A chain of 5 spheres joined by elastic bonds along x; the first one is pushed along the chain.
System chain() {
  Interaction ia;
  System s = one_material_system(glass(), ia);
  constexpr double R = 1e-4, L0 = 2 * R;
  for (int k = 0; k < 5; ++k) s.p.add({k * L0, 0, 0}, R, 2500, 0);
  BondMaterial m;
  m.name = "bond";
  m.young = 1e9;
  m.poisson = 0.3;
  s.bond_materials = {m};
  for (int k = 0; k < 4; ++k) s.bonds.add(k, k + 1, R, L0);
  s.gravity = {};
  s.p.v[0] = {0.01, 0, 0};
  s.search.skin = 0.2 * R;
  return s;
}

// Two glass spheres approaching head-on at 0.2 m/s each, starting a small gap apart.
System impact(double restitution) {
  Interaction ia;
  ia.restitution = restitution;
  ia.sliding_friction = 0.5;
  System s = one_material_system(glass(), ia);
  constexpr double R = 1e-3;
  s.p.add({-R - 1e-6, 0, 0}, R, 2500, 0, {0.2, 0, 0});
  s.p.add({R + 1e-6, 0, 0}, R, 2500, 0, {-0.2, 0, 0});
  s.gravity = {};
  s.search.skin = 0.5 * R;
  return s;
}

template <class Make>
std::vector<Point> study(Make make, bool bonded, double limit, double t_end, const std::vector<double>& fractions) {
  System ref = make();
  auto kr = kernel(ref);
  auto br = bonded ? make_bond_kernel("elastic") : nullptr;
  const ReferenceReport rep = integrate_reference(ref, *kr, br.get(), t_end);
  INFO("CVODE: " << rep.steps << " steps, " << rep.rhs_evaluations << " right-hand sides");
  CHECK(rep.steps > 100);
  double scale = 0;  // how far the particles travel: the error is relative to that
  {
    System s0 = make();
    for (std::size_t i = 0; i < s0.p.size(); ++i) scale = std::max(scale, norm(ref.p.x[i] - s0.p.x[i]));
  }
  std::vector<Point> pts;
  for (double f : fractions) {
    System s = make();
    auto k = kernel(s);
    auto b = bonded ? make_bond_kernel("elastic") : nullptr;
    const long n = long(std::ceil(t_end / (f * limit)));
    s.dt = t_end / double(n);
    rebuild_neighbors(s);
    k->compute(s);
    if (b) b->compute(s);
    for (long q = 0; q < n; ++q) step(s, *k, b.get());
    pts.push_back({s.dt / limit, s.dt, position_error(s, ref, scale)});
  }
  return pts;
}

}  // namespace

TEST_CASE("Bonded chain vibrating along its axis: velocity Verlet converges with order 2 to the CVODE solution",
          "[reference][sundials][bond]") {
  System s = chain();
  const double limit = bond_time_steps(s).axial;
  // About three periods of the fastest mode: long runs at coarse steps leave the asymptotic regime
  // (the phase error of velocity Verlet, (w dt)^2 w t / 24, passes a radian).
  const double t_end = 20 * limit;
  const auto pts = study(chain, true, limit, t_end, {0.2, 0.1, 0.05, 0.025, 0.0125});
  record("bonded_chain", pts);
  const double p = slope(pts);
  for (const auto& q : pts) WARN("bonded chain: dt = " << q.fraction << " of the bond step, error " << q.error);
  INFO("order " << p);
  CHECK(p == Approx(2.0).margin(0.1));
  CHECK(pts[0].error < 0.03);  // at 0.2 of the bond step (measured 2.3 % of the travel after three fastest periods)
}

TEST_CASE("Head-on Hertz impact: convergence to the CVODE solution, undamped and damped", "[reference][sundials][hertz]") {
  for (double e : {1.0, 0.5}) {
    System s = impact(e);
    auto k = kernel(s);
    const double tc = k->min_contact_time(s, 0.4);
    const double limit = std::min(rayleigh_time_step(s), tc / 10);
    const auto pts = study([e] { return impact(e); }, false, limit, 2.0 * tc, {0.8, 0.4, 0.2, 0.1, 0.05, 0.025});
    record(e == 1.0 ? "hertz_impact_e1" : "hertz_impact_e0.5", pts);
    const double p = slope(pts);
    for (const auto& q : pts) WARN("Hertz impact e = " << e << ": dt = " << q.fraction << " of the limit, error " << q.error);
    INFO("restitution " << e << ": order " << p);
    // Undamped: second order, the onset of contact (delta^1.5) costs little. Damped: the damping
    // force uses the half-step velocity, which makes it first order.
    if (e == 1.0) CHECK(p > 1.8);
    else CHECK(p > 0.9);
    CHECK(pts[2].error < 1e-2);  // at 0.2 of the limit (the scenes' default): under 1 % of the travel
  }
}
