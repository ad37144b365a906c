#include "core/Results.hpp"

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "core/Hdf5.hpp"
#include "core/JsonReader.hpp"

#include "Version.hpp"

namespace gp {

namespace {

using h5::write_dataset;

std::string now_iso() {
  std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

}  // namespace

Results::Results(const std::string& dir, const std::vector<std::string>& columns, const Provenance& prov,
                 const State* resume)
    : dir_(dir), columns_(columns), prov_(prov), date_(now_iso()) {
  std::filesystem::create_directories(dir + "/snapshots");
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by our own checks
  if (resume) state_ = *resume;
  if (!resume) {
    // A fresh run: snapshots of an earlier run in this folder would be listed by nobody; remove them.
    for (const auto& e : std::filesystem::directory_iterator(dir + "/snapshots"))
      if (e.path().extension() == ".h5" || e.path().extension() == ".tmp") std::filesystem::remove(e.path());
  }
  flush();
}

void Results::add_row(const std::vector<double>& row) { state_.rows.push_back(row); }

void Results::flush() {
  const auto& rows = state_.rows;
  h5::write_file_atomically(h5_path(), [&](hid_t f) {
    h5::write_attr(f, "scene_json", prov_.scene_text);
    h5::write_attr(f, "scene_file", prov_.scene_file);
    h5::write_attr(f, "settings_used_json", prov_.settings_json);
    h5::write_attr(f, "granupress_version", kVersion);
    h5::write_attr(f, "git_commit", kGitCommit);
    h5::write_attr(f, "threads", prov_.threads);
    hid_t g = h5::create_group(f, "series");
    std::vector<double> col(rows.size());
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      for (std::size_t r = 0; r < rows.size(); ++r) col[r] = rows[r][c];
      write_dataset(g, columns_[c], col.data(), col.size());
    }
    H5Gclose(g);
    g = h5::create_group(f, "snapshots");
    for (const auto& s : state_.snaps) {
      const std::string k = std::to_string(s.index);
      h5::check(H5Lcreate_external(("snapshots/" + k + ".h5").c_str(), "/", g, k.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                "snapshot link");
    }
    H5Gclose(g);
    if (!summary_values_.empty() || !summary_text_.empty()) {
      g = h5::create_group(f, "summary");
      for (const auto& [k, v] : summary_values_) h5::write_attr(g, k, v);
      for (const auto& [k, v] : summary_text_) h5::write_attr(g, k, v);
      H5Gclose(g);
    }
    g = h5::create_group(f, "run_info");
    h5::write_attr(g, "date_utc", date_);
    for (const auto& [k, v] : run_info_) h5::write_attr(g, k, v);
    H5Gclose(g);
  });
  std::ostringstream csv;
  for (std::size_t i = 0; i < columns_.size(); ++i) csv << (i ? "," : "") << columns_[i];
  csv << "\n" << std::setprecision(10);
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < columns_.size(); ++c) csv << (c ? "," : "") << row[c];
    csv << "\n";
  }
  write_text_file(dir_ + "/series.csv", csv.str());
}

void Results::snapshot(double time, const Particles& p, const std::string& label, const BondList* bonds) {
  SnapInfo info;
  info.index = int(state_.snaps.size());
  info.time = time;
  info.n = p.size();
  info.label = label;
  h5::write_file_atomically(dir_ + "/snapshots/" + std::to_string(info.index) + ".h5", [&](hid_t g) {
    const std::size_t n = p.size();
    // Written in the order particles were created (storage is sorted in space during a run); ids
    // have gaps once particles left the run (a silo's discharge), so rows are ranks of the ids.
    std::vector<std::size_t> slot(n), row(n);
    for (std::size_t k = 0; k < n; ++k) slot[k] = k;
    std::sort(slot.begin(), slot.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
    for (std::size_t q = 0; q < n; ++q) row[slot[q]] = q;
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
    for (std::size_t q = 0; q < n; ++q) sca[q] = p.id[slot[q]];
    write_dataset(g, "id", sca.data(), n, 1);
    if (std::any_of(p.clump.begin(), p.clump.end(), [](int c) { return c >= 0; })) {
      for (std::size_t q = 0; q < n; ++q) sca[q] = p.clump[slot[q]];
      write_dataset(g, "clump", sca.data(), n, 1);
    }
    if (bonds && bonds->size() > 0) {
      std::vector<int> ends;
      for (std::size_t q = 0; q < bonds->size(); ++q)
        if (!bonds->broken[q]) { ends.push_back(int(row[bonds->i[q]])); ends.push_back(int(row[bonds->j[q]])); }
      info.nbonds = ends.size() / 2;
      write_dataset(g, "bonds", ends.data(), info.nbonds, 2);
    }
    h5::write_attr(g, "time_s", time);
    if (!label.empty()) h5::write_attr(g, "label", label);
  });
  state_.snaps.push_back(info);
  write_xdmf();
  flush();
}

void Results::summary(const std::map<std::string, double>& values, const std::map<std::string, std::string>& text) {
  for (const auto& [k, v] : values) summary_values_[k] = v;
  for (const auto& [k, v] : text) summary_text_[k] = v;
  flush();
}

void Results::write_xdmf() const {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
    << "<Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& s : state_.snaps) {
    const std::string g = "snapshots/" + std::to_string(s.index) + ".h5:";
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
  write_text_file(dir_ + "/snapshots.xdmf", x.str());
}

}  // namespace gp
