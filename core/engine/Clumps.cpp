#include "core/engine/Clumps.hpp"

#include <numbers>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

#include "core/engine/System.hpp"

namespace gp {

namespace {
constexpr double kPi = std::numbers::pi;

// Hamilton product a * b of quaternions (w, x, y, z).
std::array<double, 4> qmul(const double* a, const double* b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3], a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1], a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}
Vec3 rotate_back(const double* q, const Vec3& w) {  // world -> body: the conjugate rotation
  const double c[4] = {q[0], -q[1], -q[2], -q[3]};
  return rotate(c, w);
}
// q <- exp(w t) q: the rotation by the angle |w| t about w, then renormalised.
void turn(double* q, const Vec3& w, double t) {
  const double wn = norm(w), a = wn * t;
  if (!(a > 0)) return;
  const Vec3 u = w * (std::sin(0.5 * a) / wn);
  const double dq[4] = {std::cos(0.5 * a), u.x, u.y, u.z};
  const auto nq = qmul(dq, q);
  const double len = std::sqrt(nq[0] * nq[0] + nq[1] * nq[1] + nq[2] * nq[2] + nq[3] * nq[3]);
  for (int d = 0; d < 4; ++d) q[d] = nq[d] / len;
}
}  // namespace

Vec3 rotate(const double* q, const Vec3& b) {
  // v' = v + 2 w (u x v) + 2 u x (u x v), u = (x, y, z)
  const Vec3 u{q[1], q[2], q[3]};
  const Vec3 t = cross(u, b) * 2.0;
  return b + t * q[0] + cross(u, t);
}

std::array<double, 4> turn_about_y(double angle) { return {std::cos(0.5 * angle), 0, std::sin(0.5 * angle), 0}; }

ClumpShape make_clump_shape(const std::vector<std::array<double, 4>>& spheres, const std::string& name, int cells, bool planar) {
  if (spheres.empty()) throw std::invalid_argument("a clump needs at least one sphere");
  if (planar)
    for (const auto& s : spheres)
      if (s[1] != spheres[0][1])
        throw std::invalid_argument("plane strain: every sphere of a clump needs the same y (its centres in one x-z plane); found y = " +
                                    std::to_string(spheres[0][1]) + " and " + std::to_string(s[1]) + " m");
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const auto& s : spheres) {
    if (!(s[3] > 0)) throw std::invalid_argument("a clump's sphere radius must be > 0");
    for (int d = 0; d < 3; ++d) { lo[d] = std::min(lo[d], s[d] - s[3]); hi[d] = std::max(hi[d], s[d] + s[3]); }
  }
  const double h = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z}) / cells;
  const int n[3] = {int(std::ceil((hi.x - lo.x) / h)), int(std::ceil((hi.y - lo.y) / h)), int(std::ceil((hi.z - lo.z) / h))};
  // Midpoint rule on the union: volume, first and second moments (per unit density).
  double V = 0;
  Eigen::Vector3d S = Eigen::Vector3d::Zero();
  Eigen::Matrix3d SS = Eigen::Matrix3d::Zero();
  const double dv = h * h * h;
  for (int a = 0; a < n[0]; ++a)
    for (int b = 0; b < n[1]; ++b)
      for (int c = 0; c < n[2]; ++c) {
        const Vec3 p{lo.x + (a + 0.5) * h, lo.y + (b + 0.5) * h, lo.z + (c + 0.5) * h};
        bool in = false;
        for (const auto& s : spheres) {
          const Vec3 d{p.x - s[0], p.y - s[1], p.z - s[2]};
          if (norm2(d) <= s[3] * s[3]) { in = true; break; }
        }
        if (!in) continue;
        V += dv;
        const Eigen::Vector3d e(p.x, p.y, p.z);
        S += e * dv;
        SS += e * e.transpose() * dv;
      }
  const Eigen::Vector3d com = S / V;
  // Inertia about the centre of mass: I = tr(C) 1 - C, C = second moment about the centre.
  const Eigen::Matrix3d C = SS - V * com * com.transpose();
  const Eigen::Matrix3d I = C.trace() * Eigen::Matrix3d::Identity() - C;
  Eigen::Matrix3d R;  // columns: principal axes in the input frame
  Eigen::Vector3d moments;
  Eigen::Vector3d centre = com;
  if (planar) {
    // The union is symmetric about the centres' plane; the grid's I_xy and I_yz are discretisation
    // error. Keep y as an axis and find the other two in the x-z plane.
    centre.y() = spheres[0][1];
    Eigen::Matrix2d I2;
    I2 << I(0, 0), I(0, 2), I(2, 0), I(2, 2);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> e2(I2);
    const Eigen::Vector2d a = e2.eigenvectors().col(0);  // the smaller in-plane moment: the long axis
    R << a(0), 0, -a(1), 0, 1, 0, a(1), 0, a(0);         // (a, y, a x y): right-handed
    moments << e2.eigenvalues()(0), I(1, 1), e2.eigenvalues()(1);
  } else {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
    R = es.eigenvectors();
    if (R.determinant() < 0) R.col(2) *= -1;  // a rotation, not a reflection
    moments = es.eigenvalues();
  }
  ClumpShape out;
  out.name = name;
  out.volume = V;
  out.inertia = {moments(0), moments(1), moments(2)};
  for (const auto& s : spheres) {
    Eigen::Vector3d b = R.transpose() * (Eigen::Vector3d(s[0], s[1], s[2]) - centre);
    if (planar) b(1) = 0;  // in the plane exactly
    out.centre.push_back({b(0), b(1), b(2)});
    out.radius.push_back(s[3]);
    out.bounding_radius = std::max(out.bounding_radius, b.norm() + s[3]);
  }
  return out;
}

bool clump_preset(const std::string& name, std::vector<std::array<double, 4>>& spheres) {
  // Sarnavi et al. (2013) give the wheat grain's size (6.7 x 3.2 x 2.9 mm) and Fig. 2's shapes, not the spheres:
  // 4 spheres of 1.5 mm radius in a row, centres 1.25 mm apart (6.7 mm long, 3.0 mm across); 8 as
  // two such rows 0.2 mm apart (3.2 mm wide, 3.0 mm thick).
  const double r = 1.5e-3, xs[4] = {-1.85e-3, -0.6e-3, 0.6e-3, 1.85e-3};
  spheres.clear();
  if (name == "wheat_4") {
    for (double x : xs) spheres.push_back({x, 0, 0, r});
    return true;
  }
  if (name == "wheat_8") {
    for (double y : {-0.1e-3, 0.1e-3})
      for (double x : xs) spheres.push_back({x, y, 0, r});
    return true;
  }
  return false;
}

void add_clump(System& s, const ClumpShape& shape, const Vec3& x, const std::array<double, 4>& q, double rho, int mat) {
  ClumpList& c = s.clumps;
  const int id = int(c.size());
  const double M = rho * shape.volume;
  double vsum = 0;
  for (double r : shape.radius) vsum += 4.0 / 3.0 * kPi * r * r * r;
  c.x.push_back(x);
  c.v.push_back({});
  c.L.push_back({});
  c.f.push_back({});
  c.t.push_back({});
  c.q.insert(c.q.end(), q.begin(), q.end());
  c.m.push_back(M);
  c.inertia.push_back(shape.inertia * rho);
  for (std::size_t k = 0; k < shape.centre.size(); ++k) {
    const double r = shape.radius[k];
    // The member's own sphere at the density that gives the members the clump's mass together:
    // gravity on the members then sums to the clump's weight.
    const double share = M * (4.0 / 3.0 * kPi * r * r * r / vsum);
    s.p.add(x + rotate(q.data(), shape.centre[k]), r, share / (4.0 / 3.0 * kPi * r * r * r), mat);
    s.p.clump.back() = id;
    c.member.push_back(int(s.p.size()) - 1);
    c.body.push_back(shape.centre[k]);
  }
  c.offset.push_back(int(c.member.size()));
}

Vec3 clump_angular_velocity(const ClumpList& c, std::size_t k) {
  const double* q = &c.q[4 * k];
  const Vec3 Lb = rotate_back(q, c.L[k]);
  return rotate(q, {Lb.x / c.inertia[k].x, Lb.y / c.inertia[k].y, Lb.z / c.inertia[k].z});
}

namespace {
// Members' positions, velocities and spins from the body's pose and motion.
void place_members(System& s, std::size_t k, const Vec3& w) {
  ClumpList& c = s.clumps;
  const double* q = &c.q[4 * k];
  for (int m = c.offset[k]; m < c.offset[k + 1]; ++m) {
    const int i = c.member[m];
    const Vec3 arm = rotate(q, c.body[m]);
    s.p.x[i] = c.x[k] + arm;
    s.p.v[i] = c.v[k] + cross(w, arm);
    s.p.w[i] = w;
  }
}
}  // namespace

double clumps_kick_drift(System& s) {
  ClumpList& c = s.clumps;
  const double h = 0.5 * s.dt, dt = s.dt;
  double maxd2 = 0;
  const int n = int(c.size());
#pragma omp parallel for schedule(static) reduction(max : maxd2)
  for (int k = 0; k < n; ++k) {
    c.v[k] += c.f[k] * (h / c.m[k]);
    c.L[k] += c.t[k] * h;
    c.x[k] += c.v[k] * dt;
    // Turn by the angular velocity at mid-rotation (explicit midpoint, second order): the body's
    // angular velocity for the half-step angular momentum changes direction with the body.
    double* q = &c.q[4 * k];
    const double q0[4] = {q[0], q[1], q[2], q[3]};
    const Vec3 w0 = clump_angular_velocity(c, k);
    turn(q, w0, 0.5 * dt);
    const Vec3 wm = clump_angular_velocity(c, k);
    for (int d = 0; d < 4; ++d) q[d] = q0[d];
    turn(q, wm, dt);
    place_members(s, std::size_t(k), clump_angular_velocity(c, k));
    for (int m = c.offset[k]; m < c.offset[k + 1]; ++m) {
      const int i = c.member[m];
      maxd2 = std::max(maxd2, norm2(s.p.x[i] - s.search.x_at_build[i]));
    }
  }
  return maxd2;
}

void clumps_gather(System& s) {
  ClumpList& c = s.clumps;
  const int n = int(c.size());
#pragma omp parallel for schedule(static)
  for (int k = 0; k < n; ++k) {
    Vec3 F{}, T{};
    for (int m = c.offset[k]; m < c.offset[k + 1]; ++m) {
      const int i = c.member[m];
      const Vec3 arm = s.p.x[i] - c.x[k];
      // The force kernel put each member's weight at its own centre; the clump's weight acts at
      // the centre of mass, so that lever arm is taken out of the torque.
      T += s.p.t[i] + cross(arm, s.p.f[i] - s.gravity * s.p.m[i]);
      F += s.p.f[i];
    }
    c.f[k] = F;
    c.t[k] = T;
  }
}

void clumps_kick(System& s) {
  ClumpList& c = s.clumps;
  clumps_gather(s);
  const double h = 0.5 * s.dt;
  const int n = int(c.size());
#pragma omp parallel for schedule(static)
  for (int k = 0; k < n; ++k) {
    c.v[k] += c.f[k] * (h / c.m[k]);
    c.L[k] += c.t[k] * h;
    const Vec3 w = clump_angular_velocity(c, k);
    const double* q = &c.q[4 * k];
    for (int m = c.offset[k]; m < c.offset[k + 1]; ++m) {
      const int i = c.member[m];
      s.p.v[i] = c.v[k] + cross(w, rotate(q, c.body[m]));
      s.p.w[i] = w;
    }
  }
}

double clumps_kinetic_energy(const System& s) {
  const ClumpList& c = s.clumps;
  double e = 0;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const Vec3 w = clump_angular_velocity(c, k);
    e += 0.5 * c.m[k] * norm2(c.v[k]) + 0.5 * dot(w, c.L[k]);
  }
  return e;
}

}  // namespace gp
