// Particles: structure-of-arrays storage of all spheres (one array per quantity, no per-particle objects).
#pragma once
#include <numbers>
#include <cstddef>
#include <vector>

#include "core/math/Vec3.hpp"

namespace gp {

struct Particles {
  std::vector<Vec3> x;       // position [m]
  std::vector<Vec3> v;       // velocity [m/s]
  std::vector<Vec3> w;       // angular velocity [rad/s]
  std::vector<Vec3> f;       // force [N]
  std::vector<Vec3> t;       // torque [N m]
  std::vector<double> r;     // radius [m]
  std::vector<double> m;     // mass [kg]
  std::vector<double> inv_m;      // 1/mass [1/kg]
  std::vector<double> inv_inertia;  // 1/(2/5 m r^2) [1/(kg m^2)]
  std::vector<int> material;      // index into the scene's material list
  std::vector<int> id;            // the particle's number as created (storage order changes when sorted)
  std::vector<int> clump;         // the rigid clump it belongs to (System::clumps), -1: a free sphere

  std::size_t size() const { return x.size(); }

  // Every array, named once: reserve, shrink, permute, the memory count and the checkpoint walk
  // this list, so a new array cannot be forgotten by one of them.
  template <class F>
  void for_each_array(F&& f) {
    f("x", x); f("v", v); f("w", w); f("f", this->f); f("t", t); f("r", r); f("m", m); f("inv_m", inv_m);
    f("inv_inertia", inv_inertia); f("material", material); f("id", id); f("clump", clump);
  }
  template <class F>
  void for_each_array(F&& f) const { const_cast<Particles*>(this)->for_each_array([&](const char* n, const auto& a) { f(n, a); }); }

  void reserve(std::size_t n) { for_each_array([n](const char*, auto& a) { a.reserve(n); }); }

  // Frees the spare capacity left by growing the arrays (set-up adds particles one by one).
  void shrink_to_fit() { for_each_array([](const char*, auto& a) { a.shrink_to_fit(); }); }

  // Adds a solid sphere of uniform density.
  void add(const Vec3& pos, double radius, double density, int mat, const Vec3& vel = {}) {
    constexpr double kPi = std::numbers::pi;
    const double mass = density * 4.0 / 3.0 * kPi * radius * radius * radius;
    x.push_back(pos); v.push_back(vel); w.push_back({}); f.push_back({}); t.push_back({});
    r.push_back(radius); m.push_back(mass); inv_m.push_back(1.0 / mass);
    inv_inertia.push_back(1.0 / (0.4 * mass * radius * radius));
    material.push_back(mat);
    id.push_back(int(id.size()));
    clump.push_back(-1);
  }

  // Holds particle i in place: at rest, and no force or torque moves it (1/m = 1/I = 0). It keeps
  // its mass for the contacts' m*, and it still receives forces, so they can be reported.
  void fix(std::size_t i) {
    v[i] = {};
    w[i] = {};
    inv_m[i] = 0;
    inv_inertia[i] = 0;
  }
  bool fixed(std::size_t i) const { return inv_m[i] == 0; }

  // Reorders storage: new slot k holds old particle order[k]; particles not in order are dropped.
  void permute(const std::vector<int>& order) {
    for_each_array([&](const char*, auto& a) {
      auto old = a;
      a.resize(order.size());
      for (std::size_t k = 0; k < order.size(); ++k) a[k] = old[order[k]];
    });
  }
};

}  // namespace gp
