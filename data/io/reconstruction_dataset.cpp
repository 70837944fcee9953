// reconstruction.h5 writer and reader over core/hdf5_io.h.
#include "data/io/reconstruction_dataset.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/error.h"
#include "core/hdf5_io.h"
#include "core/version.h"
#include "data/io/object_identity.h"
#include "data/io/object_views.h"

namespace voxgrasp {

namespace {

constexpr const char* kFormat = "voxgrasp.reconstruction/1";
constexpr std::int64_t kN = VoxelGrid::kSize;
const std::vector<std::int64_t> kGridShape{kN, kN, kN};

void check_shape(const h5::Dataset& d, h5::DType type, const std::vector<std::int64_t>& row_shape,
                 const std::string& path) {
  VG_CHECK(
      d.dtype() == type && d.row_shape() == row_shape,
      path << ": dataset '" << d.name() << "' has the wrong type or shape (" << h5::dtype_name(d.dtype()) << " with "
           << d.row_shape().size() << " row dims; expected " << h5::dtype_name(type) << " [N" <<
          [&] {
            std::string s;
            for (auto v : row_shape) s += ", " + std::to_string(v);
            return s;
          }()
           << "])");
}

// "shard 1 of 4" or "not a shard" (count 0).
std::string shard_name(int index, int count) {
  return count > 0 ? "shard " + std::to_string(index) + " of " + std::to_string(count) : "not a shard";
}

ReconstructionMeta read_meta(const h5::File& f) {
  VG_CHECK(f.has_attribute("format") && f.attribute_string("format") == kFormat,
           f.path() << ": not a reconstruction dataset (attribute 'format' is not '" << kFormat << "')");
  ReconstructionMeta m;
  m.object_names = f.read_strings("object_names");
  read_identity_datasets(f, m.object_names.size(), &m.object_sha256, &m.object_scale, &m.object_source);
  m.seed = static_cast<std::uint64_t>(f.attribute_int("seed"));
  m.views_per_object = f.attribute_int("views_per_object");
  m.object_views = read_object_views(f, m.object_names.size());
  m.config_yaml = f.has_attribute("config") ? f.attribute_string("config") : "";
  m.version = f.has_attribute("version") ? f.attribute_string("version") : "";
  if (f.has_attribute("shard_count")) m.shard_count = static_cast<int>(f.attribute_int("shard_count"));
  if (f.has_attribute("shard_index")) m.shard_index = static_cast<int>(f.attribute_int("shard_index"));
  if (f.has_attribute("shard_complete")) m.shard_complete = f.attribute_int("shard_complete") != 0;
  return m;
}

}  // namespace

struct ReconstructionWriter::Impl {
  h5::File file;
  h5::Dataset partial, full, size, object, view;
};

ReconstructionWriter::ReconstructionWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ReconstructionWriter::ReconstructionWriter(ReconstructionWriter&&) noexcept = default;
ReconstructionWriter& ReconstructionWriter::operator=(ReconstructionWriter&&) noexcept = default;
ReconstructionWriter::~ReconstructionWriter() = default;

const std::string& ReconstructionWriter::path() const { return impl_->file.path(); }

ReconstructionWriter ReconstructionWriter::create(const std::string& path, const ReconstructionMeta& meta) {
  auto impl = std::make_unique<Impl>();
  // Made under a temporary name and moved into place once whole: a kill while HDF5 creates the
  // file must not leave a half-made file that a resumed job cannot open.
  const std::string creating = path + ".creating";
  impl->file = h5::File::create(creating);
  h5::File& f = impl->file;
  h5::DatasetOptions grid_opts;
  grid_opts.chunk_rows = 16;
  grid_opts.shuffle = false;
  h5::DatasetOptions small;
  small.chunk_rows = 1024;
  impl->partial = f.create_dataset("partial", h5::DType::kUInt8, kGridShape, grid_opts);
  impl->full = f.create_dataset("full", h5::DType::kUInt8, kGridShape, grid_opts);
  impl->size = f.create_dataset("size", h5::DType::kFloat32, {3}, small);
  impl->object = f.create_dataset("object", h5::DType::kInt32, {}, small);
  impl->view = f.create_dataset("view", h5::DType::kInt64, {}, small);
  f.write_strings("object_names", meta.object_names);
  write_identity_datasets(f, meta.object_names.size(), meta.object_sha256, meta.object_scale, meta.object_source);
  write_object_views(f, meta.object_names.size(), meta.object_views, meta.views_per_object);
  f.set_attribute("format", kFormat);
  f.set_attribute("version", version());
  f.set_attribute("seed", static_cast<std::int64_t>(meta.seed));
  f.set_attribute("views_per_object", meta.views_per_object);
  f.set_attribute("config", meta.config_yaml);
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

ReconstructionWriter ReconstructionWriter::open_for_append(const std::string& path, const ReconstructionMeta& meta) {
  auto impl = std::make_unique<Impl>();
  impl->file = h5::File::open_for_resume(path);
  h5::File& f = impl->file;
  const ReconstructionMeta old = read_meta(f);
  VG_CHECK(old.seed == meta.seed, path << " was written with seed " << old.seed << ", this run has seed " << meta.seed
                                       << "; use the same config or another output file");
  VG_CHECK(old.views_per_object == meta.views_per_object,
           path << " was written with " << old.views_per_object << " views per object, this run has "
                << meta.views_per_object << "; use the same config or another output file");
  VG_CHECK(old.object_names.size() == meta.object_names.size(),
           path << " was written for " << old.object_names.size() << " objects, this run has "
                << meta.object_names.size() << "; use the same meshes or another output file");
  for (size_t i = 0; i < old.object_names.size(); ++i)
    VG_CHECK(old.object_names[i] == meta.object_names[i], path << ": object " << i << " was '" << old.object_names[i]
                                                               << "', this run has '" << meta.object_names[i]
                                                               << "'; use the same meshes or another output file");
  check_same_identities(path, old.object_names, old.object_sha256, old.object_scale, meta.object_sha256,
                        meta.object_scale, "; use the same meshes or another output file");
  check_same_object_views(path, old.object_names, old.object_views, old.views_per_object, meta.object_views,
                          meta.views_per_object, "; use the same config or another output file");
  VG_CHECK(old.shard_count == meta.shard_count && old.shard_index == meta.shard_index,
           path << " is " << shard_name(old.shard_index, old.shard_count) << ", this run writes "
                << shard_name(meta.shard_index, meta.shard_count) << "; use the same --shard or another output file");
  if (meta.shard_count > 0) f.set_attribute("shard_complete", std::int64_t{0});
  impl->partial = f.dataset("partial");
  impl->full = f.dataset("full");
  impl->size = f.dataset("size");
  impl->object = f.dataset("object");
  impl->view = f.dataset("view");
  check_shape(impl->partial, h5::DType::kUInt8, kGridShape, path);
  check_shape(impl->full, h5::DType::kUInt8, kGridShape, path);
  check_shape(impl->size, h5::DType::kFloat32, {3}, path);
  check_shape(impl->object, h5::DType::kInt32, {}, path);
  check_shape(impl->view, h5::DType::kInt64, {}, path);
  // Complete rows: the shortest dataset (view is appended last), less a last chunk that a kill
  // left unreadable (h5::Dataset::intact_rows): those rows are made again. Drop anything beyond.
  const std::initializer_list<h5::Dataset*> all{&impl->partial, &impl->full, &impl->size, &impl->object, &impl->view};
  std::int64_t complete = impl->partial.rows();
  for (h5::Dataset* d : all) complete = std::min(complete, d->rows());
  std::int64_t n = complete;
  for (h5::Dataset* d : all) n = std::min(n, d->intact_rows());
  for (h5::Dataset* d : all)
    if (d->rows() != n) d->resize(n);
  f.flush();
  ReconstructionWriter w(std::move(impl));
  w.rows_ = n;
  w.remade_rows_ = complete - n;
  w.last_view_ = n > 0 ? w.impl_->view.read<std::int64_t>(n - 1, 1)[0] : -1;
  return w;
}

void ReconstructionWriter::append(const ReconstructionItem& item) {
  VG_CHECK(item.partial.cells.size() == static_cast<size_t>(VoxelGrid::kCells) &&
               item.full.cells.size() == static_cast<size_t>(VoxelGrid::kCells),
           "reconstruction writer: grids must have " << VoxelGrid::kCells << " cells (got " << item.partial.cells.size()
                                                     << " and " << item.full.cells.size() << ")");
  VG_CHECK(item.view > last_view_, "reconstruction writer: view " << item.view << " after view " << last_view_
                                                                  << ", rows must be written in increasing view order");
  // Room for the row first (see GraspSetWriter::append).
  std::int64_t bytes = h5::kReserveSlack;
  for (const h5::Dataset* d : {&impl_->partial, &impl_->full, &impl_->size, &impl_->object, &impl_->view})
    bytes += d->append_bytes_bound(1);
  impl_->file.reserve(bytes);
  impl_->partial.append(item.partial.cells.data(), 1);
  impl_->full.append(item.full.cells.data(), 1);
  impl_->size.append(item.size.data(), 1);
  impl_->object.append(&item.object, 1);
  impl_->view.append(&item.view, 1);
  impl_->file.flush();
  ++rows_;
  last_view_ = item.view;
}

void ReconstructionWriter::mark_shard_complete() {
  h5::File& f = impl_->file;
  VG_CHECK(f.has_attribute("shard_count"), f.path() << " is not a shard (no shard_count attribute)");
  f.set_attribute("shard_complete", std::int64_t{1});
  f.flush();
}

struct ReconstructionReader::Impl {
  h5::File file;
  h5::Dataset partial, full, size, object, view;
};

ReconstructionReader::ReconstructionReader(ReconstructionReader&&) noexcept = default;
ReconstructionReader& ReconstructionReader::operator=(ReconstructionReader&&) noexcept = default;
ReconstructionReader::~ReconstructionReader() = default;

ReconstructionReader::ReconstructionReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->file = h5::File::open(path, h5::File::Mode::kRead);
  const h5::File& f = impl_->file;
  impl_->partial = f.dataset("partial");
  impl_->full = f.dataset("full");
  impl_->size = f.dataset("size");
  impl_->object = f.dataset("object");
  impl_->view = f.dataset("view");
  check_shape(impl_->partial, h5::DType::kUInt8, kGridShape, path);
  check_shape(impl_->full, h5::DType::kUInt8, kGridShape, path);
  check_shape(impl_->size, h5::DType::kFloat32, {3}, path);
  check_shape(impl_->object, h5::DType::kInt32, {}, path);
  check_shape(impl_->view, h5::DType::kInt64, {}, path);
  meta_ = read_meta(f);
  rows_ = std::min(
      {impl_->partial.rows(), impl_->full.rows(), impl_->size.rows(), impl_->object.rows(), impl_->view.rows()});
}

ReconstructionItem ReconstructionReader::read(std::int64_t index) const {
  VG_CHECK(index >= 0 && index < rows_, impl_->file.path()
                                            << ": row " << index << " out of range [0, " << rows_ << ")");
  ReconstructionItem item;
  item.partial.cells = impl_->partial.read<std::uint8_t>(index, 1);
  item.full.cells = impl_->full.read<std::uint8_t>(index, 1);
  const auto s = impl_->size.read<float>(index, 1);
  item.size = Eigen::Vector3f(s[0], s[1], s[2]);
  item.object = impl_->object.read<std::int32_t>(index, 1)[0];
  item.view = impl_->view.read<std::int64_t>(index, 1)[0];
  return item;
}

void ReconstructionReader::read_batch(std::int64_t start, std::int64_t count, std::vector<std::uint8_t>* partial,
                                      std::vector<std::uint8_t>* full, std::vector<float>* size,
                                      std::vector<std::int32_t>* object) const {
  VG_CHECK(start >= 0 && count >= 0 && start + count <= rows_,
           impl_->file.path() << ": rows [" << start << ", " << start + count << ") out of range [0, " << rows_ << ")");
  if (partial) *partial = impl_->partial.read<std::uint8_t>(start, count);
  if (full) *full = impl_->full.read<std::uint8_t>(start, count);
  if (size) *size = impl_->size.read<float>(start, count);
  if (object) *object = impl_->object.read<std::int32_t>(start, count);
}

}  // namespace voxgrasp
