// Train / validation / test splits by object: every row of one object goes to the same part, so
// no object is seen in training and then tested on. The split is recorded in the run folder as
// split.yaml so that evaluation uses exactly the held-out objects:
//
//   seed: 7
//   test_fraction: 0.2
//   val_fraction: 0.1
//   train_objects: [0, 3, 4, ...]
//   val_objects: [2]
//   test_objects: [1, 5]
//
//   DatasetSplit split = split_by_object(set.object, SplitOptions{});
//   std::vector<std::int64_t> rows = split.rows(set.object, SplitPart::kTrain);
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace voxgrasp {

struct SplitOptions {
  double test_fraction = 0.2;  // of the objects (not the rows), rounded, at least 1 when > 0
  double val_fraction = 0.1;   // likewise; 0 = no validation set
  std::uint64_t seed = 0;      // object shuffle: Rng::stream(seed, 0)

  bool IsValid(std::string* why) const;
  void validate() const;
};

enum class SplitPart { kTrain, kVal, kTest, kAll };
const char* split_part_name(SplitPart part);

struct DatasetSplit {
  SplitOptions options;
  std::vector<std::int32_t> train_objects, val_objects, test_objects;  // sorted
  struct SourceCounts {
    std::string source;
    std::int64_t train = 0, val = 0, test = 0;
  };
  std::vector<SourceCounts> by_source;  // objects per part and source, when split per source

  // The rows whose object is in `part` (kAll: every row), in increasing row order.
  std::vector<std::int64_t> rows(const std::vector<std::int32_t>& object_of_row, SplitPart part) const;
  // Objects of `part` (kAll: the union).
  std::vector<std::int32_t> objects(SplitPart part) const;
  std::string str() const;  // "12 train, 1 val, 3 test objects"
};

// Splits the distinct objects of `object_of_row`. With object_source (one name per object index)
// naming two or more sources, each source is split on its own with the same fractions (stream
// 1 + k of the seed for the k-th source in name order), so every source has train, validation
// and test objects; with one source or none, the single split of stream 0. Throws when there are
// fewer objects (of a source) than the non-empty parts need (train always needs one).
// With object_identity (one key per object index, e.g. the SHA-256 of its mesh file), objects that
// share a key go to the same part together, within a source and across sources: the same mesh at
// several scales is one unit and the fractions count the distinct units, and an object whose key
// a source earlier in name order placed follows it there (outside this source's fractions).
// Without it, or with every key distinct, the split is the per-object split above.
DatasetSplit split_by_object(const std::vector<std::int32_t>& object_of_row, const SplitOptions& options,
                             const std::vector<std::string>& object_source = {},
                             const std::vector<std::string>& object_identity = {});

// Training rows with the rows of some sources listed several times: each row whose object's
// source (object_source[object_of_row[row]]) has an entry in `repeats` appears that many times,
// consecutively; the others once. Listing a row r times weights its loss r times in an epoch (and
// in the input statistics), e.g. {ycb: 3} for a few real scans among many primitives. Throws
// naming the sources the data records when `repeats` names another one (or the data records
// none), or for a repeat count below 1.
std::vector<std::int64_t> repeat_rows_by_source(const std::vector<std::int64_t>& rows,
                                                const std::vector<std::int32_t>& object_of_row,
                                                const std::vector<std::string>& object_source,
                                                const std::map<std::string, int>& repeats);

void write_split_yaml(const std::string& path, const DatasetSplit& split);
// Throws naming the file on a missing file or key, or an object listed in two parts.
DatasetSplit read_split_yaml(const std::string& path);

}  // namespace voxgrasp
