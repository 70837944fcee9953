// What the HDF5 layer's .cpp files share (hdf5_io.cpp, hdf5_upgrade.cpp): a scope that silences
// HDF5's error printing, HDF5's reason for the last failure, the in-memory element types, and a
// handle closed at scope exit.
// Includes <hdf5.h>: for core's HDF5 .cpp files only, never a public header.
#pragma once

#include <hdf5.h>

#include "core/hdf5_io.h"

#include <algorithm>
#include <string>
#include <vector>

namespace voxgrasp::h5::detail {

// Silences HDF5's printing of its error stack (we report errors ourselves) for a scope and restores
// the caller's handler at its end. H5Eget_auto2 clears the error stack: construct it before the
// HDF5 calls whose failure reason() reads, never between such a call and reason().
class QuietErrors {
 public:
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

inline herr_t collect_error(unsigned, const H5E_error2_t* err, void* data) {
  auto* out = static_cast<std::vector<std::string>*>(data);
  if (err->desc && *err->desc) {
    std::string desc = err->desc;  // some hold newlines (the file driver's); one line each
    std::replace(desc.begin(), desc.end(), '\n', ' ');
    out->push_back(desc);
  }
  return 0;
}

// HDF5's reason for the last failure: the innermost two descriptions of its error stack.
inline std::string reason() {
  std::vector<std::string> descs;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect_error, &descs);
  H5Eclear2(H5E_DEFAULT);
  if (descs.empty()) return "unknown HDF5 error";
  std::string r = descs[0];
  if (descs.size() > 1 && descs[1] != descs[0]) r = descs[1] + ": " + r;
  return r;
}

// HDF5's in-memory type for our element type.
inline hid_t native_type(DType t) {
  switch (t) {
    case DType::kUInt8: return H5T_NATIVE_UINT8;
    case DType::kInt32: return H5T_NATIVE_INT32;
    case DType::kInt64: return H5T_NATIVE_INT64;
    case DType::kFloat32: return H5T_NATIVE_FLOAT;
    case DType::kFloat64: return H5T_NATIVE_DOUBLE;
  }
  return H5T_NATIVE_UINT8;
}

// Closes an HDF5 handle of any kind at scope exit.
struct Handle {
  hid_t id;
  explicit Handle(hid_t i = -1) : id(i) {}
  ~Handle() {
    if (id < 0) return;
    switch (H5Iget_type(id)) {
      case H5I_FILE: H5Fclose(id); break;
      case H5I_DATASPACE: H5Sclose(id); break;
      case H5I_DATATYPE: H5Tclose(id); break;
      case H5I_GENPROP_LST: H5Pclose(id); break;
      case H5I_ATTR: H5Aclose(id); break;
      case H5I_DATASET: H5Dclose(id); break;
      case H5I_GROUP: H5Gclose(id); break;
      default: break;
    }
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  operator hid_t() const { return id; }
};

}  // namespace voxgrasp::h5::detail
