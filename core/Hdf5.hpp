// Hdf5: the few HDF5 C-API helpers granupress's files share (results, granule templates).
// Every failure throws std::runtime_error naming what failed.
#pragma once
#include <hdf5.h>

#include <string>

namespace gp::h5 {

void check(herr_t e, const char* what);
void write_attr(hid_t obj, const std::string& name, const std::string& value);  // replaces an existing one
void write_attr(hid_t obj, const std::string& name, double value);
std::string read_attr(hid_t obj, const std::string& name);  // "" when absent
// A 1-D (cols == 1) or rows x cols dataset of doubles or ints.
void write_dataset(hid_t loc, const std::string& name, const double* data, hsize_t rows, hsize_t cols = 1);
void write_dataset(hid_t loc, const std::string& name, const int* data, hsize_t rows, hsize_t cols = 1);

}  // namespace gp::h5
