#include "core/Hdf5.hpp"

#include <algorithm>
#include <stdexcept>

namespace gp::h5 {

void check(herr_t e, const char* what) {
  if (e < 0) throw std::runtime_error(std::string("HDF5 error: ") + what);
}

void write_attr(hid_t obj, const std::string& name, const std::string& value) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, std::max<std::size_t>(value.size(), 1));
  H5Tset_strpad(type, H5T_STR_NULLTERM);
  hid_t space = H5Screate(H5S_SCALAR);
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  hid_t a = H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  check(H5Awrite(a, type, value.c_str()), "attribute write");
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
}

void write_attr(hid_t obj, const std::string& name, double value) {
  hid_t space = H5Screate(H5S_SCALAR);
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  hid_t a = H5Acreate2(obj, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
  check(H5Awrite(a, H5T_NATIVE_DOUBLE, &value), "attribute write");
  H5Aclose(a);
  H5Sclose(space);
}

std::string read_attr(hid_t obj, const std::string& name) {
  if (H5Aexists(obj, name.c_str()) <= 0) return "";
  hid_t a = H5Aopen(obj, name.c_str(), H5P_DEFAULT);
  hid_t type = H5Aget_type(a);
  std::string v(H5Tget_size(type), '\0');
  H5Aread(a, type, v.data());
  H5Tclose(type);
  H5Aclose(a);
  while (!v.empty() && v.back() == '\0') v.pop_back();
  return v;
}

namespace {
void write_any(hid_t loc, const std::string& name, hid_t type, const void* data, hsize_t rows, hsize_t cols) {
  hsize_t dims[2] = {rows, cols};
  hid_t space = H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr);
  hid_t d = H5Dcreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (d < 0) throw std::runtime_error("HDF5: cannot create dataset " + name);
  if (rows > 0) check(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "dataset write");
  H5Dclose(d);
  H5Sclose(space);
}
}  // namespace

void write_dataset(hid_t loc, const std::string& name, const double* data, hsize_t rows, hsize_t cols) {
  write_any(loc, name, H5T_NATIVE_DOUBLE, data, rows, cols);
}
void write_dataset(hid_t loc, const std::string& name, const int* data, hsize_t rows, hsize_t cols) {
  write_any(loc, name, H5T_NATIVE_INT, data, rows, cols);
}

}  // namespace gp::h5
