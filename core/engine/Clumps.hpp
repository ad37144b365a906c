// Clumps: rigid multi-sphere grains (the 4- and 8-sphere wheat grains of Sarnavi et al. 2013). Each clump is a rigid
// body (centre of mass, velocity, orientation quaternion, angular momentum) whose member spheres
// are ordinary particles for contact detection and forces; members of one clump never touch each
// other. The rigid body is integrated with the same kick-drift-kick scheme as the spheres: the
// members' forces and torques about the centre of mass are summed, the angular momentum is
// kicked, the orientation turned by the body's angular velocity, and the members put back where
// the body has them (positions, velocities, spins).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "core/math/Vec3.hpp"

namespace gp {

struct System;

// A clump's geometry: member spheres in the principal body frame (the centre of mass at the
// origin), and its mass properties per unit density with overlaps counted once.
struct ClumpShape {
  std::vector<Vec3> centre;     // member centres in the body frame [m]
  std::vector<double> radius;   // [m]
  double volume = 0;            // of the union of the spheres [m^3]
  Vec3 inertia;                 // principal moments per unit density [m^5]
  double bounding_radius = 0;   // of the sphere about the centre of mass holding every member [m]
  std::string name;
};

// Mass properties of the union of spheres (x, y, z, r in any frame) by midpoint integration on a
// grid of `cells` along the longest side; the result is in its principal frame.
// planar: a grain of plane strain, whose sphere centres all lie in one x-z plane (equal y; else
// std::invalid_argument). Its body y axis is then the world's y exactly (the principal axes are
// found in the x-z plane only), so a clump turned about y keeps its members in the plane bit for bit.
ClumpShape make_clump_shape(const std::vector<std::array<double, 4>>& spheres, const std::string& name, int cells = 160,
                            bool planar = false);
// "wheat_4", "wheat_8": 6.7 x 3.2 x 2.9 mm wheat grains (Sarnavi et al. 2013, Fig. 2) as 4 or 8 spheres.
bool clump_preset(const std::string& name, std::vector<std::array<double, 4>>& spheres);

struct ClumpList {
  std::vector<Vec3> x, v, L, f, t;  // centre of mass, velocity, angular momentum (world), last force and torque
  std::vector<double> q;            // orientation quaternions, 4 per clump (w, x, y, z), body -> world
  std::vector<double> m;            // mass [kg]
  std::vector<Vec3> inertia;        // principal moments [kg m^2]
  std::vector<int> offset{0};       // members of clump c: member[offset[c] .. offset[c+1])
  std::vector<int> member;          // particle indices
  std::vector<Vec3> body;           // each member's centre in the body frame
  std::size_t size() const { return m.size(); }
};

// Rotates a body-frame vector to the world frame with quaternion q (4 numbers).
Vec3 rotate(const double* q, const Vec3& b);
// The orientation turned by `angle` [rad] about the world y axis: a planar grain's orientations.
std::array<double, 4> turn_about_y(double angle);
// The world angular velocity of clump c (from its angular momentum).
Vec3 clump_angular_velocity(const ClumpList& c, std::size_t k);

// Appends a clump of `shape` at x with orientation q (unit quaternion) and density rho: its members
// become particles of material `mat` (mass shared in proportion to their own volumes), numbered
// clump = its index in the list.
void add_clump(System& s, const ClumpShape& shape, const Vec3& x, const std::array<double, 4>& q, double rho, int mat);

// After kick_drift: the clumps' first half kick and drift; puts the members where the bodies are.
// Returns the largest squared displacement of a member since the last neighbour rebuild.
double clumps_kick_drift(System& s);
// Sums the members' forces and torques into the clumps (after the force pass).
void clumps_gather(System& s);
// After kick: the clumps' second half kick (with the forces just gathered); sets members' v and w.
void clumps_kick(System& s);
// Kinetic energy of the clumps (translation and rotation) [J].
double clumps_kinetic_energy(const System& s);

}  // namespace gp
