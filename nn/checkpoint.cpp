// Checkpoint I/O over the HDF5 layer (core/hdf5_io.h). Checkpoint errors name the checkpoint,
// not HDF5's reason, so this file uses the layer's try_ calls and words its own messages.
#include "nn/checkpoint.h"

#include <cstdio>
#include <set>

#include "core/error.h"
#include "core/hdf5_io.h"
#include "nn/gmm.h"

namespace voxgrasp {
namespace {

void write_string_attr(h5::Object& obj, const char* name, const std::string& value, const std::string& path) {
  const h5::AttributeWrite w = obj.try_set_attribute(name, value, h5::StringType::kFixedAscii);
  VG_CHECK(w != h5::AttributeWrite::kNotCreated, "checkpoint " << path << ": cannot create attribute '" << name << "'");
  VG_CHECK(w == h5::AttributeWrite::kDone, "checkpoint " << path << ": cannot write attribute '" << name << "'");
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
    VG_CHECK(seen.insert(e.name).second, "checkpoint " << path << ": tensor '" << e.name << "' appears twice");
  }
  const std::string tmp = path + ".tmp";
  {
    h5::File file = h5::File::try_create(tmp);
    VG_CHECK(file.valid(), "checkpoint " << path << ": cannot create '" << tmp << "'");
    write_string_attr(file, "kind", kind, path);
    write_string_attr(file, "config_yaml", config_yaml, path);
    VG_CHECK(file.try_set_attribute("format_version", kCheckpointFormatVersion) == h5::AttributeWrite::kDone,
             "checkpoint " << path << ": cannot write attribute 'format_version'");
    for (const auto& e : entries) {
      const Shape& s = e.tensor->shape();
      std::vector<std::int64_t> dims;
      for (int i = 0; i < s.ndim(); ++i) dims.push_back(s[i]);
      h5::Dataset ds = file.try_create_fixed_dataset(e.name, h5::DTypeOf<T>::value, dims);
      VG_CHECK(ds.valid(), "checkpoint " << path << ": cannot create dataset '" << e.name << "'");
      if (e.tensor->size() > 0) {
        VG_CHECK(ds.try_write_all(e.tensor->data()),
                 "checkpoint " << path << ": cannot write dataset '" << e.name << "'");
      }
      write_string_attr(ds, "role", e.role, path);
    }
    VG_CHECK(file.try_flush(), "checkpoint " << path << ": cannot flush '" << tmp << "'");
  }
  VG_CHECK(std::rename(tmp.c_str(), path.c_str()) == 0,
           "checkpoint " << path << ": cannot rename '" << tmp << "' into place");
}

h5::File open_file(const std::string& path) {
  h5::File file = h5::File::try_open(path);
  VG_CHECK(file.valid(), "checkpoint " << path << ": not a readable HDF5 file (missing, truncated or corrupt)");
  return file;
}

CheckpointInfo read_info(const h5::File& file, const std::string& path) {
  CheckpointInfo info;
  info.path = path;
  VG_CHECK(file.try_get_attribute("kind", &info.kind),
           "checkpoint " << path << ": no 'kind' attribute (not a voxgrasp checkpoint)");
  file.try_get_attribute("config_yaml", &info.config_yaml);
  VG_CHECK(file.try_get_attribute("format_version", &info.format_version),
           "checkpoint " << path << ": no 'format_version' attribute");
  VG_CHECK(info.format_version >= 1 && info.format_version <= kCheckpointFormatVersion,
           "checkpoint " << path << ": format_version is " << info.format_version << ", this build reads 1.."
                         << kCheckpointFormatVersion);
  const std::int64_t links = file.try_link_count();
  VG_CHECK(links >= 0, "checkpoint " << path << ": cannot list tensors (truncated or corrupt)");
  for (std::int64_t i = 0; i < links; ++i) {
    std::string name;
    VG_CHECK(file.try_link_name(i, &name), "checkpoint " << path << ": cannot read tensor name " << i);
    const h5::Dataset ds = file.try_open_dataset(name);
    VG_CHECK(ds.valid(), "checkpoint " << path << ": '" << name << "' is not a readable dataset");
    std::vector<std::int64_t> dims;
    const int nd = ds.try_shape(&dims) ? static_cast<int>(dims.size()) : -1;
    VG_CHECK(nd >= 0 && nd <= Shape::kMaxDims,
             "checkpoint " << path << ": tensor '" << name << "' has " << nd << " dims");
    std::vector<Index> d(dims.begin(), dims.end());
    std::string role = "parameter";
    ds.try_get_attribute("role", &role);
    info.names.push_back(name);
    info.shapes.push_back(Shape(d));
    info.roles.push_back(role);
  }
  return info;
}

void check_kind(const CheckpointInfo& info, const std::string& expected) {
  VG_CHECK(expected.empty() || info.kind == expected,
           "checkpoint " << info.path << ": kind is '" << info.kind << "', expected '" << expected << "'");
}

template <typename T>
void read_dataset(const h5::File& file, const std::string& path, const std::string& name, Tensor<T>* out) {
  const h5::Dataset ds = file.try_open_dataset(name);
  VG_CHECK(ds.valid(), "checkpoint " << path << ": cannot open tensor '" << name << "'");
  if (out->size() == 0) return;
  VG_CHECK(ds.try_read_all(out->data()),
           "checkpoint " << path << ": cannot read tensor '" << name << "' (truncated or corrupt file)");
}

}  // namespace

CheckpointInfo read_checkpoint_info(const std::string& path) {
  const h5::File file = open_file(path);
  return read_info(file, path);
}

template <typename T>
void save_checkpoint(const std::string& path, const std::string& kind, const std::string& config_yaml,
                     const Module<T>& module) {
  std::vector<Entry<T>> entries;
  for (const Parameter<T>* p : module.parameters()) entries.push_back({p->name, "parameter", &p->value});
  for (const Buffer<T>* b : module.buffers()) entries.push_back({b->name, "buffer", &b->value});
  write_file<T>(path, kind, config_yaml, entries);
}

template <typename T>
CheckpointInfo load_checkpoint(const std::string& path, const std::string& expected_kind, Module<T>& module) {
  const h5::File file = open_file(path);
  CheckpointInfo info = read_info(file, path);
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
    VG_CHECK(it->second == w.second->shape(), "checkpoint " << path << ": tensor '" << w.first << "' has shape "
                                                            << it->second << ", expected " << w.second->shape());
  }
  for (const auto& h : have) {
    VG_CHECK(wanted.count(h.first),
             "checkpoint " << path << ": unexpected tensor '" << h.first << "' (not in the " << info.kind << " model)");
  }
  // Read everything into temporaries first so a failed read leaves the module untouched.
  std::map<std::string, Tensor<T>> values;
  for (const auto& w : wanted) {
    Tensor<T> t(w.second->shape());
    read_dataset<T>(file, path, w.first, &t);
    values.emplace(w.first, std::move(t));
  }
  for (auto& w : wanted) *w.second = std::move(values.at(w.first));
  return info;
}

template <typename T>
void save_tensors(const std::string& path, const std::string& kind, const std::string& config_yaml,
                  const std::map<std::string, Tensor<T>>& tensors, const std::vector<std::string>& buffers) {
  std::set<std::string> buf(buffers.begin(), buffers.end());
  std::vector<Entry<T>> entries;
  for (const auto& kv : tensors)
    entries.push_back({kv.first, buf.count(kv.first) ? "buffer" : "parameter", &kv.second});
  write_file<T>(path, kind, config_yaml, entries);
}

template <typename T>
std::map<std::string, Tensor<T>> load_tensors(const std::string& path, const std::string& expected_kind,
                                              CheckpointInfo* info_out) {
  const h5::File file = open_file(path);
  CheckpointInfo info = read_info(file, path);
  check_kind(info, expected_kind);
  std::map<std::string, Tensor<T>> out;
  for (size_t i = 0; i < info.names.size(); ++i) {
    Tensor<T> t(info.shapes[i]);
    read_dataset<T>(file, path, info.names[i], &t);
    out.emplace(info.names[i], std::move(t));
  }
  if (info_out) *info_out = info;
  return out;
}

namespace {

// gmm's tensors as "<prefix>weights" [K], "<prefix>means" [K, D], "<prefix>covariances" [K, D, D].
void add_gmm_tensors(const Gmm& gmm, const std::string& prefix, std::map<std::string, TensorD>* t) {
  const Index k = gmm.components(), d = gmm.dim();
  TensorD w(Shape{k}), mu(Shape{k, d}), cov(Shape{k, d, d});
  for (Index i = 0; i < k; ++i) {
    w[i] = gmm.weights()[i];
    for (Index j = 0; j < d; ++j) {
      mu[i * d + j] = gmm.means()(i, j);
      for (Index l = 0; l < d; ++l) cov[(i * d + j) * d + l] = gmm.covariances()[i](j, l);
    }
  }
  t->emplace(prefix + "weights", std::move(w));
  t->emplace(prefix + "means", std::move(mu));
  t->emplace(prefix + "covariances", std::move(cov));
}

Gmm gmm_from_tensors(const std::map<std::string, TensorD>& t, const std::string& prefix, const std::string& path) {
  for (const char* name : {"weights", "means", "covariances"})
    VG_CHECK(t.count(prefix + name), "checkpoint " << path << ": missing tensor '" << prefix << name << "'");
  const TensorD& w = t.at(prefix + "weights");
  const TensorD& mu = t.at(prefix + "means");
  const TensorD& cov = t.at(prefix + "covariances");
  VG_CHECK(w.ndim() == 1,
           "checkpoint " << path << ": tensor '" << prefix << "weights' has shape " << w.shape() << ", expected [K]");
  const Index k = w.dim(0);
  VG_CHECK(mu.ndim() == 2 && mu.dim(0) == k, "checkpoint " << path << ": tensor '" << prefix << "means' has shape "
                                                           << mu.shape() << ", expected [" << k << ",D]");
  const Index d = mu.dim(1);
  VG_CHECK(cov.shape() == Shape({k, d, d}), "checkpoint " << path << ": tensor '" << prefix << "covariances' has shape "
                                                          << cov.shape() << ", expected " << Shape({k, d, d}));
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

constexpr const char* kGmmTypePrefixes[] = {"side.", "overhead."};

}  // namespace

void save_gmm(const std::string& path, const Gmm& gmm, const std::string& config_yaml) {
  VG_CHECK(!gmm.empty(), "checkpoint " << path << ": cannot save an empty gmm");
  std::map<std::string, TensorD> t;
  add_gmm_tensors(gmm, "", &t);
  save_tensors<double>(path, "gmm", config_yaml, t);
}

Gmm load_gmm(const std::string& path) {
  auto t = load_tensors<double>(path, "gmm");
  VG_CHECK(t.count("weights") || !t.count("side.weights"),
           "checkpoint " << path
                         << ": a gmm of grasp vector version 2 (one mixture per grasp type); read it with "
                            "load_grasp_gmm");
  return gmm_from_tensors(t, "", path);
}

void save_grasp_gmm(const std::string& path, const GraspGmm& gmm, const std::string& config_yaml) {
  VG_CHECK(gmm.mixtures.size() == (gmm.grasp_vector_version >= 2 ? 2u : 1u),
           "checkpoint " << path << ": " << gmm.mixtures.size() << " mixtures for grasp vector version "
                         << gmm.grasp_vector_version);
  for (const Gmm& g : gmm.mixtures) VG_CHECK(!g.empty(), "checkpoint " << path << ": cannot save an empty gmm");
  std::map<std::string, TensorD> t;
  if (gmm.grasp_vector_version < 2) {
    add_gmm_tensors(gmm.mixtures[0], "", &t);
  } else {
    for (size_t i = 0; i < 2; ++i) add_gmm_tensors(gmm.mixtures[i], kGmmTypePrefixes[i], &t);
  }
  save_tensors<double>(path, "gmm", config_yaml, t);
}

GraspGmm load_grasp_gmm(const std::string& path) {
  auto t = load_tensors<double>(path, "gmm");
  GraspGmm g;
  if (t.count("weights")) {
    g.grasp_vector_version = 1;
    g.mixtures.push_back(gmm_from_tensors(t, "", path));
    return g;
  }
  g.grasp_vector_version = 2;
  for (const char* prefix : kGmmTypePrefixes) g.mixtures.push_back(gmm_from_tensors(t, prefix, path));
  VG_CHECK(g.mixtures[0].dim() == g.mixtures[1].dim(), "checkpoint " << path << ": the side mixture is "
                                                                     << g.mixtures[0].dim() << "-D, the overhead one "
                                                                     << g.mixtures[1].dim() << "-D");
  return g;
}

#define VG_NN_CHECKPOINT(T)                                                                                       \
  template void save_checkpoint<T>(const std::string&, const std::string&, const std::string&, const Module<T>&); \
  template CheckpointInfo load_checkpoint<T>(const std::string&, const std::string&, Module<T>&);                 \
  template void save_tensors<T>(const std::string&, const std::string&, const std::string&,                       \
                                const std::map<std::string, Tensor<T>>&, const std::vector<std::string>&);        \
  template std::map<std::string, Tensor<T>> load_tensors<T>(const std::string&, const std::string&, CheckpointInfo*);
VG_NN_CHECKPOINT(float)
VG_NN_CHECKPOINT(double)
#undef VG_NN_CHECKPOINT

}  // namespace voxgrasp
