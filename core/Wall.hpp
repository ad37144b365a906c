// Wall: rigid geometric primitives particles collide with (plane, finite disc, inner surface of a
// cylinder; an axis-aligned box is read as six planes). Walls have infinite mass and move with a
// prescribed velocity (core/WallMotion.hpp). No material physics here.
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "core/Vec3.hpp"
#include "core/WallMotion.hpp"
#include "models/ContactState.hpp"

namespace gp {

struct Wall {
  enum class Type { Plane, Disc, Cylinder };
  std::string name;
  Type type = Type::Plane;
  Vec3 point;        // a point of the plane / disc centre / a point on the cylinder axis [m]
  Vec3 normal;       // plane and disc: unit normal pointing to the particle side; cylinder: unit axis
  double radius = 0;  // disc radius or cylinder radius [m]
  double axial_min = -std::numeric_limits<double>::infinity();  // cylinder extent along the axis from point [m]
  double axial_max = std::numeric_limits<double>::infinity();
  int material = 0;
  WallMotion motion;
  Vec3 initial_point;  // where the wall started (for "move_back")
  Vec3 velocity;       // current velocity, set by the motion stage [m/s]

  // Recorded each step: force the particles exert on the wall, the sum of normal force magnitudes,
  // the number of contacts, and the power the wall puts into the particles.
  Vec3 force;
  double normal_force = 0;
  int contacts = 0;
  double power = 0;

  // Distance from a particle centre x to the wall surface along the contact normal, and the unit
  // normal n pointing from the particle to the wall. Returns false when x cannot touch this wall.
  inline bool distance(const Vec3& x, double& dist, Vec3& n) const {
    switch (type) {
      case Type::Plane: {
        dist = dot(x - point, normal);
        n = -normal;
        return true;
      }
      case Type::Disc: {
        const Vec3 rel = x - point;
        dist = dot(rel, normal);
        const Vec3 inplane = rel - normal * dist;
        if (norm2(inplane) > radius * radius) return false;
        n = -normal;
        return dist > -radius;  // particles far behind the disc do not see it
      }
      case Type::Cylinder: {
        const Vec3 rel = x - point;
        const double ax = dot(rel, normal);
        if (ax < axial_min || ax > axial_max) return false;
        const Vec3 radial = rel - normal * ax;
        const double rho = norm(radial);
        if (rho == 0) return false;
        dist = radius - rho;
        n = radial / rho;
        return true;
      }
    }
    return false;
  }
};

// Candidate particles near one wall (within r + skin at the last rebuild), sorted by particle,
// with the contact history carried over rebuilds by a merge.
struct WallContactList {
  std::vector<int> particle;
  std::vector<ContactState> state;
};

}  // namespace gp
