#include "train/dataset_split.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/random.h"

namespace voxgrasp {

bool SplitOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(test_fraction >= 0 && test_fraction < 1)) return fail("split: test_fraction must be in [0, 1)");
  if (!(val_fraction >= 0 && val_fraction < 1)) return fail("split: val_fraction must be in [0, 1)");
  if (!(test_fraction + val_fraction < 1)) return fail("split: test_fraction + val_fraction must be < 1");
  return true;
}

void SplitOptions::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), why << " (test_fraction " << test_fraction << ", val_fraction " << val_fraction << ")");
}

const char* split_part_name(SplitPart part) {
  switch (part) {
    case SplitPart::kTrain: return "train";
    case SplitPart::kVal: return "val";
    case SplitPart::kTest: return "test";
    case SplitPart::kAll: return "all";
  }
  return "?";
}

std::vector<std::int32_t> DatasetSplit::objects(SplitPart part) const {
  switch (part) {
    case SplitPart::kTrain: return train_objects;
    case SplitPart::kVal: return val_objects;
    case SplitPart::kTest: return test_objects;
    case SplitPart::kAll: break;
  }
  std::vector<std::int32_t> all = train_objects;
  all.insert(all.end(), val_objects.begin(), val_objects.end());
  all.insert(all.end(), test_objects.begin(), test_objects.end());
  std::sort(all.begin(), all.end());
  return all;
}

std::vector<std::int64_t> DatasetSplit::rows(const std::vector<std::int32_t>& object_of_row, SplitPart part) const {
  std::vector<std::int64_t> out;
  if (part == SplitPart::kAll) {
    out.resize(object_of_row.size());
    for (size_t i = 0; i < out.size(); ++i) out[i] = static_cast<std::int64_t>(i);
    return out;
  }
  const std::vector<std::int32_t> objs = objects(part);
  const std::set<std::int32_t> keep(objs.begin(), objs.end());
  for (size_t i = 0; i < object_of_row.size(); ++i)
    if (keep.count(object_of_row[i])) out.push_back(static_cast<std::int64_t>(i));
  return out;
}

std::string DatasetSplit::str() const {
  std::ostringstream os;
  os << train_objects.size() << " train, " << val_objects.size() << " val, " << test_objects.size() << " test objects";
  return os.str();
}

namespace {

// The objects of one source in units that move together: objects with the same identity (`group`
// non-empty: its key per object index) form one unit, in the order of their first object;
// without groups every object is its own unit.
std::vector<std::vector<std::int32_t>> split_units(const std::vector<std::int32_t>& objs,
                                                   const std::vector<std::string>& group) {
  std::vector<std::vector<std::int32_t>> units;
  std::map<std::string, size_t> unit_of;
  for (std::int32_t o : objs) {
    if (group.empty()) {
      units.push_back({o});
      continue;
    }
    auto [it, added] = unit_of.emplace(group[static_cast<size_t>(o)], units.size());
    if (added) units.emplace_back();
    units[it->second].push_back(o);
  }
  return units;
}

// Shuffles the units of `objs` with `rng` and appends its test, validation and training objects to
// *s (n_test and n_val from the fractions of the units, at least 1 each when > 0, at least 1 for
// training).
void split_group(const std::vector<std::int32_t>& objs, const std::vector<std::string>& group,
                 const SplitOptions& options, Rng rng, const std::string& what, DatasetSplit* s) {
  std::vector<std::vector<std::int32_t>> units = split_units(objs, group);
  const int n = static_cast<int>(units.size());
  auto count_for = [n](double f) {
    if (f <= 0) return 0;
    return std::max(1, static_cast<int>(std::lround(f * n)));
  };
  const int n_test = count_for(options.test_fraction), n_val = count_for(options.val_fraction);
  const std::string distinct = group.empty() || units.size() == objs.size()
                                   ? " distinct objects"
                                   : " distinct meshes (" + std::to_string(objs.size()) + " objects)";
  VG_CHECK(n - n_test - n_val >= 1,
           "split: " << n << distinct << what << " cannot give " << n_test << " test, " << n_val
                     << " validation and at least 1 training object (lower split.test_fraction / "
                        "split.val_fraction or add objects)");
  for (int i = n - 1; i > 0; --i)
    std::swap(units[static_cast<size_t>(i)], units[static_cast<size_t>(rng.integer(0, i))]);
  auto append = [&](int from, int to, std::vector<std::int32_t>* part) {
    for (int u = from; u < to; ++u)
      part->insert(part->end(), units[static_cast<size_t>(u)].begin(), units[static_cast<size_t>(u)].end());
  };
  append(0, n_test, &s->test_objects);
  append(n_test, n_test + n_val, &s->val_objects);
  append(n_test + n_val, n, &s->train_objects);
}

}  // namespace

DatasetSplit split_by_object(const std::vector<std::int32_t>& object_of_row, const SplitOptions& options,
                             const std::vector<std::string>& object_source,
                             const std::vector<std::string>& object_identity) {
  options.validate();
  std::set<std::int32_t> distinct(object_of_row.begin(), object_of_row.end());
  std::map<std::string, std::vector<std::int32_t>> groups;  // by source name, objects in increasing order
  for (std::int32_t o : distinct) {
    VG_CHECK(object_source.empty() || (o >= 0 && static_cast<size_t>(o) < object_source.size()),
             "split: object " << o << " has no source (" << object_source.size() << " sources)");
    VG_CHECK(object_identity.empty() || (o >= 0 && static_cast<size_t>(o) < object_identity.size()),
             "split: object " << o << " has no identity (" << object_identity.size() << " identities)");
    groups[object_source.empty() ? std::string() : object_source[static_cast<size_t>(o)]].push_back(o);
  }
  DatasetSplit s;
  s.options = options;
  if (groups.size() <= 1) {
    split_group(std::vector<std::int32_t>(distinct.begin(), distinct.end()), object_identity, options,
                Rng::stream(options.seed, 0), "", &s);
  } else {
    std::uint64_t g = 1;                                                 // stream 0 is the single-source split's
    std::map<std::string, std::vector<std::int32_t>*> part_of_identity;  // identities placed so far
    for (const auto& [name, all_objs] : groups) {
      const size_t test0 = s.test_objects.size(), val0 = s.val_objects.size(), train0 = s.train_objects.size();
      // Objects whose mesh an earlier source placed follow it; the others split here.
      std::vector<std::int32_t> objs;
      for (std::int32_t o : all_objs) {
        auto it = object_identity.empty() ? part_of_identity.end()
                                          : part_of_identity.find(object_identity[static_cast<size_t>(o)]);
        if (it != part_of_identity.end()) it->second->push_back(o);
        else objs.push_back(o);
      }
      Rng rng = Rng::stream(options.seed, g++);
      if (!objs.empty()) split_group(objs, object_identity, options, rng, " of source '" + name + "'", &s);
      if (!object_identity.empty())
        for (auto* part : {&s.train_objects, &s.val_objects, &s.test_objects})
          for (std::int32_t o : *part) part_of_identity.emplace(object_identity[static_cast<size_t>(o)], part);
      s.by_source.push_back({name, static_cast<std::int64_t>(s.train_objects.size() - train0),
                             static_cast<std::int64_t>(s.val_objects.size() - val0),
                             static_cast<std::int64_t>(s.test_objects.size() - test0)});
    }
  }
  for (auto* v : {&s.train_objects, &s.val_objects, &s.test_objects}) std::sort(v->begin(), v->end());
  return s;
}

std::vector<std::int64_t> repeat_rows_by_source(const std::vector<std::int64_t>& rows,
                                                const std::vector<std::int32_t>& object_of_row,
                                                const std::vector<std::string>& object_source,
                                                const std::map<std::string, int>& repeats) {
  if (repeats.empty()) return rows;
  std::set<std::string> recorded(object_source.begin(), object_source.end());
  std::string names;
  for (const auto& n : recorded) names += (names.empty() ? "" : ", ") + n;
  for (const auto& [source, r] : repeats) {
    VG_CHECK(r >= 1, "source_repeats." << source << " is " << r << ": a repeat count must be >= 1");
    VG_CHECK(recorded.count(source),
             "source_repeats names source '"
                 << source << "', but the data "
                 << (recorded.empty() ? std::string("records no object sources") : "records the sources " + names));
  }
  std::vector<std::int64_t> out;
  out.reserve(rows.size());
  for (std::int64_t row : rows) {
    VG_CHECK(row >= 0 && row < static_cast<std::int64_t>(object_of_row.size()),
             "repeat_rows_by_source: row " << row << " outside the " << object_of_row.size() << " rows");
    const std::int32_t obj = object_of_row[static_cast<size_t>(row)];
    VG_CHECK(obj >= 0 && obj < static_cast<std::int32_t>(object_source.size()),
             "repeat_rows_by_source: object " << obj << " has no recorded source (" << object_source.size()
                                              << " objects recorded)");
    auto it = repeats.find(object_source[static_cast<size_t>(obj)]);
    const int r = it == repeats.end() ? 1 : it->second;
    out.insert(out.end(), static_cast<size_t>(r), row);
  }
  return out;
}

void write_split_yaml(const std::string& path, const DatasetSplit& split) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "seed" << YAML::Value << split.options.seed;
  e << YAML::Key << "test_fraction" << YAML::Value << split.options.test_fraction;
  e << YAML::Key << "val_fraction" << YAML::Value << split.options.val_fraction;
  for (auto [key, v] : {std::pair<const char*, const std::vector<std::int32_t>*>{"train_objects", &split.train_objects},
                        {"val_objects", &split.val_objects},
                        {"test_objects", &split.test_objects}}) {
    e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (auto o : *v) e << o;
    e << YAML::EndSeq;
  }
  if (!split.by_source.empty()) {  // for people: the counts of each source's split
    e << YAML::Key << "by_source" << YAML::Value << YAML::BeginMap;
    for (const auto& g : split.by_source)
      e << YAML::Key << g.source << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "train" << YAML::Value
        << g.train << YAML::Key << "val" << YAML::Value << g.val << YAML::Key << "test" << YAML::Value << g.test
        << YAML::EndMap;
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  std::ofstream out(path);
  VG_CHECK(out, "split: cannot write " << path);
  out << e.c_str() << "\n";
  VG_CHECK(out.good(), "split: write to " << path << " failed");
}

DatasetSplit read_split_yaml(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    VG_FAIL("split " << path << ": no such file");
  } catch (const YAML::Exception& e) {
    VG_FAIL("split " << path << ": not valid YAML (" << e.what() << ")");
  }
  VG_CHECK(root.IsMap(), "split " << path << ": expected a map with train_objects, val_objects, test_objects");
  DatasetSplit s;
  try {
    if (root["seed"]) s.options.seed = root["seed"].as<std::uint64_t>();
    if (root["test_fraction"]) s.options.test_fraction = root["test_fraction"].as<double>();
    if (root["val_fraction"]) s.options.val_fraction = root["val_fraction"].as<double>();
    for (auto [key, v] : {std::pair<const char*, std::vector<std::int32_t>*>{"train_objects", &s.train_objects},
                          {"val_objects", &s.val_objects},
                          {"test_objects", &s.test_objects}}) {
      VG_CHECK(root[key], "split " << path << ": missing key '" << key << "'");
      *v = root[key].as<std::vector<std::int32_t>>();
      std::sort(v->begin(), v->end());
    }
  } catch (const YAML::Exception& e) {
    VG_FAIL("split " << path << ": wrong value type (" << e.what() << ")");
  }
  std::set<std::int32_t> seen;
  for (auto o : s.objects(SplitPart::kAll))
    VG_CHECK(seen.insert(o).second, "split " << path << ": object " << o << " is listed in two parts");
  return s;
}

}  // namespace voxgrasp
