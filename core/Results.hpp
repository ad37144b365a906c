// Results: the run's output folder. results.h5 (/series columns, /snapshots/<k>, /summary, provenance
// attributes), series.csv and snapshots.xdmf (ParaView). The HDF5 file is opened, appended and closed
// at every flush, so a kill between flushes leaves a readable file with everything flushed so far.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "core/Bonds.hpp"
#include "core/Particles.hpp"

namespace gp {

class Results {
 public:
  // Creates DIR (if needed) and a fresh results.h5 with the provenance attributes.
  Results(const std::string& dir, const std::vector<std::string>& columns, const std::string& scene_text,
          const std::string& scene_file, int threads);

  void add_row(const std::vector<double>& row);  // one value per column, kept until flush()
  // Writes a snapshot group /snapshots/<k> (and flushes the series).
  // With bonds, the intact ones are written too (particle ids, N x 2) and shown as lines in XDMF.
  void snapshot(double time, const Particles& p, const std::string& label = "", const BondList* bonds = nullptr);
  void flush();
  // Writes scalar values into /summary (attributes) and flushes.
  void summary(const std::map<std::string, double>& values, const std::map<std::string, std::string>& text = {});

  const std::string& dir() const { return dir_; }
  std::string h5_path() const { return dir_ + "/results.h5"; }
  const std::vector<std::vector<double>>& rows() const { return all_rows_; }
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  void write_xdmf() const;
  std::string dir_;
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> all_rows_;
  std::size_t flushed_rows_ = 0;
  struct SnapInfo { int index; double time; std::size_t n; std::size_t nbonds; };
  std::vector<SnapInfo> snaps_;
};

}  // namespace gp
