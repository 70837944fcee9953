#include "train/feature_cache.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <sstream>

#include "core/error.h"
#include "core/hdf5_io.h"
#include "core/progress.h"
#include "core/tape.h"
#include "data/io/grasp_dataset.h"

namespace voxgrasp {

GridRows grid_rows(const std::uint8_t* voxels, int grid) {
  const std::int64_t cells = std::int64_t{grid} * grid * grid;
  return [voxels, cells](std::int64_t start, std::int64_t count, std::uint8_t* out) {
    std::copy(voxels + start * cells, voxels + (start + count) * cells, out);
  };
}

GridRows grid_rows(const GraspGridReader& reader) {
  return [&reader](std::int64_t start, std::int64_t count, std::uint8_t* out) { reader.read(start, count, out); };
}

Tensor<float> encoder_features(VoxelEncoder<float>& encoder, const GridRows& grids, std::int64_t rows, int grid,
                               int batch, bool progress) {
  VG_CHECK(grid == encoder.config().grid,
           "features: data grids are " << grid << "³, the encoder expects " << encoder.config().grid << "³");
  VG_CHECK(batch >= 1, "features: batch " << batch << " must be >= 1");
  const Index latent = encoder.config().latent;
  const Index cells = static_cast<Index>(grid) * grid * grid;
  Tensor<float> out(Shape{rows, latent});
  const bool was_training = encoder.is_training();
  encoder.eval();
  Tape<float> tape;
  std::unique_ptr<Progress> bar;
  if (progress) bar = std::make_unique<Progress>("features", rows);
  // Rows of one view share its grid (datagen writes grasps_per_view rows per view, in a run): a
  // grid equal to the row before's reuses that row's features, so only distinct grids are
  // encoded, `batch` at a time.
  std::vector<float> features;        // [distinct, latent]
  std::vector<std::uint8_t> pending;  // [≤ batch, cells]: distinct grids not yet encoded
  std::vector<std::uint8_t> last(static_cast<size_t>(cells));
  std::vector<std::int64_t> distinct_of(static_cast<size_t>(rows));  // row → its grid among the distinct
  std::int64_t distinct = 0;
  const auto encode_pending = [&] {
    const Index count = static_cast<Index>(pending.size()) / cells;
    Tensor<float> x(Shape{count, 1, grid, grid, grid});
    for (Index i = 0; i < count * cells; ++i) x[i] = pending[static_cast<size_t>(i)] ? 1.0f : 0.0f;
    tape.clear();
    NoGradGuard<float> ng(tape);
    Var<float> f = encoder.forward(tape.constant(x));
    features.insert(features.end(), f.value().data(), f.value().data() + count * latent);
    pending.clear();
  };
  std::vector<std::uint8_t> src(static_cast<size_t>(std::min<std::int64_t>(batch, rows) * cells));
  for (std::int64_t start = 0; start < rows; start += batch) {
    const std::int64_t count = std::min<std::int64_t>(batch, rows - start);
    grids(start, count, src.data());
    for (std::int64_t k = 0; k < count; ++k) {
      const std::uint8_t* g = src.data() + k * cells;
      if (distinct == 0 || std::memcmp(g, last.data(), static_cast<size_t>(cells)) != 0) {
        std::memcpy(last.data(), g, static_cast<size_t>(cells));
        pending.insert(pending.end(), g, g + cells);
        ++distinct;
        if (static_cast<Index>(pending.size()) == batch * cells) encode_pending();
      }
      distinct_of[static_cast<size_t>(start + k)] = distinct - 1;
    }
    if (bar) bar->update(start + count);
  }
  if (!pending.empty()) encode_pending();
  for (std::int64_t r = 0; r < rows; ++r) {
    const float* f = features.data() + distinct_of[static_cast<size_t>(r)] * latent;
    std::copy(f, f + latent, out.data() + r * latent);
  }
  if (bar) bar->finish();
  encoder.train(was_training);
  return out;
}

std::string module_hash(const Module<float>& module) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const void* data, size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  for (const Parameter<float>* p : module.parameters()) {
    mix(p->name.data(), p->name.size());
    mix(p->value.data(), sizeof(float) * static_cast<size_t>(p->value.size()));
  }
  for (const Buffer<float>* b : module.buffers()) {
    mix(b->name.data(), b->name.size());
    mix(b->value.data(), sizeof(float) * static_cast<size_t>(b->value.size()));
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string encoder_features_key(const std::string& data_path, std::int64_t rows, const Module<float>& encoder) {
  return std::filesystem::absolute(data_path).string() + "|rows " + std::to_string(rows) + "|encoder " +
         module_hash(encoder);
}

bool load_cached_features(const std::string& path, const std::string& key, std::int64_t rows, Index latent,
                          Tensor<float>* out) {
  if (path.empty() || !std::filesystem::exists(path)) return false;
  try {
    h5::File f = h5::File::open(path);
    if (!f.has_attribute("key") || f.attribute_string("key") != key || !f.has_dataset("features")) return false;
    h5::Dataset d = f.dataset("features");
    if (d.rows() != rows || d.row_shape() != std::vector<std::int64_t>{latent}) return false;
    *out = Tensor<float>(Shape{rows, latent}, d.read_all<float>());
    return true;
  } catch (const Error&) {
    return false;  // an unreadable cache (e.g. cut off by a kill)
  }
}

Tensor<float> encoder_features_of_rows(VoxelEncoder<float>& encoder, const GridRows& grids, std::int64_t n, int grid,
                                       const std::vector<std::int64_t>& rows, int batch) {
  for (std::int64_t r : rows) VG_CHECK(r >= 0 && r < n, "features: row " << r << " outside [0, " << n << ")");
  const std::int64_t cells = std::int64_t{grid} * grid * grid;
  // The picked grids as one sequence; each run of consecutive row indices is one read.
  const GridRows picked = [&](std::int64_t start, std::int64_t count, std::uint8_t* out) {
    for (std::int64_t i = start; i < start + count;) {
      std::int64_t j = i + 1;
      while (j < start + count && rows[static_cast<size_t>(j)] == rows[static_cast<size_t>(j - 1)] + 1) ++j;
      grids(rows[static_cast<size_t>(i)], j - i, out + (i - start) * cells);
      i = j;
    }
  };
  const Tensor<float> some = encoder_features(encoder, picked, static_cast<std::int64_t>(rows.size()), grid, batch);
  const Index latent = encoder.config().latent;
  Tensor<float> out = Tensor<float>::zeros(Shape{n, latent});
  for (size_t i = 0; i < rows.size(); ++i)
    std::copy(some.data() + i * latent, some.data() + (i + 1) * latent, out.data() + rows[i] * latent);
  return out;
}

Tensor<float> cached_encoder_features(const std::string& path, const std::string& key, VoxelEncoder<float>& encoder,
                                      const GridRows& grids, std::int64_t rows, int grid, int batch, bool* reused,
                                      bool progress) {
  const Index latent = encoder.config().latent;
  if (reused) *reused = false;
  {
    Tensor<float> cached;
    if (load_cached_features(path, key, rows, latent, &cached)) {
      if (reused) *reused = true;
      return cached;
    }
  }
  Tensor<float> out = encoder_features(encoder, grids, rows, grid, batch, progress);
  if (!path.empty()) {
    const std::string tmp = path + ".tmp";
    {
      h5::File f = h5::File::create(tmp);
      h5::Dataset d = f.create_dataset("features", h5::DType::kFloat32, {latent});
      d.append(out.data(), rows);
      f.set_attribute("key", key);
      f.close();
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    VG_CHECK(!ec, "features: cannot rename " << tmp << " to " << path << " (" << ec.message() << ")");
  }
  return out;
}

}  // namespace voxgrasp
