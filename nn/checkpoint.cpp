// Checkpoint I/O over the HDF5 C API.
#include "nn/checkpoint.h"

#include <hdf5.h>

#include <cstdio>
#include <set>
#include <type_traits>

#include "core/error.h"
#include "nn/gmm.h"

namespace voxgrasp {
namespace {

// Silences HDF5's own error printing for a scope (we report our own one-line errors).
class QuietHdf5 {
 public:
  QuietHdf5() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// An HDF5 identifier closed with `close` at scope exit.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer close) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  Closer close_;
};

template <typename T>
hid_t native_type() {
  return std::is_same<T, float>::value ? H5T_NATIVE_FLOAT : H5T_NATIVE_DOUBLE;
}
template <typename T>
hid_t file_type() {
  return std::is_same<T, float>::value ? H5T_IEEE_F32LE : H5T_IEEE_F64LE;
}

void write_string_attr(hid_t obj, const char* name, const std::string& value,
                       const std::string& path) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), std::max<size_t>(value.size(), 1));
  H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  VG_CHECK(attr.ok(), "checkpoint " << path << ": cannot create attribute '" << name << "'");
  std::string buf = value.empty() ? std::string(1, '\0') : value;
  VG_CHECK(H5Awrite(attr.get(), type.get(), buf.data()) >= 0,
           "checkpoint " << path << ": cannot write attribute '" << name << "'");
}

void write_int_attr(hid_t obj, const char* name, int value, const std::string& path) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(obj, name, H5T_STD_I32LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose);
  VG_CHECK(attr.ok() && H5Awrite(attr.get(), H5T_NATIVE_INT, &value) >= 0,
           "checkpoint " << path << ": cannot write attribute '" << name << "'");
}

// Reads a string attribute (fixed or variable length); false when absent or unreadable.
bool read_string_attr(hid_t obj, const char* name, std::string* out) {
  if (H5Aexists(obj, name) <= 0) return false;
  Handle attr(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  if (!attr.ok()) return false;
  Handle type(H5Aget_type(attr.get()), H5Tclose);
  if (!type.ok() || H5Tget_class(type.get()) != H5T_STRING) return false;
  if (H5Tis_variable_str(type.get()) > 0) {
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), H5T_VARIABLE);
    char* s = nullptr;
    if (H5Aread(attr.get(), mem.get(), &s) < 0) return false;
    *out = s ? s : "";
    Handle space(H5Aget_space(attr.get()), H5Sclose);
    H5Dvlen_reclaim(mem.get(), space.get(), H5P_DEFAULT, &s);
    return true;
  }
  const size_t n = H5Tget_size(type.get());
  std::string buf(n, '\0');
  Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mem.get(), n);
  H5Tset_strpad(mem.get(), H5T_STR_NULLPAD);
  if (H5Aread(attr.get(), mem.get(), &buf[0]) < 0) return false;
  const size_t end = buf.find('\0');
  *out = end == std::string::npos ? buf : buf.substr(0, end);
  return true;
}

bool read_int_attr(hid_t obj, const char* name, int* out) {
  if (H5Aexists(obj, name) <= 0) return false;
  Handle attr(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  return attr.ok() && H5Aread(attr.get(), H5T_NATIVE_INT, out) >= 0;
}

// A tensor to write: name, role and a pointer to its values.
template <typename T>
struct Entry {
  std::string name;
  const char* role;
  const Tensor<T>* tensor;
};

template <typename T>
void write_file(const std::string& path, const std::string& kind, const std::string& config_yaml,
                const std::vector<Entry<T>>& entries) {
  VG_CHECK(!kind.empty(), "checkpoint " << path << ": empty kind");
  std::set<std::string> seen;
  for (const auto& e : entries) {
    VG_CHECK(!e.name.empty() && e.name.find('/') == std::string::npos,
             "checkpoint " << path << ": tensor name '" << e.name << "' is empty or has '/'");
    VG_CHECK(seen.insert(e.name).second,
             "checkpoint " << path << ": tensor '" << e.name << "' appears twice");
  }
  QuietHdf5 quiet;
  const std::string tmp = path + ".tmp";
  {
    Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    VG_CHECK(file.ok(), "checkpoint " << path << ": cannot create '" << tmp << "'");
    write_string_attr(file.get(), "kind", kind, path);
    write_string_attr(file.get(), "config_yaml", config_yaml, path);
    write_int_attr(file.get(), "format_version", kCheckpointFormatVersion, path);
    for (const auto& e : entries) {
      const Shape& s = e.tensor->shape();
      std::vector<hsize_t> dims;
      for (int i = 0; i < s.ndim(); ++i) dims.push_back(static_cast<hsize_t>(s[i]));
      Handle space(s.ndim() == 0 ? H5Screate(H5S_SCALAR)
                                 : H5Screate_simple(s.ndim(), dims.data(), nullptr),
                   H5Sclose);
      Handle ds(H5Dcreate2(file.get(), e.name.c_str(), file_type<T>(), space.get(), H5P_DEFAULT,
                           H5P_DEFAULT, H5P_DEFAULT),
                H5Dclose);
      VG_CHECK(ds.ok(), "checkpoint " << path << ": cannot create dataset '" << e.name << "'");
      if (e.tensor->size() > 0) {
        VG_CHECK(H5Dwrite(ds.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT,
                          e.tensor->data()) >= 0,
                 "checkpoint " << path << ": cannot write dataset '" << e.name << "'");
      }
      write_string_attr(ds.get(), "role", e.role, path);
    }
    VG_CHECK(H5Fflush(file.get(), H5F_SCOPE_GLOBAL) >= 0,
             "checkpoint " << path << ": cannot flush '" << tmp << "'");
  }
  VG_CHECK(std::rename(tmp.c_str(), path.c_str()) == 0,
           "checkpoint " << path << ": cannot rename '" << tmp << "' into place");
}

CheckpointInfo read_info(hid_t file, const std::string& path) {
  CheckpointInfo info;
  info.path = path;
  VG_CHECK(read_string_attr(file, "kind", &info.kind),
           "checkpoint " << path << ": no 'kind' attribute (not a voxgrasp checkpoint)");
  read_string_attr(file, "config_yaml", &info.config_yaml);
  VG_CHECK(read_int_attr(file, "format_version", &info.format_version),
           "checkpoint " << path << ": no 'format_version' attribute");
  VG_CHECK(info.format_version >= 1 && info.format_version <= kCheckpointFormatVersion,
           "checkpoint " << path << ": format_version is " << info.format_version
                         << ", this build reads 1.." << kCheckpointFormatVersion);
  H5G_info_t ginfo;
  VG_CHECK(H5Gget_info(file, &ginfo) >= 0,
           "checkpoint " << path << ": cannot list tensors (truncated or corrupt)");
  for (hsize_t i = 0; i < ginfo.nlinks; ++i) {
    const ssize_t len = H5Lget_name_by_idx(file, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0,
                                           H5P_DEFAULT);
    VG_CHECK(len >= 0, "checkpoint " << path << ": cannot read tensor name " << i);
    std::string name(static_cast<size_t>(len) + 1, '\0');
    H5Lget_name_by_idx(file, ".", H5_INDEX_NAME, H5_ITER_INC, i, &name[0], name.size(),
                       H5P_DEFAULT);
    name.resize(static_cast<size_t>(len));
    Handle ds(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
    VG_CHECK(ds.ok(), "checkpoint " << path << ": '" << name << "' is not a readable dataset");
    Handle space(H5Dget_space(ds.get()), H5Sclose);
    const int nd = H5Sget_simple_extent_ndims(space.get());
    VG_CHECK(nd >= 0 && nd <= Shape::kMaxDims,
             "checkpoint " << path << ": tensor '" << name << "' has " << nd << " dims");
    std::vector<hsize_t> dims(static_cast<size_t>(nd));
    if (nd > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
    std::vector<Index> d(dims.begin(), dims.end());
    std::string role = "parameter";
    read_string_attr(ds.get(), "role", &role);
    info.names.push_back(name);
    info.shapes.push_back(Shape(d));
    info.roles.push_back(role);
  }
  return info;
}

void check_kind(const CheckpointInfo& info, const std::string& expected) {
  VG_CHECK(expected.empty() || info.kind == expected,
           "checkpoint " << info.path << ": kind is '" << info.kind << "', expected '" << expected
                         << "'");
}

template <typename T>
void read_dataset(hid_t file, const std::string& path, const std::string& name, Tensor<T>* out) {
  Handle ds(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
  VG_CHECK(ds.ok(), "checkpoint " << path << ": cannot open tensor '" << name << "'");
  if (out->size() == 0) return;
  VG_CHECK(H5Dread(ds.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out->data()) >= 0,
           "checkpoint " << path << ": cannot read tensor '" << name
                         << "' (truncated or corrupt file)");
}

}  // namespace

CheckpointInfo read_checkpoint_info(const std::string& path) {
  QuietHdf5 quiet;
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  VG_CHECK(file.ok(),
           "checkpoint " << path << ": not a readable HDF5 file (missing, truncated or corrupt)");
  return read_info(file.get(), path);
}

template <typename T>
void save_checkpoint(const std::string& path, const std::string& kind,
                     const std::string& config_yaml, const Module<T>& module) {
  std::vector<Entry<T>> entries;
  for (const Parameter<T>* p : module.parameters()) entries.push_back({p->name, "parameter", &p->value});
  for (const Buffer<T>* b : module.buffers()) entries.push_back({b->name, "buffer", &b->value});
  write_file<T>(path, kind, config_yaml, entries);
}

template <typename T>
CheckpointInfo load_checkpoint(const std::string& path, const std::string& expected_kind,
                               Module<T>& module) {
  QuietHdf5 quiet;
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  VG_CHECK(file.ok(),
           "checkpoint " << path << ": not a readable HDF5 file (missing, truncated or corrupt)");
  CheckpointInfo info = read_info(file.get(), path);
  check_kind(info, expected_kind);
  // Everything the module expects, by name.
  std::map<std::string, Tensor<T>*> wanted;
  for (Parameter<T>* p : module.parameters()) wanted[p->name] = &p->value;
  for (Buffer<T>* b : module.buffers()) wanted[b->name] = &b->value;
  std::map<std::string, Shape> have;
  for (size_t i = 0; i < info.names.size(); ++i) have[info.names[i]] = info.shapes[i];
  for (const auto& w : wanted) {
    auto it = have.find(w.first);
    VG_CHECK(it != have.end(), "checkpoint " << path << ": missing tensor '" << w.first << "'");
    VG_CHECK(it->second == w.second->shape(),
             "checkpoint " << path << ": tensor '" << w.first << "' has shape " << it->second
                           << ", expected " << w.second->shape());
  }
  for (const auto& h : have) {
    VG_CHECK(wanted.count(h.first), "checkpoint " << path << ": unexpected tensor '" << h.first
                                                  << "' (not in the " << info.kind << " model)");
  }
  // Read everything into temporaries first so a failed read leaves the module untouched.
  std::map<std::string, Tensor<T>> values;
  for (const auto& w : wanted) {
    Tensor<T> t(w.second->shape());
    read_dataset<T>(file.get(), path, w.first, &t);
    values.emplace(w.first, std::move(t));
  }
  for (auto& w : wanted) *w.second = std::move(values.at(w.first));
  return info;
}

template <typename T>
void save_tensors(const std::string& path, const std::string& kind,
                  const std::string& config_yaml, const std::map<std::string, Tensor<T>>& tensors,
                  const std::vector<std::string>& buffers) {
  std::set<std::string> buf(buffers.begin(), buffers.end());
  std::vector<Entry<T>> entries;
  for (const auto& kv : tensors)
    entries.push_back({kv.first, buf.count(kv.first) ? "buffer" : "parameter", &kv.second});
  write_file<T>(path, kind, config_yaml, entries);
}

template <typename T>
std::map<std::string, Tensor<T>> load_tensors(const std::string& path,
                                              const std::string& expected_kind,
                                              CheckpointInfo* info_out) {
  QuietHdf5 quiet;
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  VG_CHECK(file.ok(),
           "checkpoint " << path << ": not a readable HDF5 file (missing, truncated or corrupt)");
  CheckpointInfo info = read_info(file.get(), path);
  check_kind(info, expected_kind);
  std::map<std::string, Tensor<T>> out;
  for (size_t i = 0; i < info.names.size(); ++i) {
    Tensor<T> t(info.shapes[i]);
    read_dataset<T>(file.get(), path, info.names[i], &t);
    out.emplace(info.names[i], std::move(t));
  }
  if (info_out) *info_out = info;
  return out;
}

void save_gmm(const std::string& path, const Gmm& gmm, const std::string& config_yaml) {
  VG_CHECK(!gmm.empty(), "checkpoint " << path << ": cannot save an empty gmm");
  const Index k = gmm.components(), d = gmm.dim();
  std::map<std::string, TensorD> t;
  TensorD w(Shape{k}), mu(Shape{k, d}), cov(Shape{k, d, d});
  for (Index i = 0; i < k; ++i) {
    w[i] = gmm.weights()[i];
    for (Index j = 0; j < d; ++j) {
      mu[i * d + j] = gmm.means()(i, j);
      for (Index l = 0; l < d; ++l) cov[(i * d + j) * d + l] = gmm.covariances()[i](j, l);
    }
  }
  t.emplace("weights", std::move(w));
  t.emplace("means", std::move(mu));
  t.emplace("covariances", std::move(cov));
  save_tensors<double>(path, "gmm", config_yaml, t);
}

Gmm load_gmm(const std::string& path) {
  auto t = load_tensors<double>(path, "gmm");
  for (const char* name : {"weights", "means", "covariances"})
    VG_CHECK(t.count(name), "checkpoint " << path << ": missing tensor '" << name << "'");
  const TensorD& w = t.at("weights");
  const TensorD& mu = t.at("means");
  const TensorD& cov = t.at("covariances");
  VG_CHECK(w.ndim() == 1, "checkpoint " << path << ": tensor 'weights' has shape " << w.shape()
                                        << ", expected [K]");
  const Index k = w.dim(0);
  VG_CHECK(mu.ndim() == 2 && mu.dim(0) == k,
           "checkpoint " << path << ": tensor 'means' has shape " << mu.shape() << ", expected ["
                         << k << ",D]");
  const Index d = mu.dim(1);
  VG_CHECK(cov.shape() == Shape({k, d, d}),
           "checkpoint " << path << ": tensor 'covariances' has shape " << cov.shape()
                         << ", expected " << Shape({k, d, d}));
  Eigen::VectorXd weights(k);
  Eigen::MatrixXd means(k, d);
  std::vector<Eigen::MatrixXd> covs(static_cast<size_t>(k), Eigen::MatrixXd(d, d));
  for (Index i = 0; i < k; ++i) {
    weights[i] = w[i];
    for (Index j = 0; j < d; ++j) {
      means(i, j) = mu[i * d + j];
      for (Index l = 0; l < d; ++l) covs[i](j, l) = cov[(i * d + j) * d + l];
    }
  }
  return Gmm(weights, means, covs);
}

#define VG_NN_CHECKPOINT(T)                                                                    \
  template void save_checkpoint<T>(const std::string&, const std::string&, const std::string&, \
                                   const Module<T>&);                                          \
  template CheckpointInfo load_checkpoint<T>(const std::string&, const std::string&,           \
                                             Module<T>&);                                      \
  template void save_tensors<T>(const std::string&, const std::string&, const std::string&,    \
                                const std::map<std::string, Tensor<T>>&,                       \
                                const std::vector<std::string>&);                              \
  template std::map<std::string, Tensor<T>> load_tensors<T>(                                   \
      const std::string&, const std::string&, CheckpointInfo*);
VG_NN_CHECKPOINT(float)
VG_NN_CHECKPOINT(double)
#undef VG_NN_CHECKPOINT

}  // namespace voxgrasp
