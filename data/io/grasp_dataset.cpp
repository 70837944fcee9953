// grasps.h5 writer and reader over core/hdf5_io.h.
#include "data/io/grasp_dataset.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "core/error.h"
#include "core/hdf5_io.h"
#include "core/version.h"
#include "data/io/object_identity.h"
#include "data/io/object_views.h"

namespace voxgrasp {
namespace {

constexpr const char* kFormat = "voxgrasp.grasps/1";
constexpr int kOutcomes = 5;  // GraspOutcome values 0..4 (data/sim/grasp_simulator.h)

std::string shape_str(const std::vector<std::int64_t>& s) {
  std::ostringstream os;
  os << "[";
  for (size_t i = 0; i < s.size(); ++i) os << (i ? "," : "") << s[i];
  os << "]";
  return os.str();
}

h5::Dataset open_checked(const h5::File& f, const std::string& name, const std::vector<std::int64_t>& row_shape) {
  VG_CHECK(f.has_dataset(name), f.path() << " has no dataset '" << name
                                         << "' (not a grasp set: expected voxels, size, config, "
                                            "label, type, quality, object, scene)");
  h5::Dataset d = f.dataset(name);
  VG_CHECK(d.row_shape() == row_shape, f.path() << ": dataset '" << name << "' has row shape "
                                                << shape_str(d.row_shape()) << ", expected " << shape_str(row_shape));
  return d;
}

// The grid size G of the file's voxels [N, G, G, G].
h5::Dataset open_voxels(const h5::File& f) {
  VG_CHECK(f.has_dataset("voxels"), f.path() << " has no dataset 'voxels' (not a grasp set: expected "
                                                "voxels, size, config, label, type, quality, object, "
                                                "scene)");
  h5::Dataset vox = f.dataset("voxels");
  const auto& vs = vox.row_shape();
  VG_CHECK(vs.size() == 3 && vs[0] == vs[1] && vs[1] == vs[2] && vs[0] > 0,
           f.path() << ": dataset 'voxels' has row shape " << shape_str(vs) << ", expected [G,G,G]");
  return vox;
}

// Every dataset of a grasp file, checked; `outcome` left invalid when the file has none.
struct Columns {
  h5::Dataset voxels, size, config, label, type, quality, object, outcome, scene;
  int grid = 32;

  explicit Columns(const h5::File& f) {
    voxels = open_voxels(f);
    grid = static_cast<int>(voxels.row_shape()[0]);
    size = open_checked(f, "size", {3});
    config = open_checked(f, "config", {kGraspConfigDim});
    label = open_checked(f, "label", {});
    type = open_checked(f, "type", {});
    quality = open_checked(f, "quality", {});
    object = open_checked(f, "object", {});
    if (f.has_dataset("outcome")) outcome = open_checked(f, "outcome", {});
    scene = open_checked(f, "scene", {});
  }
  std::vector<h5::Dataset*> all() {
    std::vector<h5::Dataset*> v{&voxels, &size, &config, &label, &type, &quality, &object};
    if (outcome.valid()) v.push_back(&outcome);
    v.push_back(&scene);
    return v;
  }
  // Complete rows: the shortest dataset (rows appended last may be missing after an interruption).
  std::int64_t complete_rows() {
    std::int64_t n = voxels.rows();
    for (const h5::Dataset* d : all()) n = std::min(n, d->rows());
    return n;
  }
};

// Which columns read_columns reads besides label, type, object, outcome and scene.
enum class Read { kAll, kAllButGrids, kLabelsOnly };

// Reads rows [start, start + n) (n < 0: all complete rows) of the per-row columns of `c` that
// `what` names and checks their values.
// The file's grasp vector version: the attribute, or 1 for files from before it was recorded.
int stored_grasp_vector_version(const h5::File& f) {
  if (!f.has_attribute("grasp_vector_version")) return 1;
  const std::int64_t v = f.attribute_int("grasp_vector_version");
  VG_CHECK(v == 1 || v == 2, f.path() << ": attribute grasp_vector_version is " << v << ", expected 1 or 2");
  return static_cast<int>(v);
}

GraspSet read_columns(const h5::File& f, Columns& c, Read what, std::int64_t start = 0, std::int64_t n = -1) {
  GraspSet s;
  s.grasp_vector_version = stored_grasp_vector_version(f);
  s.grid = c.grid;
  const std::int64_t complete = c.complete_rows();
  if (n < 0) n = complete - start;
  VG_CHECK(start >= 0 && n >= 0 && start + n <= complete,
           f.path() << ": rows [" << start << ", " << start + n << ") outside the " << complete << " complete rows");
  s.rows = n;
  if (what == Read::kAll) s.voxels = c.voxels.read<std::uint8_t>(start, n);
  if (what != Read::kLabelsOnly) {
    s.size = c.size.read<float>(start, n);
    s.config = c.config.read<float>(start, n);
    s.quality = c.quality.read<float>(start, n);
  }
  s.label = c.label.read<std::uint8_t>(start, n);
  s.type = c.type.read<std::int32_t>(start, n);
  s.object = c.object.read<std::int32_t>(start, n);
  if (c.outcome.valid()) s.outcome = c.outcome.read<std::uint8_t>(start, n);
  s.scene = c.scene.read<std::int64_t>(start, n);
  for (std::int64_t i = 0; i < n; ++i) {
    VG_CHECK(s.label[i] <= 1, f.path() << ": label[" << i << "] is " << int(s.label[i]) << ", expected 0 or 1");
    VG_CHECK(s.type[i] == 0 || s.type[i] == 1,
             f.path() << ": type[" << i << "] is " << s.type[i] << ", expected 0 (side) or 1 (overhead)");
    if (!s.outcome.empty()) {
      VG_CHECK(s.outcome[i] < kOutcomes,
               f.path() << ": outcome[" << i << "] is " << int(s.outcome[i]) << ", expected 0 (held) .. 4 (pushed)");
      VG_CHECK((s.outcome[i] == 0) == (s.label[i] == 1), f.path() << ": outcome[" << i << "] is " << int(s.outcome[i])
                                                                  << " but label[" << i << "] is " << int(s.label[i])
                                                                  << " (label 1 is outcome 0, held)");
    }
  }
  return s;
}

// "shard 1 of 4" or "not a shard" (count 0).
std::string shard_name(int index, int count) {
  return count > 0 ? "shard " + std::to_string(index) + " of " + std::to_string(count) : "not a shard";
}

GraspSetMeta read_meta(const h5::File& f) {
  GraspSetMeta m;
  if (f.has_dataset("object_names")) m.object_names = f.read_strings("object_names");
  read_identity_datasets(f, m.object_names.size(), &m.object_sha256, &m.object_scale, &m.object_source);
  if (f.has_attribute("seed")) m.seed = static_cast<std::uint64_t>(f.attribute_int("seed"));
  if (f.has_attribute("views_per_object")) m.views_per_object = f.attribute_int("views_per_object");
  m.object_views = read_object_views(f, m.object_names.size());
  if (f.has_attribute("grasps_per_view")) m.grasps_per_view = f.attribute_int("grasps_per_view");
  if (f.has_attribute("hand")) m.hand = f.attribute_string("hand");
  if (f.has_attribute("hand_yaml")) m.hand_yaml = f.attribute_string("hand_yaml");
  if (f.has_attribute("simulator")) m.simulator_yaml = f.attribute_string("simulator");
  if (f.has_attribute("config")) m.config_yaml = f.attribute_string("config");
  if (f.has_attribute("proposals")) m.proposals_yaml = f.attribute_string("proposals");
  if (f.has_attribute("version")) m.version = f.attribute_string("version");
  m.grasp_vector_version = stored_grasp_vector_version(f);
  if (f.has_attribute("canonical_rotations")) m.canonical_rotations = f.attribute_string("canonical_rotations");
  if (f.has_dataset("voxels")) m.grid = static_cast<int>(open_voxels(f).row_shape()[0]);
  m.with_outcome = f.has_dataset("outcome");
  if (f.has_attribute("shard_count")) m.shard_count = static_cast<int>(f.attribute_int("shard_count"));
  if (f.has_attribute("shard_index")) m.shard_index = static_cast<int>(f.attribute_int("shard_index"));
  if (f.has_attribute("shard_complete")) m.shard_complete = f.attribute_int("shard_complete") != 0;
  if (f.has_attribute("wide_objects")) {
    std::istringstream names(f.attribute_string("wide_objects"));
    for (std::string line; std::getline(names, line);)
      if (!line.empty()) m.wide_objects.push_back(line);
  }
  return m;
}

}  // namespace

GraspSet read_grasp_set(const std::string& path) {
  h5::File f = h5::File::open(path, h5::File::Mode::kRead);
  Columns c(f);
  return read_columns(f, c, Read::kAll);
}

GraspSet read_grasp_set_rows(const std::string& path, std::int64_t start, std::int64_t count) {
  h5::File f = h5::File::open(path, h5::File::Mode::kRead);
  Columns c(f);
  return read_columns(f, c, Read::kAll, start, count);
}

GraspSet read_grasp_set_without_grids(const std::string& path) {
  h5::File f = h5::File::open(path, h5::File::Mode::kRead);
  Columns c(f);
  return read_columns(f, c, Read::kAllButGrids);
}

GraspSet read_grasp_labels(const std::string& path) {
  h5::File f = h5::File::open(path, h5::File::Mode::kRead);
  Columns c(f);
  return read_columns(f, c, Read::kLabelsOnly);
}

struct GraspGridReader::Impl {
  h5::File file;
  h5::Dataset voxels;
  int grid = 32;
  std::int64_t rows = 0;
};

GraspGridReader::GraspGridReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->file = h5::File::open(path, h5::File::Mode::kRead);
  Columns c(impl_->file);
  impl_->grid = c.grid;
  impl_->rows = c.complete_rows();
  impl_->voxels = std::move(c.voxels);
}

GraspGridReader::~GraspGridReader() = default;
GraspGridReader::GraspGridReader(GraspGridReader&&) noexcept = default;
GraspGridReader& GraspGridReader::operator=(GraspGridReader&&) noexcept = default;

int GraspGridReader::grid() const { return impl_->grid; }
std::int64_t GraspGridReader::rows() const { return impl_->rows; }

void GraspGridReader::read(std::int64_t start, std::int64_t count, std::uint8_t* out) const {
  VG_CHECK(start >= 0 && count >= 0 && start + count <= impl_->rows,
           impl_->file.path() << ": grids [" << start << ", " << start + count << ") outside the " << impl_->rows
                              << " complete rows");
  impl_->voxels.read_into(start, count, out);
}

bool proposals_settings_match(const std::string& a, const std::string& b) {
  const auto without_models = [](const std::string& yaml) {
    if (yaml.rfind("models: ", 0) != 0) return yaml;
    const size_t end = yaml.find('\n');
    return end == std::string::npos ? std::string() : yaml.substr(end + 1);
  };
  if (a.empty() || b.empty()) return a == b;  // proposals on one side only
  return without_models(a) == without_models(b);
}

GraspSetMeta read_grasp_set_meta(const std::string& path) {
  h5::File f = h5::File::open(path, h5::File::Mode::kRead);
  return read_meta(f);
}

struct GraspSetWriter::Impl {
  h5::File file;
  h5::Dataset voxels, size, config, label, type, quality, object, outcome, scene;
  int grid = 32;
};

GraspSetWriter::GraspSetWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)), path_(impl_->file.path()) {}
GraspSetWriter::~GraspSetWriter() = default;
GraspSetWriter::GraspSetWriter(GraspSetWriter&&) noexcept = default;
GraspSetWriter& GraspSetWriter::operator=(GraspSetWriter&&) noexcept = default;

GraspSetWriter GraspSetWriter::create(const std::string& path, const GraspSetMeta& meta) {
  VG_CHECK(meta.grid > 0, "grasp set writer: grid " << meta.grid << " must be positive");
  VG_CHECK(meta.grasps_per_view >= 0, "grasp set writer: grasps_per_view " << meta.grasps_per_view << " must be >= 0");
  auto impl = std::make_unique<Impl>();
  impl->grid = meta.grid;
  // Made under a temporary name and moved into place once whole: a kill while HDF5 creates the
  // file must not leave a half-made file that a resumed job cannot open.
  const std::string creating = path + ".creating";
  impl->file = h5::File::create(creating);
  h5::File& f = impl->file;
  const std::int64_t g = meta.grid;
  h5::DatasetOptions grid_opts;
  grid_opts.chunk_rows = 16;
  grid_opts.shuffle = false;
  h5::DatasetOptions small;
  small.chunk_rows = 1024;
  impl->voxels = f.create_dataset("voxels", h5::DType::kUInt8, {g, g, g}, grid_opts);
  impl->size = f.create_dataset("size", h5::DType::kFloat32, {3}, small);
  impl->config = f.create_dataset("config", h5::DType::kFloat32, {kGraspConfigDim}, small);
  impl->label = f.create_dataset("label", h5::DType::kUInt8, {}, small);
  impl->type = f.create_dataset("type", h5::DType::kInt32, {}, small);
  impl->quality = f.create_dataset("quality", h5::DType::kFloat32, {}, small);
  impl->object = f.create_dataset("object", h5::DType::kInt32, {}, small);
  if (meta.with_outcome) impl->outcome = f.create_dataset("outcome", h5::DType::kUInt8, {}, small);
  impl->scene = f.create_dataset("scene", h5::DType::kInt64, {}, small);
  f.write_strings("object_names", meta.object_names);
  write_identity_datasets(f, meta.object_names.size(), meta.object_sha256, meta.object_scale, meta.object_source);
  write_object_views(f, meta.object_names.size(), meta.object_views, meta.views_per_object);
  f.set_attribute("format", kFormat);
  f.set_attribute("version", version());
  f.set_attribute("seed", static_cast<std::int64_t>(meta.seed));
  f.set_attribute("views_per_object", meta.views_per_object);
  f.set_attribute("grasps_per_view", meta.grasps_per_view);
  f.set_attribute("hand", meta.hand);
  f.set_attribute("hand_yaml", meta.hand_yaml);
  f.set_attribute("simulator", meta.simulator_yaml);
  f.set_attribute("config", meta.config_yaml);
  if (!meta.proposals_yaml.empty()) f.set_attribute("proposals", meta.proposals_yaml);
  VG_CHECK(meta.grasp_vector_version == 1 || meta.grasp_vector_version == 2,
           "grasp set writer: grasp vector version " << meta.grasp_vector_version << ", expected 1 or 2");
  f.set_attribute("grasp_vector_version", std::int64_t{meta.grasp_vector_version});
  if (!meta.canonical_rotations.empty()) f.set_attribute("canonical_rotations", meta.canonical_rotations);
  if (meta.shard_count > 0) {
    f.set_attribute("shard_index", std::int64_t{meta.shard_index});
    f.set_attribute("shard_count", std::int64_t{meta.shard_count});
    f.set_attribute("shard_complete", std::int64_t{0});
  }
  f.flush();
  impl.reset();  // closed: datasets, then the file
  VG_CHECK(std::rename(creating.c_str(), path.c_str()) == 0,
           "cannot move " << creating << " to " << path << " (" << std::strerror(errno) << ")");
  return open_for_append(path, meta);
}

GraspSetWriter GraspSetWriter::open_for_append(const std::string& path, const GraspSetMeta& meta) {
  auto impl = std::make_unique<Impl>();
  impl->file = h5::File::open_for_resume(path);
  h5::File& f = impl->file;
  const char* fix = "; use the same config, another output file, or --fresh to start it afresh";
  VG_CHECK(f.has_attribute("format") && f.attribute_string("format") == kFormat,
           path << ": not a grasp set (attribute 'format' is not '" << kFormat << "')" << fix);
  VG_CHECK(
      f.has_attribute("seed") && f.has_attribute("views_per_object") && f.has_attribute("grasps_per_view"),
      path << " has no seed / views_per_object / grasps_per_view attributes (not written by datagen grasps)" << fix);
  const GraspSetMeta old = read_meta(f);
  VG_CHECK(old.seed == meta.seed,
           path << " was written with seed " << old.seed << ", this run has seed " << meta.seed << fix);
  VG_CHECK(old.views_per_object == meta.views_per_object, path << " was written with " << old.views_per_object
                                                               << " views per object, this run has "
                                                               << meta.views_per_object << fix);
  VG_CHECK(old.grasps_per_view == meta.grasps_per_view, path << " was written with " << old.grasps_per_view
                                                             << " grasps per view, this run has "
                                                             << meta.grasps_per_view << fix);
  VG_CHECK(old.object_names.size() == meta.object_names.size(), path << " was written for " << old.object_names.size()
                                                                     << " objects, this run has "
                                                                     << meta.object_names.size() << fix);
  for (size_t i = 0; i < old.object_names.size(); ++i)
    VG_CHECK(old.object_names[i] == meta.object_names[i], path << ": object " << i << " was '" << old.object_names[i]
                                                               << "', this run has '" << meta.object_names[i] << "'"
                                                               << fix);
  check_same_identities(path, old.object_names, old.object_sha256, old.object_scale, meta.object_sha256,
                        meta.object_scale, fix);
  check_same_object_views(path, old.object_names, old.object_views, old.views_per_object, meta.object_views,
                          meta.views_per_object, fix);
  VG_CHECK(old.hand == meta.hand,
           path << " was written for hand '" << old.hand << "', this run has hand '" << meta.hand << "'" << fix);
  VG_CHECK(old.grasp_vector_version == meta.grasp_vector_version,
           path << " holds grasp vector version " << old.grasp_vector_version << ", this run writes version "
                << meta.grasp_vector_version << fix);
  VG_CHECK(old.grid == meta.grid,
           path << " has " << old.grid << "^3 voxel grids, this run makes " << meta.grid << "^3" << fix);
  VG_CHECK(old.with_outcome == meta.with_outcome,
           path << (old.with_outcome ? " has" : " has no") << " 'outcome' dataset, this run "
                << (meta.with_outcome ? "records" : "does not record") << " outcomes" << fix);
  const auto shown = [](const std::string& yaml) { return yaml.empty() ? std::string("none") : "'" + yaml + "'"; };
  VG_CHECK(proposals_settings_match(old.proposals_yaml, meta.proposals_yaml),
           path << " was written with proposals " << shown(old.proposals_yaml) << ", this run has "
                << shown(meta.proposals_yaml) << fix);
  VG_CHECK(old.shard_count == meta.shard_count && old.shard_index == meta.shard_index,
           path << " is " << shard_name(old.shard_index, old.shard_count) << ", this run writes "
                << shard_name(meta.shard_index, meta.shard_count) << fix);
  if (meta.shard_count > 0) f.set_attribute("shard_complete", std::int64_t{0});

  Columns c(f);
  impl->grid = c.grid;
  const std::int64_t complete = c.complete_rows();
  std::int64_t n = complete;
  // Less a last chunk that a kill left unreadable (h5::Dataset::intact_rows): made again.
  for (h5::Dataset* d : c.all()) n = std::min(n, d->intact_rows());
  const std::int64_t remade = complete - n;
  // A last scene with fewer than grasps_per_view complete rows is made again: drop it too.
  if (n > 0 && meta.grasps_per_view > 0) {
    const std::int64_t k = std::min<std::int64_t>(n, meta.grasps_per_view);
    const std::vector<std::int64_t> tail = c.scene.read<std::int64_t>(n - k, k);
    std::int64_t same = 0;
    while (same < k && tail[static_cast<size_t>(k - 1 - same)] == tail.back()) ++same;
    if (same < meta.grasps_per_view) n -= same;
  }
  for (h5::Dataset* d : c.all())
    if (d->rows() != n) d->resize(n);
  f.flush();
  impl->voxels = std::move(c.voxels);
  impl->size = std::move(c.size);
  impl->config = std::move(c.config);
  impl->label = std::move(c.label);
  impl->type = std::move(c.type);
  impl->quality = std::move(c.quality);
  impl->object = std::move(c.object);
  impl->outcome = std::move(c.outcome);
  impl->scene = std::move(c.scene);
  GraspSetWriter w(std::move(impl));
  w.rows_ = n;
  w.remade_rows_ = remade;
  w.last_scene_ = n > 0 ? w.impl_->scene.read<std::int64_t>(n - 1, 1)[0] : -1;
  return w;
}

void GraspSetWriter::append(const GraspSet& s) {
  VG_CHECK(impl_ && impl_->file.valid(), "grasp set writer: append after close");
  VG_CHECK(s.grid == impl_->grid, "grasp set writer: set has grid " << s.grid << ", file has " << impl_->grid);
  const std::int64_t n = s.rows;
  const bool with_outcome = impl_->outcome.valid();
  VG_CHECK(static_cast<std::int64_t>(s.voxels.size()) == n * s.grid_cells() &&
               static_cast<std::int64_t>(s.size.size()) == n * 3 &&
               static_cast<std::int64_t>(s.config.size()) == n * kGraspConfigDim &&
               static_cast<std::int64_t>(s.label.size()) == n && static_cast<std::int64_t>(s.type.size()) == n &&
               static_cast<std::int64_t>(s.quality.size()) == n && static_cast<std::int64_t>(s.object.size()) == n &&
               static_cast<std::int64_t>(s.scene.size()) == n,
           "grasp set writer: array sizes do not match " << n << " rows");
  VG_CHECK(static_cast<std::int64_t>(s.outcome.size()) == (with_outcome ? n : 0),
           "grasp set writer: set has " << s.outcome.size() << " outcomes for " << n << " rows, " << path_
                                        << (with_outcome ? " records one per row" : " records none"));
  std::int64_t prev = last_scene_;
  for (std::int64_t i = 0; i < n; ++i) {
    VG_CHECK(s.scene[i] >= prev, "grasp set writer: scene " << s.scene[i] << " after scene " << prev
                                                            << ", rows must be written in non-decreasing scene order");
    prev = s.scene[i];
  }
  if (n == 0) return;
  // Room for the rows first: a disk that fills half way through the appends and flush below
  // would leave the file unreadable; this way the file keeps the rows written before.
  std::int64_t bytes = h5::kReserveSlack;
  for (const h5::Dataset* d : {&impl_->voxels, &impl_->size, &impl_->config, &impl_->label, &impl_->type,
                               &impl_->quality, &impl_->object, &impl_->outcome, &impl_->scene})
    if (d->valid()) bytes += d->append_bytes_bound(n);
  impl_->file.reserve(bytes);
  impl_->voxels.append(s.voxels.data(), n);
  impl_->size.append(s.size.data(), n);
  impl_->config.append(s.config.data(), n);
  impl_->label.append(s.label.data(), n);
  impl_->type.append(s.type.data(), n);
  impl_->quality.append(s.quality.data(), n);
  impl_->object.append(s.object.data(), n);
  if (with_outcome) impl_->outcome.append(s.outcome.data(), n);
  impl_->scene.append(s.scene.data(), n);  // last: a row is complete once its scene is written
  impl_->file.flush();
  rows_ += n;
  last_scene_ = prev;
}

void GraspSetWriter::mark_shard_complete() {
  VG_CHECK(impl_ && impl_->file.valid(), "grasp set writer: mark_shard_complete after close");
  VG_CHECK(impl_->file.has_attribute("shard_count"), path_ << " is not a shard (no shard_count attribute)");
  impl_->file.set_attribute("shard_complete", std::int64_t{1});
  impl_->file.flush();
}

void GraspSetWriter::add_wide_objects(const std::vector<std::string>& names) {
  VG_CHECK(impl_ && impl_->file.valid(), "grasp set writer: add_wide_objects after close");
  if (names.empty()) return;
  std::vector<std::string> all = read_meta(impl_->file).wide_objects;
  for (const std::string& n : names)
    if (std::find(all.begin(), all.end(), n) == all.end()) all.push_back(n);
  std::string text;
  for (const std::string& n : all) text += n + "\n";
  impl_->file.set_attribute("wide_objects", text);
  impl_->file.flush();
}

void GraspSetWriter::close() {
  impl_.reset();  // datasets first, then the file (Impl's member order)
}

void write_grasp_set(const std::string& path, const GraspSet& set, GraspSetMeta meta) {
  meta.grid = set.grid;
  meta.with_outcome = !set.outcome.empty();
  GraspSetWriter w = GraspSetWriter::create(path, meta);
  w.append(set);
  w.close();
}

}  // namespace voxgrasp
