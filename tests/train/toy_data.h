// Tiny, random but learnable data sets for the training tests (written with the real HDF5
// writers): boxes of different sizes as voxel grids, grasps whose label depends on θ and the
// object size, and partial views (the lower half of a box) whose full grid is the whole box.
#pragma once

#include <cstdint>
#include <string>

#include "core/random.h"
#include "data/io/grasp_dataset.h"
#include "data/io/reconstruction_dataset.h"

namespace voxgrasp::test {

// A solid box of half-extents (a, b, c) cells around the grid centre; with `lower_half` only k < 16.
inline void fill_box(std::uint8_t* cells, int a, int b, int c, bool lower_half) {
  const int n = 32;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const bool in = std::abs(i - 16) < a && std::abs(j - 16) < b && std::abs(k - 16) < c && (!lower_half || k < 16);
        cells[(i * n + j) * n + k] = in ? 1 : 0;
      }
}

// `objects` boxes, `per_object` grasps each. Label: θ[0] + θ[1] (not moved by the type
// offset) > 0.1·(box size − 1), learnable from θ, type and size; successful grasps concentrate in two clusters (side,
// overhead) for the priors.
inline GraspSet make_toy_grasps(int objects, int per_object, std::uint64_t seed) {
  GraspSet s;
  s.grid = 32;
  s.rows = static_cast<std::int64_t>(objects) * per_object;
  s.voxels.resize(static_cast<size_t>(s.rows * s.grid_cells()));
  for (int o = 0; o < objects; ++o) {
    Rng rng = Rng::stream(seed, static_cast<std::uint64_t>(o));
    const int a = 4 + static_cast<int>(rng.integer(0, 8)), b = 4 + static_cast<int>(rng.integer(0, 8)),
              c = 4 + static_cast<int>(rng.integer(0, 8));
    for (int g = 0; g < per_object; ++g) {
      const std::int64_t r = static_cast<std::int64_t>(o) * per_object + g;
      fill_box(s.voxels.data() + r * s.grid_cells(), a, b, c, true);
      s.size.insert(s.size.end(), {0.01f * a, 0.01f * b, 0.01f * c});
      const int type = static_cast<int>(rng.integer(0, 1));
      std::vector<float> th(kGraspConfigDim);
      for (int d = 0; d < kGraspConfigDim; ++d) th[static_cast<size_t>(d)] = static_cast<float>(rng.normal(0.0, 0.3));
      const bool label = th[0] + th[1] > 0.1f * (0.01f * a * 10.0f - 1.0f);
      th[2] += type ? 0.8f : -0.8f;  // overhead palms higher, turned the other way
      th[5] += type ? 1.0f : -1.0f;
      s.config.insert(s.config.end(), th.begin(), th.end());
      s.label.push_back(label ? 1 : 0);
      s.type.push_back(type);
      s.quality.push_back(label ? 0.1f : 0.0f);
      s.object.push_back(o);
      s.scene.push_back(r);
    }
  }
  return s;
}

inline void write_toy_grasps(const std::string& path, int objects, int per_object, std::uint64_t seed) {
  write_grasp_set(path, make_toy_grasps(objects, per_object, seed));
}

inline void write_toy_reconstruction(const std::string& path, int objects, int views, std::uint64_t seed) {
  ReconstructionMeta meta;
  for (int o = 0; o < objects; ++o) meta.object_names.push_back("box" + std::to_string(o));
  meta.seed = seed;
  meta.views_per_object = views;
  ReconstructionWriter w = ReconstructionWriter::create(path, meta);
  for (int o = 0; o < objects; ++o) {
    Rng rng = Rng::stream(seed, static_cast<std::uint64_t>(o));
    const int a = 4 + static_cast<int>(rng.integer(0, 8)), b = 4 + static_cast<int>(rng.integer(0, 8)),
              c = 4 + static_cast<int>(rng.integer(0, 8));
    for (int v = 0; v < views; ++v) {
      ReconstructionItem it;
      fill_box(it.partial.cells.data(), a, b, c, true);
      fill_box(it.full.cells.data(), a, b, c, false);
      it.size = Eigen::Vector3f(0.01f * a, 0.01f * b, 0.01f * c);
      it.object = o;
      it.view = static_cast<std::int64_t>(o) * views + v;
      w.append(it);
    }
  }
}

}  // namespace voxgrasp::test
