// Grasp-set counts by type and outcome; see grasp_set_summary.h.
#include "data/datagen/grasp_set_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "core/error.h"

namespace voxgrasp {

std::int64_t GraspSetSummary::rows(int type) const {
  std::int64_t n = 0;
  for (int t = 0; t < kTypes; ++t) {
    if (type >= 0 && t != type) continue;
    for (int o = 0; o < kOutcomes; ++o) n += count[t][o];
    n += failed_unknown[t];
  }
  return n;
}

std::int64_t GraspSetSummary::outcome(GraspOutcome o, int type) const {
  std::int64_t n = 0;
  for (int t = 0; t < kTypes; ++t)
    if (type < 0 || t == type) n += count[t][static_cast<int>(o)];
  return n;
}

std::string GraspSetSummary::table(const std::string& indent) const {
  const bool unknown = failed_unknown[0] + failed_unknown[1] > 0;
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-10s %8s %8s %10s %11s %8s %8s", "type", "grasps", "held", "collision",
                "no_contact", "slipped", "pushed");
  out += indent + line + (unknown ? "  failed (?)" : "") + "\n";
  static const char* names[] = {"side", "overhead", "all"};
  for (int t : {0, 1, -1}) {
    const std::int64_t n = rows(t);
    auto pct = [&](std::int64_t k) { return n > 0 ? 100.0 * static_cast<double>(k) / static_cast<double>(n) : 0.0; };
    std::snprintf(line, sizeof line, "%-10s %8lld %7.1f%% %9.1f%% %10.1f%% %7.1f%% %7.1f%%", names[t < 0 ? 2 : t],
                  static_cast<long long>(n), pct(held(t)), pct(outcome(GraspOutcome::kCollision, t)),
                  pct(outcome(GraspOutcome::kNoContact, t)), pct(outcome(GraspOutcome::kSlipped, t)),
                  pct(outcome(GraspOutcome::kPushed, t)));
    out += indent + line;
    if (unknown) {
      const std::int64_t u = t < 0 ? failed_unknown[0] + failed_unknown[1] : failed_unknown[t];
      std::snprintf(line, sizeof line, " %10.1f%%", pct(u));
      out += line;
    }
    out += "\n";
  }
  return out;
}

namespace {

void check_columns(const GraspSet& s, const char* what) {
  const auto n = static_cast<size_t>(s.rows);
  VG_CHECK(s.rows >= 0 && s.label.size() == n && s.type.size() == n && s.scene.size() == n &&
               (s.outcome.empty() || s.outcome.size() == n),
           what << ": " << s.rows << " rows but " << s.label.size() << " labels, " << s.type.size() << " types, "
                << s.outcome.size() << " outcomes, " << s.scene.size() << " scenes");
}

// Counts row i of s into sum (not its scene).
void count_row(const GraspSet& s, size_t i, GraspSetSummary* sum) {
  const int t = s.type[i];
  VG_CHECK(t == 0 || t == 1, "summarize_grasp_set: type[" << i << "] is " << t << ", expected 0 or 1");
  if (!s.outcome.empty()) {
    const int o = s.outcome[i];
    VG_CHECK(o >= 0 && o < GraspSetSummary::kOutcomes,
             "summarize_grasp_set: outcome[" << i << "] is " << o << ", expected 0..4");
    ++sum->count[t][o];
  } else if (s.label[i]) {
    ++sum->count[t][static_cast<int>(GraspOutcome::kHeld)];
  } else {
    ++sum->failed_unknown[t];
  }
}

// grasp_height_table over `rows` of s (all rows when null).
std::string height_table_of_rows(const GraspSet& s, double bin, const std::vector<std::int64_t>* rows) {
  check_columns(s, "grasp_height_table");
  VG_CHECK(bin > 0.0, "grasp_height_table: bin is " << bin << " m, must be > 0");
  VG_CHECK(s.size.size() == static_cast<size_t>(s.rows) * 3,
           "grasp_height_table: " << s.rows << " rows but " << s.size.size() / 3 << " sizes");
  std::map<std::pair<int, long>, GraspSetSummary> bins;  // (type, bin index)
  const size_t n = rows ? rows->size() : static_cast<size_t>(s.rows);
  for (size_t k = 0; k < n; ++k) {
    const size_t i = rows ? static_cast<size_t>((*rows)[k]) : k;
    // 1e-6 of a bin: heights stored as float (0.02f is 0.0199999996) land in the bin they name.
    const long b = static_cast<long>(std::floor(static_cast<double>(s.size[3 * i + 2]) / bin + 1e-6));
    count_row(s, i, &bins[{s.type[i], b}]);
  }
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "%-9s %10s %9s %8s %10s %11s %8s %8s\n", "type", "height cm", "grasps", "held",
                "collision", "no_contact", "slipped", "pushed");
  out << line;
  for (const auto& [key, g] : bins) {
    const double count = static_cast<double>(g.rows());
    char range[64];
    std::snprintf(range, sizeof range, "%g-%g", 100.0 * bin * static_cast<double>(key.second),
                  100.0 * bin * static_cast<double>(key.second + 1));
    auto share = [&](GraspOutcome o) { return 100.0 * static_cast<double>(g.outcome(o)) / count; };
    std::snprintf(line, sizeof line, "%-9s %10s %9lld %7.1f%% %9.1f%% %10.1f%% %7.1f%% %7.1f%%\n",
                  key.first ? "overhead" : "side", range, static_cast<long long>(g.rows()),
                  100.0 * static_cast<double>(g.held()) / count, share(GraspOutcome::kCollision),
                  share(GraspOutcome::kNoContact), share(GraspOutcome::kSlipped), share(GraspOutcome::kPushed));
    out << line;
  }
  return out.str();
}

}  // namespace

GraspSetSummary summarize_grasp_set(const GraspSet& s) {
  check_columns(s, "summarize_grasp_set");
  GraspSetSummary sum;
  for (size_t i = 0; i < static_cast<size_t>(s.rows); ++i) {
    count_row(s, i, &sum);
    if (i == 0 || s.scene[i] != s.scene[i - 1]) ++sum.scenes;  // a scene's rows are contiguous
  }
  return sum;
}

std::vector<GraspSetSummary> summarize_grasp_set_by_object(const GraspSet& s, std::int32_t num_objects) {
  check_columns(s, "summarize_grasp_set_by_object");
  VG_CHECK(s.object.size() == static_cast<size_t>(s.rows),
           "summarize_grasp_set_by_object: " << s.rows << " rows but " << s.object.size() << " object indices");
  std::vector<GraspSetSummary> out(static_cast<size_t>(std::max(num_objects, 0)));
  for (size_t i = 0; i < static_cast<size_t>(s.rows); ++i) {
    const std::int32_t o = s.object[i];
    VG_CHECK(o >= 0 && o < num_objects, "summarize_grasp_set_by_object: object["
                                            << i << "] is " << o << ", the file has " << num_objects << " objects");
    count_row(s, i, &out[static_cast<size_t>(o)]);
    if (i == 0 || s.scene[i] != s.scene[i - 1] || s.object[i] != s.object[i - 1]) ++out[static_cast<size_t>(o)].scenes;
  }
  return out;
}

GraspSetSummary& GraspSetSummary::operator+=(const GraspSetSummary& other) {
  for (int t = 0; t < kTypes; ++t) {
    for (int o = 0; o < kOutcomes; ++o) count[t][o] += other.count[t][o];
    failed_unknown[t] += other.failed_unknown[t];
  }
  scenes += other.scenes;
  return *this;
}

std::string grasp_file_summary(const std::string& path, bool per_object, double height_bin) {
  // The height table reads the box sizes too; the rest needs the labels alone.
  const GraspSet set = height_bin > 0.0 ? read_grasp_set_without_grids(path) : read_grasp_labels(path);
  const GraspSetMeta meta = read_grasp_set_meta(path);
  std::int32_t objects = static_cast<std::int32_t>(meta.object_names.size());
  for (std::int32_t o : set.object) objects = std::max(objects, o + 1);
  const std::vector<GraspSetSummary> by_object = summarize_grasp_set_by_object(set, objects);
  const GraspSetSummary all = summarize_grasp_set(set);
  std::ostringstream out;
  out << path << ": " << set.rows << " grasps, " << objects << " objects, " << all.scenes
      << " scenes, grasp vector version " << set.grasp_vector_version << "\n";
  if (!meta.proposals_yaml.empty()) {  // the first line of the settings: the models folder
    const std::string first = meta.proposals_yaml.substr(0, meta.proposals_yaml.find('\n'));
    out << "  some grasps were planned (datagen proposals; `proposals` attribute): " << first << "\n";
  }
  out << all.table("  ");
  const bool sourced = meta.object_source.size() == static_cast<size_t>(objects);
  auto source_of = [&](std::int32_t o) {
    return sourced ? meta.object_source[static_cast<size_t>(o)] : std::string("-");
  };
  if (sourced) {
    std::map<std::string, std::pair<GraspSetSummary, int>> per_source;  // summary, objects
    for (std::int32_t o = 0; o < objects; ++o) {
      auto& e = per_source[source_of(o)];
      e.first += by_object[static_cast<size_t>(o)];
      ++e.second;
    }
    if (per_source.size() >= 2)
      for (const auto& [name, e] : per_source)
        out << "source " << name << " (" << e.second << " objects, " << e.first.scenes << " scenes):\n"
            << e.first.table("  ");
  }
  if (per_object) {
    char line[512];
    std::snprintf(line, sizeof line, "%6s  %-12s %6s %6s %9s %6s  %s\n", "object", "source", "side", "held", "overhead",
                  "held", "name");
    out << line;
    for (std::int32_t o = 0; o < objects; ++o) {
      const GraspSetSummary& g = by_object[static_cast<size_t>(o)];
      auto pct = [&](int t) {
        const std::int64_t n = g.rows(t);
        return n > 0 ? 100.0 * static_cast<double>(g.held(t)) / static_cast<double>(n) : 0.0;
      };
      const std::string name =
          static_cast<size_t>(o) < meta.object_names.size()
              ? std::filesystem::path(meta.object_names[static_cast<size_t>(o)]).filename().string()
              : std::string("?");
      std::snprintf(line, sizeof line, "%6d  %-12s %6lld %5.1f%% %9lld %5.1f%%  %s\n", o, source_of(o).c_str(),
                    static_cast<long long>(g.rows(0)), pct(0), static_cast<long long>(g.rows(1)), pct(1), name.c_str());
      out << line;
    }
  }
  if (height_bin > 0.0) {
    std::map<std::string, std::vector<std::int64_t>> rows_of_source;
    if (sourced)
      for (std::int64_t i = 0; i < set.rows; ++i)
        rows_of_source[source_of(set.object[static_cast<size_t>(i)])].push_back(i);
    if (rows_of_source.size() < 2) {
      out << height_table_of_rows(set, height_bin, nullptr);
    } else {
      for (const auto& [name, rows] : rows_of_source)
        out << "source " << name << ":\n" << height_table_of_rows(set, height_bin, &rows);
    }
  }
  return out.str();
}

std::string grasp_height_table(const GraspSet& s, double bin) { return height_table_of_rows(s, bin, nullptr); }

}  // namespace voxgrasp
