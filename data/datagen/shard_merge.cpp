// Merging the shards of a datagen job; see shard_merge.h.
#include "data/datagen/shard_merge.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <utility>

#include "core/error.h"
#include "core/hdf5_io.h"
#include "core/progress.h"
#include "data/datagen/grasp_set_summary.h"
#include "data/datagen/shards.h"
#include "data/io/grasp_dataset.h"
#include "data/io/object_identity.h"
#include "data/io/reconstruction_dataset.h"

namespace voxgrasp {

namespace fs = std::filesystem;

namespace {

constexpr const char* kGraspFormat = "voxgrasp.grasps/1";
constexpr const char* kReconstructionFormat = "voxgrasp.reconstruction/1";
constexpr std::int64_t kGraspRowsPerCopy = 1024;  // 32 MiB of 32³ grids per read

// What a shard says about itself: its place, and every attribute that must agree between shards
// (name → value as text), read once.
struct ShardFile {
  std::string path;
  std::string kind;  // "grasps" or "reconstruction"
  int index = 0, count = 0;
  bool complete = false;
  std::vector<std::pair<std::string, std::string>> shared;
};

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + '\n';
  return s;
}

std::string join_counts(const std::vector<std::int64_t>& v) {
  std::string s;
  for (const auto x : v) s += std::to_string(x) + '\n';
  return s;
}

ShardFile read_shard(const std::string& path) {
  VG_CHECK(fs::exists(path), path << ": no such file");
  ShardFile s;
  s.path = path;
  std::string format;
  {
    const h5::File f = h5::File::open(path, h5::File::Mode::kRead);
    format = f.has_attribute("format") ? f.attribute_string("format") : "";
  }
  if (format == kGraspFormat) {
    const GraspSetMeta m = read_grasp_set_meta(path);
    s.kind = "grasps";
    s.index = m.shard_index;
    s.count = m.shard_count;
    s.complete = m.shard_complete;
    s.shared = {{"seed", std::to_string(m.seed)},
                {"views_per_object", std::to_string(m.views_per_object)},
                {"grasps_per_view", std::to_string(m.grasps_per_view)},
                {"object_names", join(m.object_names)},
                {"object_sha256", join(m.object_sha256)},
                {"object_views", join_counts(m.object_views)},
                {"hand", m.hand},
                {"hand_yaml", m.hand_yaml},
                {"simulator", m.simulator_yaml},
                {"config", m.config_yaml},
                {"proposals", m.proposals_yaml},
                {"version", m.version},
                {"grasp_vector_version", std::to_string(m.grasp_vector_version)},
                {"canonical_rotations", m.canonical_rotations},
                {"grid", std::to_string(m.grid)},
                {"outcome", m.with_outcome ? "recorded" : "not recorded"}};
  } else if (format == kReconstructionFormat) {
    const ReconstructionMeta m = ReconstructionReader(path).meta();
    s.kind = "reconstruction";
    s.index = m.shard_index;
    s.count = m.shard_count;
    s.complete = m.shard_complete;
    s.shared = {{"seed", std::to_string(m.seed)},
                {"views_per_object", std::to_string(m.views_per_object)},
                {"object_names", join(m.object_names)},
                {"object_sha256", join(m.object_sha256)},
                {"object_views", join_counts(m.object_views)},
                {"config", m.config_yaml},
                {"version", m.version}};
  } else {
    VG_FAIL(path << ": not a grasps.h5 or reconstruction.h5 file (attribute 'format' is '" << format << "')");
  }
  VG_CHECK(s.count > 0, path << " is not a shard (no shard_count attribute: written without --shard or --mpi)");
  return s;
}

// The shards in index order, or the first reason they do not belong together.
std::vector<ShardFile> check_shards(const std::vector<std::string>& paths, const std::string& out_path) {
  VG_CHECK(!paths.empty(), "no shard files (given none, and none named " << out_path << ".shard-*-of-*.h5)");
  std::vector<ShardFile> files;
  for (const std::string& p : paths) {
    VG_CHECK(fs::weakly_canonical(p) != fs::weakly_canonical(out_path), p << " is the output of the merge itself");
    files.push_back(read_shard(p));
  }
  const ShardFile& a = files.front();
  std::vector<const ShardFile*> by_index(static_cast<size_t>(a.count), nullptr);
  for (const ShardFile& s : files) {
    VG_CHECK(s.kind == a.kind, s.path << " is a " << s.kind << " file, " << a.path << " a " << a.kind << " file");
    VG_CHECK(s.count == a.count, s.path << " is shard " << s.index << " of " << s.count << ", " << a.path << " shard "
                                        << a.index << " of " << a.count
                                        << ": they come from runs with different shard counts");
    for (size_t k = 0; k < a.shared.size(); ++k)
      VG_CHECK(s.shared[k].second == a.shared[k].second,
               s.path << " differs from " << a.path << " in '" << a.shared[k].first
                      << "': the shards of one job share config, seed, objects and code version");
    const ShardFile*& slot = by_index[static_cast<size_t>(s.index)];
    VG_CHECK(!slot, s.path << " and " << slot->path << " are both shard " << s.index << " of " << s.count);
    slot = &s;
  }
  for (int i = 0; i < a.count; ++i)
    VG_CHECK(by_index[static_cast<size_t>(i)], "shard " << i << " of " << a.count << " is missing (expected "
                                                        << shard_path(out_path, Shard{i, a.count}) << ")");
  std::vector<ShardFile> ordered;
  for (const ShardFile* s : by_index) {
    VG_CHECK(s->complete, s->path << " is incomplete (shard " << s->index << " of " << s->count
                                  << " did not finish its items): run its datagen again with --shard " << s->index
                                  << "/" << s->count << " to finish it");
    ordered.push_back(*s);
  }
  return ordered;
}

// Copies every complete row of the grasp shards, in order, into a new file at `path`.
std::int64_t merge_grasps(const std::vector<ShardFile>& shards, const std::string& path) {
  GraspSetMeta meta = read_grasp_set_meta(shards.front().path);
  meta.shard_index = 0;
  meta.shard_count = 0;
  GraspSetWriter w = GraspSetWriter::create(path, meta);
  for (const ShardFile& s : shards) {
    const std::int64_t rows = GraspGridReader(s.path).rows();
    for (std::int64_t start = 0; start < rows; start += kGraspRowsPerCopy)
      w.append(read_grasp_set_rows(s.path, start, std::min(kGraspRowsPerCopy, rows - start)));
    w.add_wide_objects(read_grasp_set_meta(s.path).wide_objects);
  }
  const std::int64_t rows = w.rows();
  w.close();
  if (!meta.object_sha256.empty())
    write_object_identities(object_identities_path(path), join_identities(meta.object_names, meta.object_sha256,
                                                                          meta.object_scale, meta.object_source));
  return rows;
}

// The same for reconstruction shards, a row at a time.
std::int64_t merge_reconstruction(const std::vector<ShardFile>& shards, const std::string& path) {
  ReconstructionMeta meta = ReconstructionReader(shards.front().path).meta();
  meta.shard_index = 0;
  meta.shard_count = 0;
  std::optional<ReconstructionWriter> w(ReconstructionWriter::create(path, meta));
  for (const ShardFile& s : shards) {
    const ReconstructionReader r(s.path);
    for (std::int64_t i = 0; i < r.size(); ++i) w->append(r.read(i));
  }
  const std::int64_t rows = w->rows();
  w.reset();  // closes the file
  if (!meta.object_sha256.empty())
    write_object_identities(object_identities_path(path), join_identities(meta.object_names, meta.object_sha256,
                                                                          meta.object_scale, meta.object_source));
  return rows;
}

}  // namespace

std::string MergeSummary::str() const {
  std::ostringstream os;
  os << "datagen merge: " << shards << " " << kind << " shards, " << rows << " rows in " << format_duration(seconds)
     << " -> " << out_path;
  if (!table.empty()) {
    std::string t = table;
    if (t.back() == '\n') t.pop_back();
    os << "\n" << t;
  }
  return os.str();
}

std::vector<std::string> find_shard_files(const std::string& out_path) {
  const fs::path out = fs::absolute(out_path);
  const std::string prefix = out.filename().string() + ".shard-";
  std::vector<std::string> found;
  if (!fs::is_directory(out.parent_path())) return found;
  for (const auto& e : fs::directory_iterator(out.parent_path())) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name.rfind(prefix, 0) == 0 && name.find("-of-") != std::string::npos &&
        name.size() > 3 && name.compare(name.size() - 3, 3, ".h5") == 0)
      found.push_back((fs::path(out_path).parent_path() / name).string());
  }
  std::sort(found.begin(), found.end());
  return found;
}

MergeSummary merge_shards(const std::vector<std::string>& shard_paths, const std::string& out_path) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<ShardFile> shards;
  try {
    shards = check_shards(shard_paths, out_path);
  } catch (const Error& e) {
    VG_FAIL("datagen merge: " << e.what());
  }
  MergeSummary summary;
  summary.kind = shards.front().kind;
  summary.out_path = out_path;
  summary.shards = static_cast<int>(shards.size());
  const std::string part = out_path + ".part";
  summary.rows = summary.kind == "grasps" ? merge_grasps(shards, part) : merge_reconstruction(shards, part);
  fs::rename(part, out_path);
  if (summary.kind == "grasps") summary.table = summarize_grasp_set(read_grasp_labels(out_path)).table("  ");
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace voxgrasp
