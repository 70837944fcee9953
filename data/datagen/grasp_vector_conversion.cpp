// Grasp files from grasp vector version 1 to version 2.
#include "data/datagen/grasp_vector_conversion.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/error.h"
#include "core/hdf5_io.h"
#include "data/hand/grasp_config.h"
#include "data/io/grasp_dataset.h"

namespace voxgrasp {

namespace {

constexpr std::int64_t kRowsPerCopy = 4096;                // 134 MB of 32³ grids
constexpr const char* kGraspFormat = "voxgrasp.grasps/1";  // data/io/grasp_dataset.cpp

}  // namespace

bool is_version_1_grasp_file(const std::string& path) {
  {
    const h5::File f = h5::File::open(path, h5::File::Mode::kRead);
    if (!f.has_attribute("format") || f.attribute_string("format") != kGraspFormat) return false;
  }
  return read_grasp_set_meta(path).grasp_vector_version == 1;
}

std::int64_t convert_grasp_file_version(const std::string& in, const std::string& out, const HandModel& hand) {
  GraspSetMeta meta = read_grasp_set_meta(in);
  VG_CHECK(meta.grasp_vector_version == 1,
           in << ": holds grasp vector version " << meta.grasp_vector_version << ", nothing to convert");
  VG_CHECK(hand.grasp_vector_version() == 2, "convert " << in << ": hand '" << hand.name()
                                                        << "' uses grasp vector version " << hand.grasp_vector_version()
                                                        << ", expected 2");
  VG_CHECK(meta.hand.empty() || meta.hand == hand.name(),
           in << ": written for hand '" << meta.hand << "', not '" << hand.name() << "'");
  VG_CHECK(meta.shard_count == 0 || meta.shard_complete,
           in << ": an unfinished shard; finish or merge it before converting");
  meta.grasp_vector_version = 2;
  meta.canonical_rotations = canonical_rotations_text(hand.grasp_vector());
  meta.shard_index = 0;
  meta.shard_count = 0;
  const std::string part = out + ".part";
  std::remove(part.c_str());
  std::int64_t rows = 0;
  {
    GraspSetWriter w = GraspSetWriter::create(part, meta);
    const std::int64_t n = GraspGridReader(in).rows();
    const GraspVectorConvention v1;  // identity canonical rotations
    for (std::int64_t start = 0; start < n; start += kRowsPerCopy) {
      GraspSet s = read_grasp_set_rows(in, start, std::min(kRowsPerCopy, n - start));
      for (std::int64_t r = 0; r < s.rows; ++r) {
        Eigen::Map<Eigen::VectorXf> row(s.config.data() + r * kGraspConfigDim, kGraspConfigDim);
        const Eigen::VectorXd converted =
            convert_grasp_vector(row.cast<double>(), static_cast<GraspType>(s.type[r]), v1, hand.grasp_vector());
        row = converted.cast<float>();
      }
      s.grasp_vector_version = 2;
      w.append(s);
    }
    rows = w.rows();
    w.close();
  }
  VG_CHECK(std::rename(part.c_str(), out.c_str()) == 0,
           "cannot move " << part << " to " << out << " (" << std::strerror(errno) << ")");
  return rows;
}

}  // namespace voxgrasp
