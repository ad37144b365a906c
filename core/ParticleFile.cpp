#include "core/ParticleFile.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace gp {

void read_particle_csv(const std::string& path, double density, int material, Particles& p) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the particle file");
  std::string line;
  long lineno = 0;
  bool header = true;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      if (line.find("x_m") != std::string::npos) continue;
      throw std::runtime_error(path + ":1: expected the header x_m,y_m,z_m,radius_m");
    }
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ss(line);
    double x, y, z, r;
    if (!(ss >> x >> y >> z >> r) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z) || !(r > 0) || !std::isfinite(r))
      throw std::runtime_error(path + ":" + std::to_string(lineno) + ": expected four finite numbers x_m,y_m,z_m,radius_m with radius > 0");
    p.add({x, y, z}, r, density, material);
  }
  if (p.size() == 0) throw std::runtime_error(path + ": no particles in the file");
}

void write_particle_csv(const std::string& path, const Particles& p) {
  std::ofstream out(path);
  out << "x_m,y_m,z_m,radius_m\n" << std::setprecision(17);
  for (std::size_t i = 0; i < p.size(); ++i) out << p.x[i].x << "," << p.x[i].y << "," << p.x[i].z << "," << p.r[i] << "\n";
  if (!out) throw std::runtime_error(path + ": write failed");
}

void write_lammps_data(const std::string& path, const Particles& p, const std::vector<double>& density) {
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], p.x[i][d] - p.r[i]);
      hi[d] = std::max(hi[d], p.x[i][d] + p.r[i]);
    }
  std::ofstream out(path);
  out << "granupress bed (atom_style granular: id type diameter density x y z)\n\n"
      << p.size() << " atoms\n1 atom types\n\n" << std::setprecision(17)
      << lo.x << " " << hi.x << " xlo xhi\n" << lo.y << " " << hi.y << " ylo yhi\n" << lo.z << " " << hi.z << " zlo zhi\n\nAtoms\n\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    out << i + 1 << " 1 " << 2 * p.r[i] << " " << density[p.material[i]] << " " << p.x[i].x << " " << p.x[i].y << " " << p.x[i].z << "\n";
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace gp
