#include "core/Results.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "core/Hdf5.hpp"

#include "Version.hpp"

namespace gp {

namespace {

using h5::check;
using h5::write_dataset;

hid_t open_file(const std::string& path) {
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error("cannot open " + path + " for writing");
  return f;
}

std::string now_iso() {
  std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

}  // namespace

Results::Results(const std::string& dir, const std::vector<std::string>& columns, const std::string& scene_text,
                 const std::string& scene_file, int threads)
    : dir_(dir), columns_(columns) {
  std::filesystem::create_directories(dir);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by our own checks
  hid_t f = H5Fcreate(h5_path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error("cannot create " + h5_path());
  h5::write_attr(f, "scene_json", scene_text);
  h5::write_attr(f, "scene_file", scene_file);
  h5::write_attr(f, "granupress_version", kVersion);
  h5::write_attr(f, "git_commit", kGitCommit);
  h5::write_attr(f, "date_utc", now_iso());
  h5::write_attr(f, "threads", threads);
  hid_t g = H5Gcreate2(f, "series", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  // One extendible 1-D dataset per column.
  for (const auto& c : columns_) {
    hsize_t dims[1] = {0}, maxd[1] = {H5S_UNLIMITED}, chunk[1] = {1024};
    hid_t space = H5Screate_simple(1, dims, maxd);
    hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(plist, 1, chunk);
    hid_t d = H5Dcreate2(g, c.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, plist, H5P_DEFAULT);
    H5Dclose(d);
    H5Pclose(plist);
    H5Sclose(space);
  }
  H5Gclose(g);
  H5Gclose(H5Gcreate2(f, "snapshots", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  H5Fclose(f);
  std::ofstream csv(dir_ + "/series.csv");
  for (std::size_t i = 0; i < columns_.size(); ++i) csv << (i ? "," : "") << columns_[i];
  csv << "\n";
}

void Results::add_row(const std::vector<double>& row) { all_rows_.push_back(row); }

void Results::flush() {
  const std::size_t n0 = flushed_rows_, n1 = all_rows_.size();
  if (n1 == n0) return;
  hid_t f = open_file(h5_path());
  std::vector<double> col(n1 - n0);
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    hid_t d = H5Dopen2(f, ("series/" + columns_[c]).c_str(), H5P_DEFAULT);
    hsize_t newsize[1] = {n1};
    check(H5Dset_extent(d, newsize), "extend series");
    hid_t fs = H5Dget_space(d);
    hsize_t start[1] = {n0}, count[1] = {n1 - n0};
    H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, nullptr, count, nullptr);
    hid_t ms = H5Screate_simple(1, count, nullptr);
    for (std::size_t r = n0; r < n1; ++r) col[r - n0] = all_rows_[r][c];
    check(H5Dwrite(d, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, col.data()), "write series");
    H5Sclose(ms);
    H5Sclose(fs);
    H5Dclose(d);
  }
  H5Fclose(f);
  std::ofstream csv(dir_ + "/series.csv", std::ios::app);
  csv << std::setprecision(10);
  for (std::size_t r = n0; r < n1; ++r) {
    for (std::size_t c = 0; c < columns_.size(); ++c) csv << (c ? "," : "") << all_rows_[r][c];
    csv << "\n";
  }
  flushed_rows_ = n1;
}

void Results::snapshot(double time, const Particles& p, const std::string& label, const BondList* bonds) {
  flush();
  const int k = int(snaps_.size());
  hid_t f = open_file(h5_path());
  hid_t g = H5Gcreate2(f, ("snapshots/" + std::to_string(k)).c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const std::size_t n = p.size();
  // Written in the order particles were created (storage is sorted in space during a run).
  std::vector<std::size_t> slot(n);
  for (std::size_t k = 0; k < n; ++k) slot[p.id[k]] = k;
  std::vector<double> vec(3 * n), sca(n);
  auto put3 = [&](const std::vector<Vec3>& a, const char* name) {
    for (std::size_t q = 0; q < n; ++q) { vec[3 * q] = a[slot[q]].x; vec[3 * q + 1] = a[slot[q]].y; vec[3 * q + 2] = a[slot[q]].z; }
    write_dataset(g, name, vec.data(), n, 3);
  };
  put3(p.x, "position_m");
  put3(p.v, "velocity_m_s");
  put3(p.w, "angular_velocity_rad_s");
  for (std::size_t q = 0; q < n; ++q) sca[q] = p.r[slot[q]];
  write_dataset(g, "radius_m", sca.data(), n, 1);
  for (std::size_t q = 0; q < n; ++q) sca[q] = p.material[slot[q]];
  write_dataset(g, "material", sca.data(), n, 1);
  std::size_t nb = 0;
  if (bonds && bonds->size() > 0) {
    std::vector<int> ends;
    for (std::size_t q = 0; q < bonds->size(); ++q)
      if (!bonds->broken[q]) { ends.push_back(p.id[bonds->i[q]]); ends.push_back(p.id[bonds->j[q]]); }
    nb = ends.size() / 2;
    write_dataset(g, "bonds", ends.data(), nb, 2);
  }
  h5::write_attr(g, "time_s", time);
  if (!label.empty()) h5::write_attr(g, "label", label);
  H5Gclose(g);
  H5Fclose(f);
  snaps_.push_back({k, time, n, nb});
  write_xdmf();
}

void Results::summary(const std::map<std::string, double>& values, const std::map<std::string, std::string>& text) {
  flush();
  hid_t f = open_file(h5_path());
  hid_t g = H5Lexists(f, "summary", H5P_DEFAULT) > 0 ? H5Gopen2(f, "summary", H5P_DEFAULT)
                                                       : H5Gcreate2(f, "summary", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  for (const auto& [k, v] : values) h5::write_attr(g, k, v);
  for (const auto& [k, v] : text) h5::write_attr(g, k, v);
  H5Gclose(g);
  H5Fclose(f);
}

void Results::write_xdmf() const {
  const std::string tmp = dir_ + "/snapshots.xdmf.tmp";
  {
    std::ofstream x(tmp);
    x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
      << "<Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const auto& s : snaps_) {
      const std::string g = "results.h5:/snapshots/" + std::to_string(s.index);
      x << " <Grid Name=\"step" << s.index << "\" GridType=\"Uniform\">\n"
        << "  <Time Value=\"" << std::setprecision(12) << s.time << "\"/>\n"
        << "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << s.n << "\"/>\n"
        << "  <Geometry GeometryType=\"XYZ\"><DataItem Dimensions=\"" << s.n << " 3\" Format=\"HDF\" NumberType=\"Float\" Precision=\"8\">"
        << g << "/position_m</DataItem></Geometry>\n"
        << "  <Attribute Name=\"radius_m\" AttributeType=\"Scalar\" Center=\"Node\"><DataItem Dimensions=\"" << s.n
        << "\" Format=\"HDF\" NumberType=\"Float\" Precision=\"8\">" << g << "/radius_m</DataItem></Attribute>\n"
        << "  <Attribute Name=\"velocity_m_s\" AttributeType=\"Vector\" Center=\"Node\"><DataItem Dimensions=\"" << s.n
        << " 3\" Format=\"HDF\" NumberType=\"Float\" Precision=\"8\">" << g << "/velocity_m_s</DataItem></Attribute>\n"
        << "  <Attribute Name=\"material\" AttributeType=\"Scalar\" Center=\"Node\"><DataItem Dimensions=\"" << s.n
        << "\" Format=\"HDF\" NumberType=\"Float\" Precision=\"8\">" << g << "/material</DataItem></Attribute>\n"
        << " </Grid>\n";
      if (s.nbonds > 0)  // intact bonds as line segments between particle centres
        x << " <Grid Name=\"bonds" << s.index << "\" GridType=\"Uniform\">\n  <Time Value=\"" << s.time << "\"/>\n"
          << "  <Topology TopologyType=\"Polyline\" NodesPerElement=\"2\" NumberOfElements=\"" << s.nbonds
          << "\"><DataItem Dimensions=\"" << s.nbonds << " 2\" Format=\"HDF\" NumberType=\"Int\">" << g
          << "/bonds</DataItem></Topology>\n"
          << "  <Geometry GeometryType=\"XYZ\"><DataItem Dimensions=\"" << s.n << " 3\" Format=\"HDF\" NumberType=\"Float\" Precision=\"8\">"
          << g << "/position_m</DataItem></Geometry>\n </Grid>\n";
    }
    x << "</Grid>\n</Domain>\n</Xdmf>\n";
  }
  std::filesystem::rename(tmp, dir_ + "/snapshots.xdmf");
}

}  // namespace gp
