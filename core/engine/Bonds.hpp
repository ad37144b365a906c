// BondList: solid bonds between pairs of particles, structure of arrays. Geometry is set by the
// bond generator; the state (stored tangential displacement, moments, plastic strain, broken flag)
// belongs to the bond models (models/ElasticPlasticBond.hpp).
#pragma once
#include <cstddef>
#include <vector>

#include "core/math/Vec3.hpp"

namespace gp {

struct BondList {
  // geometry (particle indices refer to the current storage order of Particles)
  std::vector<int> i, j;           // bonded particles, i < j
  std::vector<double> diameter;    // bond diameter [m]
  std::vector<double> length0;     // initial centre distance L0 [m]
  std::vector<int> material;       // index into the scene's bond materials
  // state
  std::vector<Vec3> normal;        // unit vector i -> j at the last step (stored vectors are rotated with it)
  std::vector<Vec3> tangential;    // accumulated tangential displacement of i relative to j [m]
  std::vector<Vec3> torsion;       // torsion moment on i [N m]
  std::vector<Vec3> bending;       // bending moment on i [N m]
  std::vector<double> plastic_strain;  // normal plastic strain [-]
  std::vector<unsigned char> broken;   // 1 once broken (a broken bond never heals)
  std::vector<unsigned char> yielded;  // 1 once it has yielded in any mode

  std::size_t size() const { return i.size(); }

  // Every array, named once: shrink, the removal of bonds, the memory count and the checkpoint walk
  // this list.
  template <class F>
  void for_each_array(F&& f) {
    f("i", i); f("j", j); f("diameter", diameter); f("length0", length0); f("material", material); f("normal", normal);
    f("tangential", tangential); f("torsion", torsion); f("bending", bending); f("plastic_strain", plastic_strain);
    f("broken", broken); f("yielded", yielded);
  }
  template <class F>
  void for_each_array(F&& f) const { const_cast<BondList*>(this)->for_each_array([&](const char* n, const auto& a) { f(n, a); }); }

  // Frees the spare capacity left by growing the arrays (the generator adds bonds one by one).
  void shrink_to_fit() { for_each_array([](const char*, auto& a) { a.shrink_to_fit(); }); }

  void add(int a, int b, double d, double l0, int mat = 0) {
    if (a > b) { const int t = a; a = b; b = t; }
    i.push_back(a); j.push_back(b); diameter.push_back(d); length0.push_back(l0); material.push_back(mat);
    normal.push_back({}); tangential.push_back({}); torsion.push_back({}); bending.push_back({});
    plastic_strain.push_back(0); broken.push_back(0); yielded.push_back(0);
  }
};

}  // namespace gp
