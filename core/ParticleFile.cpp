#include "core/ParticleFile.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace gp {

namespace {

// A CSV table with named columns.
struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<long> line;
  int column(std::initializer_list<const char*> names, bool required) const {
    for (const char* nm : names)
      for (std::size_t c = 0; c < header.size(); ++c)
        if (header[c] == nm) return int(c);
    if (required) {
      std::string list;
      for (const char* nm : names) list += std::string(list.empty() ? "" : " or ") + nm;
      throw std::runtime_error(path + ":1: no column " + list + " in the header");
    }
    return -1;
  }
};

CsvTable read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the file");
  CsvTable t;
  t.path = path;
  std::string s;
  long lineno = 0;
  while (std::getline(in, s)) {
    ++lineno;
    if (!s.empty() && s.back() == '\r') s.pop_back();
    if (s.empty() || s[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(s);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (t.header.empty()) {
      t.header = cells;
      continue;
    }
    std::vector<double> row(t.header.size(), std::nan(""));
    for (std::size_t c = 0; c < cells.size() && c < row.size(); ++c) {
      char* end = nullptr;
      const double v = std::strtod(cells[c].c_str(), &end);
      if (end != cells[c].c_str()) row[c] = v;  // text cells (a material name) stay NaN
    }
    t.rows.push_back(std::move(row));
    t.line.push_back(lineno);
  }
  if (t.rows.empty()) throw std::runtime_error(path + ": no data rows");
  return t;
}

}  // namespace

void read_particle_csv(const std::string& path, double density, int material, Particles& p, std::vector<long>* ids) {
  const CsvTable t = read_csv(path);
  const int cx = t.column({"x_m", "x"}, true), cy = t.column({"y_m", "y"}, true), cz = t.column({"z_m", "z"}, true),
            cr = t.column({"radius_m", "radius"}, true), cid = t.column({"id"}, false);
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    const auto& r = t.rows[k];
    if (!std::isfinite(r[cx]) || !std::isfinite(r[cy]) || !std::isfinite(r[cz]) || !(r[cr] > 0) || !std::isfinite(r[cr]))
      throw std::runtime_error(path + ":" + std::to_string(t.line[k]) +
                               ": expected finite x, y, z [m] and radius [m] > 0");
    p.add({r[cx], r[cy], r[cz]}, r[cr], density, material);
    if (ids) ids->push_back(cid >= 0 ? long(r[cid]) : long(k));
  }
}

void read_bond_csv(const std::string& path, const std::vector<long>& ids, const Particles& p, int material,
                   BondList& bonds) {
  const CsvTable t = read_csv(path);
  const int ca = t.column({"left", "i"}, true), cb = t.column({"right", "j"}, true),
            cd = t.column({"diameter_m", "diameter"}, true), cl = t.column({"initial_length_m", "initial_length"}, false);
  std::vector<std::pair<long, int>> index(ids.size());
  for (std::size_t q = 0; q < ids.size(); ++q) index[q] = {ids[q], int(q)};
  std::sort(index.begin(), index.end());
  auto find = [&](double id, long line) {
    auto it = std::lower_bound(index.begin(), index.end(), std::pair<long, int>{long(id), -1});
    if (!std::isfinite(id) || it == index.end() || it->first != long(id))
      throw std::runtime_error(path + ":" + std::to_string(line) + ": bond names particle " + std::to_string(long(id)) +
                               ", which is not in the particle file");
    return it->second;
  };
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    const auto& r = t.rows[k];
    const int a = find(r[ca], t.line[k]), b = find(r[cb], t.line[k]);
    if (a == b) throw std::runtime_error(path + ":" + std::to_string(t.line[k]) + ": a bond joins a particle to itself");
    if (!(r[cd] > 0)) throw std::runtime_error(path + ":" + std::to_string(t.line[k]) + ": bond diameter must be > 0");
    const double l0 = (cl >= 0 && r[cl] > 0) ? r[cl] : norm(p.x[b] - p.x[a]);
    bonds.add(a, b, r[cd], l0, material);
  }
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
