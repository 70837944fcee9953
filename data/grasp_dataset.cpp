#include "data/grasp_dataset.h"

#include <sstream>

#include "core/error.h"
#include "data/hdf5_io.h"

namespace voxgrasp {
namespace {

std::string shape_str(const std::vector<std::int64_t>& s) {
  std::ostringstream os;
  os << "[";
  for (size_t i = 0; i < s.size(); ++i) os << (i ? "," : "") << s[i];
  os << "]";
  return os.str();
}

h5::Dataset open_checked(const h5::File& f, const std::string& name,
                         const std::vector<std::int64_t>& row_shape) {
  VG_CHECK(f.has_dataset(name), f.path() << " has no dataset '" << name
                                         << "' (not a grasp set: expected voxels, size, config, "
                                            "label, type, quality, object, scene)");
  h5::Dataset d = f.dataset(name);
  VG_CHECK(d.row_shape() == row_shape, f.path() << ": dataset '" << name << "' has row shape "
                                                << shape_str(d.row_shape()) << ", expected "
                                                << shape_str(row_shape));
  return d;
}

}  // namespace

GraspSet read_grasp_set(const std::string& path) {
  h5::File f = h5::File::open(path, h5::File::Mode::kRead);
  VG_CHECK(f.has_dataset("voxels"), path << " has no dataset 'voxels' (not a grasp set: expected "
                                            "voxels, size, config, label, type, quality, object, "
                                            "scene)");
  h5::Dataset vox = f.dataset("voxels");
  const auto& vs = vox.row_shape();
  VG_CHECK(vs.size() == 3 && vs[0] == vs[1] && vs[1] == vs[2] && vs[0] > 0,
           path << ": dataset 'voxels' has row shape " << shape_str(vs) << ", expected [G,G,G]");
  GraspSet s;
  s.grid = static_cast<int>(vs[0]);
  h5::Dataset size = open_checked(f, "size", {3});
  h5::Dataset config = open_checked(f, "config", {kGraspConfigDim});
  h5::Dataset label = open_checked(f, "label", {});
  h5::Dataset type = open_checked(f, "type", {});
  h5::Dataset quality = open_checked(f, "quality", {});
  h5::Dataset object = open_checked(f, "object", {});
  h5::Dataset scene = open_checked(f, "scene", {});
  // Rows appended last may be incomplete after an interrupted writer: keep the complete ones.
  std::int64_t n = vox.rows();
  for (const h5::Dataset* d : {&size, &config, &label, &type, &quality, &object, &scene})
    n = std::min(n, d->rows());
  s.rows = n;
  s.voxels = vox.read<std::uint8_t>(0, n);
  s.size = size.read<float>(0, n);
  s.config = config.read<float>(0, n);
  s.label = label.read<std::uint8_t>(0, n);
  s.type = type.read<std::int32_t>(0, n);
  s.quality = quality.read<float>(0, n);
  s.object = object.read<std::int32_t>(0, n);
  s.scene = scene.read<std::int64_t>(0, n);
  for (std::int64_t i = 0; i < n; ++i) {
    VG_CHECK(s.label[i] <= 1, path << ": label[" << i << "] is " << int(s.label[i]) << ", expected 0 or 1");
    VG_CHECK(s.type[i] == 0 || s.type[i] == 1,
             path << ": type[" << i << "] is " << s.type[i] << ", expected 0 (side) or 1 (overhead)");
  }
  return s;
}

struct GraspSetWriter::Impl {
  h5::File file;
  h5::Dataset voxels, size, config, label, type, quality, object, scene;
  int grid = 32;
};

GraspSetWriter::GraspSetWriter(const std::string& path, int grid) : impl_(std::make_unique<Impl>()) {
  VG_CHECK(grid > 0, "GraspSetWriter: grid " << grid << " must be positive");
  impl_->grid = grid;
  impl_->file = h5::File::create(path);
  h5::File& f = impl_->file;
  impl_->voxels = f.create_dataset("voxels", h5::DType::kUInt8, {grid, grid, grid});
  impl_->size = f.create_dataset("size", h5::DType::kFloat32, {3});
  impl_->config = f.create_dataset("config", h5::DType::kFloat32, {kGraspConfigDim});
  impl_->label = f.create_dataset("label", h5::DType::kUInt8, {});
  impl_->type = f.create_dataset("type", h5::DType::kInt32, {});
  impl_->quality = f.create_dataset("quality", h5::DType::kFloat32, {});
  impl_->object = f.create_dataset("object", h5::DType::kInt32, {});
  impl_->scene = f.create_dataset("scene", h5::DType::kInt64, {});
  f.set_attribute("format", "voxgrasp.grasps/1");
}

GraspSetWriter::~GraspSetWriter() = default;
GraspSetWriter::GraspSetWriter(GraspSetWriter&&) noexcept = default;
GraspSetWriter& GraspSetWriter::operator=(GraspSetWriter&&) noexcept = default;

void GraspSetWriter::append(const GraspSet& s) {
  VG_CHECK(impl_ && impl_->file.valid(), "GraspSetWriter: append after close");
  VG_CHECK(s.grid == impl_->grid, "GraspSetWriter: set has grid " << s.grid << ", file has " << impl_->grid);
  const std::int64_t n = s.rows;
  VG_CHECK(static_cast<std::int64_t>(s.voxels.size()) == n * s.grid_cells() &&
               static_cast<std::int64_t>(s.size.size()) == n * 3 &&
               static_cast<std::int64_t>(s.config.size()) == n * kGraspConfigDim &&
               static_cast<std::int64_t>(s.label.size()) == n &&
               static_cast<std::int64_t>(s.type.size()) == n &&
               static_cast<std::int64_t>(s.quality.size()) == n &&
               static_cast<std::int64_t>(s.object.size()) == n &&
               static_cast<std::int64_t>(s.scene.size()) == n,
           "GraspSetWriter: array sizes do not match " << n << " rows");
  impl_->voxels.append(s.voxels.data(), n);
  impl_->size.append(s.size.data(), n);
  impl_->config.append(s.config.data(), n);
  impl_->label.append(s.label.data(), n);
  impl_->type.append(s.type.data(), n);
  impl_->quality.append(s.quality.data(), n);
  impl_->object.append(s.object.data(), n);
  impl_->scene.append(s.scene.data(), n);
  impl_->file.flush();
}

void GraspSetWriter::close() {
  if (impl_) impl_->file.close();
}

}  // namespace voxgrasp
