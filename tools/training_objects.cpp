// The training-object check of `benchmark`: object identities from the models' data files and
// splits, and the folder rule for data files without them.
#include "tools/training_objects.h"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>

#include "core/error.h"
#include "core/sha256.h"
#include "data/datagen/datagen_reconstruction.h"
#include "data/io/grasp_dataset.h"
#include "data/io/reconstruction_dataset.h"
#include "train/dataset_split.h"

namespace voxgrasp::tools {

namespace {

namespace fs = std::filesystem;

constexpr const char* kModels[] = {"autoencoder", "classifier", "mdn", "gmm"};

struct TrainingObject {
  std::string data;  // the data file
  std::string name;  // its object_names entry
  std::int64_t index;
  double scale;
  std::string model;  // the run folder it was found through
  std::string split;  // "train" or "validation"
};

// MODELS/<model>/config.yaml `data:` ("" when absent or unreadable).
std::string model_data_file(const fs::path& run_folder) {
  try {
    YAML::Node n = YAML::LoadFile((run_folder / "config.yaml").string());
    if (n["data"] && n["data"].IsScalar()) return n["data"].as<std::string>();
  } catch (const YAML::Exception&) {
  }
  return "";
}

// The model's split (split.yaml in its run folder); none (every object counted as training) when
// the file is missing or unreadable.
DatasetSplit model_split(const fs::path& run_folder) {
  try {
    return read_split_yaml((run_folder / "split.yaml").string());
  } catch (const Error&) {
    return DatasetSplit{};
  }
}

// The object identities a grasp or reconstruction file records; false when it records none or is
// neither kind of file.
bool data_identities(const std::string& data, std::vector<std::string>* names, std::vector<std::string>* sha256,
                     std::vector<double>* scale) {
  try {
    const GraspSetMeta m = read_grasp_set_meta(data);
    *names = m.object_names;
    *sha256 = m.object_sha256;
    *scale = m.object_scale;
    if (!sha256->empty()) return true;
  } catch (const Error&) {
  }
  try {
    const ReconstructionMeta m = ReconstructionReader(data).meta();
    *names = m.object_names;
    *sha256 = m.object_sha256;
    *scale = m.object_scale;
    return !sha256->empty();
  } catch (const Error&) {
  }
  return false;
}

// The training and validation objects of one model's run folder by SHA-256, added to *out; false
// (and the data file, when named, added to *unrecorded) when its data file records no identities.
bool add_training_identities(const fs::path& run, const std::string& model,
                             std::multimap<std::string, TrainingObject>* out, std::vector<std::string>* unrecorded) {
  const std::string data = model_data_file(run);
  if (data.empty()) return false;
  std::error_code ec;
  std::vector<std::string> names, sha256;
  std::vector<double> scales;
  if (!fs::is_regular_file(data, ec) || !data_identities(data, &names, &sha256, &scales)) {
    unrecorded->push_back(data);  // older, moved or deleted: its primitives folder may still be there
    return false;
  }
  const DatasetSplit split = model_split(run);
  const std::set<std::int32_t> test(split.test_objects.begin(), split.test_objects.end());
  const std::set<std::int32_t> val(split.val_objects.begin(), split.val_objects.end());
  for (std::int32_t i = 0; i < static_cast<std::int32_t>(sha256.size()); ++i) {
    if (test.count(i)) continue;  // held out from this model
    out->insert({sha256[i], {data, names[i], i, scales[i], model, val.count(i) ? "validation" : "train"}});
  }
  return true;
}

// The same over every model of a models folder.
std::multimap<std::string, TrainingObject> training_identities(const std::string& models_dir,
                                                               std::vector<std::string>* unrecorded) {
  std::multimap<std::string, TrainingObject> out;
  for (const char* model : kModels) add_training_identities(fs::path(models_dir) / model, model, &out, unrecorded);
  // An ensemble's further classifiers (classifier_2/, classifier_3/, ...).
  for (int k = 2; fs::is_directory(fs::path(models_dir) / ("classifier_" + std::to_string(k))); ++k) {
    const std::string member = "classifier_" + std::to_string(k);
    add_training_identities(fs::path(models_dir) / member, member, &out, unrecorded);
  }
  return out;
}

std::string read_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

// The folders of generated training meshes of these data files (their folder / primitives), where
// they exist.
std::vector<fs::path> training_mesh_folders(const std::vector<std::string>& data_files) {
  std::vector<fs::path> out;
  for (const std::string& data : data_files) {
    const fs::path folder = fs::path(data).parent_path() / "primitives";
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) continue;
    const fs::path canon = fs::canonical(folder, ec);
    if (ec) continue;
    bool seen = false;
    for (const auto& f : out) seen = seen || f == canon;
    if (!seen) out.push_back(canon);
  }
  return out;
}

// The rule for data files without identities: not from their primitives folders, not
// byte-identical to a mesh in one. False when there was no folder to check against.
bool check_training_folders(const std::vector<std::string>& meshes, const std::vector<std::string>& data_files,
                            const std::string& who) {
  const std::vector<fs::path> folders = training_mesh_folders(data_files);
  if (folders.empty()) return false;
  std::error_code ec;
  for (const fs::path& folder : folders) {
    std::vector<std::string> train;
    try {
      train = list_mesh_files(folder.string());
    } catch (const Error&) {
      continue;
    }
    for (const std::string& m : meshes) {
      const fs::path mc = fs::canonical(fs::path(m).parent_path(), ec);
      VG_CHECK(ec || mc != folder, who << ": the objects folder " << fs::path(m).parent_path().string()
                                       << " is a training meshes folder of the models (" << folder.string() << "); "
                                       << who << " on objects never used in training");
      const auto size = fs::file_size(m, ec);
      for (const std::string& t : train) {
        if (ec || fs::file_size(t, ec) != size || ec) continue;
        VG_CHECK(read_file(m) != read_file(t), who << ": object " << m << " is identical to training mesh " << t << "; "
                                                   << who << " on objects never used in training");
      }
    }
  }
  return true;
}

// The check of check_not_training_objects against identities already read: `sha256[k]` is
// mesh_paths[k]'s.
void check_against(const std::vector<std::string>& mesh_paths, const std::vector<std::string>& sha256, double scale,
                   const std::multimap<std::string, TrainingObject>& known, const std::vector<std::string>& unrecorded,
                   const std::string& who) {
  for (size_t k = 0; k < mesh_paths.size(); ++k) {
    const std::string& m = mesh_paths[k];
    const auto [first, last] = known.equal_range(sha256[k]);
    for (auto it = first; it != last; ++it) {
      const TrainingObject& t = it->second;
      VG_CHECK(t.scale != scale, who << ": object " << m << " is training object " << t.index << " (" << t.name
                                     << ") of " << t.data << ", the " << t.model << "'s " << t.split
                                     << " split (same SHA-256, scale " << scale << "); " << who
                                     << " on objects never used in training");
      std::fprintf(stderr, "%s: note: object %s is training object %lld (%s) of %s at scale %g (here %g)\n",
                   who.c_str(), m.c_str(), static_cast<long long>(t.index), t.name.c_str(), t.data.c_str(), t.scale,
                   scale);
    }
  }
  if (!unrecorded.empty() || known.empty()) {
    if (!check_training_folders(mesh_paths, unrecorded, who) && known.empty())
      std::fprintf(stderr,
                   "%s: note: the models' run folders record no training objects; make sure the %s objects "
                   "were not used in training\n",
                   who.c_str(), who.c_str());
  }
}

std::vector<std::string> sha256_of(const std::vector<std::string>& paths) {
  std::vector<std::string> out;
  for (const std::string& p : paths) out.push_back(sha256_file_hex(p));
  return out;
}

// mesh_paths split into the train or validation objects of the models (same SHA-256 and scale)
// and the others, in order.
struct TrainingPartition {
  std::vector<std::string> training, others, others_sha256;
};

TrainingPartition partition_by_training(const std::vector<std::string>& mesh_paths,
                                        const std::vector<std::string>& sha256, double scale,
                                        const std::multimap<std::string, TrainingObject>& known) {
  TrainingPartition p;
  for (size_t k = 0; k < mesh_paths.size(); ++k) {
    const auto [first, last] = known.equal_range(sha256[k]);
    bool training = false;
    for (auto it = first; it != last; ++it) training = training || it->second.scale == scale;
    if (training) {
      p.training.push_back(mesh_paths[k]);
    } else {
      p.others.push_back(mesh_paths[k]);
      p.others_sha256.push_back(sha256[k]);
    }
  }
  return p;
}

std::string stems(const std::vector<std::string>& paths) {
  std::string names;
  for (const std::string& m : paths) names += (names.empty() ? "" : ", ") + fs::path(m).stem().string();
  return names;
}

}  // namespace

std::vector<std::string> without_training_objects(const std::vector<std::string>& mesh_paths, double scale,
                                                  const std::string& models_dir, const std::string& who) {
  std::vector<std::string> unrecorded;
  const std::multimap<std::string, TrainingObject> known = training_identities(models_dir, &unrecorded);
  const TrainingPartition p = partition_by_training(mesh_paths, sha256_of(mesh_paths), scale, known);
  if (!p.training.empty())
    std::fprintf(stderr, "%s: skipped %zu of %zu objects, training or validation objects of the models: %s\n",
                 who.c_str(), p.training.size(), mesh_paths.size(), stems(p.training).c_str());
  VG_CHECK(!p.others.empty(), who << ": every one of the " << mesh_paths.size()
                                  << " objects is a training or validation object of the models in " << models_dir);
  check_against(p.others, p.others_sha256, scale, known, unrecorded, who);  // the folder rule, other-scale notes
  return p.others;
}

std::vector<std::string> only_training_objects(const std::vector<std::string>& mesh_paths, double scale,
                                               const std::string& models_dir, const std::string& who) {
  std::vector<std::string> unrecorded;
  const std::multimap<std::string, TrainingObject> known = training_identities(models_dir, &unrecorded);
  const TrainingPartition p = partition_by_training(mesh_paths, sha256_of(mesh_paths), scale, known);
  VG_CHECK(!p.training.empty(), who << ": none of the " << mesh_paths.size()
                                    << " objects is a training or validation object of the models in " << models_dir
                                    << " (objects.training_objects: only keeps just those)");
  std::fprintf(stderr,
               "%s: in-sample: %zu of %zu objects are training or validation objects of the models, and only they "
               "are planned on%s%s\n",
               who.c_str(), p.training.size(), mesh_paths.size(),
               p.others.empty() ? "" : "; left out: ", stems(p.others).c_str());
  return p.training;
}

void check_not_training_objects(const std::vector<std::string>& mesh_paths, double scale, const std::string& models_dir,
                                const std::string& who) {
  std::vector<std::string> unrecorded;
  const std::multimap<std::string, TrainingObject> known = training_identities(models_dir, &unrecorded);
  check_against(mesh_paths, known.empty() ? std::vector<std::string>(mesh_paths.size()) : sha256_of(mesh_paths), scale,
                known, unrecorded, who);
}

std::vector<std::string> training_objects_among(const std::string& data_path, const std::vector<std::int64_t>& objects,
                                                const std::string& model_path, const std::string& kind) {
  std::vector<std::string> found;
  std::multimap<std::string, TrainingObject> known;
  std::vector<std::string> unrecorded;
  if (!add_training_identities(fs::path(model_path).parent_path() / kind, kind, &known, &unrecorded)) return found;
  std::vector<std::string> names, sha256;
  std::vector<double> scales;
  if (!data_identities(data_path, &names, &sha256, &scales)) return found;
  for (std::int64_t i : objects) {
    if (i < 0 || i >= static_cast<std::int64_t>(sha256.size())) continue;
    const auto [first, last] = known.equal_range(sha256[i]);
    for (auto it = first; it != last; ++it)
      if (it->second.scale == scales[i]) {
        found.push_back(names[i]);
        break;
      }
  }
  return found;
}

std::vector<std::uint8_t> classifier_train_objects(const std::vector<std::string>& mesh_paths,
                                                   const std::vector<double>& scales, const std::string& models_dir,
                                                   const std::string& who) {
  VG_CHECK(scales.size() == mesh_paths.size(),
           who << ": " << scales.size() << " scales for " << mesh_paths.size() << " objects");
  // Without its split every object would count as a training object (model_split's fallback).
  const fs::path split = fs::path(models_dir) / "classifier" / "split.yaml";
  try {
    read_split_yaml(split.string());
  } catch (const Error& e) {
    VG_FAIL(who << ": cannot tell the classifier's training objects without its split: " << e.what());
  }
  std::multimap<std::string, TrainingObject> known;
  std::vector<std::string> unrecorded;
  VG_CHECK(add_training_identities(fs::path(models_dir) / "classifier", "classifier", &known, &unrecorded),
           who << ": the classifier in " << models_dir
               << " records no object identities (its config.yaml names no data file, or that file is missing or "
                  "older than the identities); cannot tell its training objects");
  std::vector<std::uint8_t> out(mesh_paths.size(), 0);
  const std::vector<std::string> sha256 = sha256_of(mesh_paths);
  for (size_t k = 0; k < mesh_paths.size(); ++k) {
    const auto [first, last] = known.equal_range(sha256[k]);
    for (auto it = first; it != last; ++it)
      if (it->second.split == "train" && it->second.scale == scales[k]) out[k] = 1;
  }
  return out;
}

}  // namespace voxgrasp::tools
