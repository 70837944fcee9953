// Grasp-set counts by type and outcome; see grasp_set_summary.h.
#include "data/datagen/grasp_set_summary.h"

#include <cstdio>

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

GraspSetSummary summarize_grasp_set(const GraspSet& s) {
  const auto n = static_cast<size_t>(s.rows);
  VG_CHECK(s.rows >= 0 && s.label.size() == n && s.type.size() == n && s.scene.size() == n &&
               (s.outcome.empty() || s.outcome.size() == n),
           "summarize_grasp_set: " << s.rows << " rows but " << s.label.size() << " labels, " << s.type.size()
                                   << " types, " << s.outcome.size() << " outcomes, " << s.scene.size() << " scenes");
  GraspSetSummary sum;
  for (size_t i = 0; i < n; ++i) {
    const int t = s.type[i];
    VG_CHECK(t == 0 || t == 1, "summarize_grasp_set: type[" << i << "] is " << t << ", expected 0 or 1");
    if (!s.outcome.empty()) {
      const int o = s.outcome[i];
      VG_CHECK(o >= 0 && o < GraspSetSummary::kOutcomes,
               "summarize_grasp_set: outcome[" << i << "] is " << o << ", expected 0..4");
      ++sum.count[t][o];
    } else if (s.label[i]) {
      ++sum.count[t][static_cast<int>(GraspOutcome::kHeld)];
    } else {
      ++sum.failed_unknown[t];
    }
    if (i == 0 || s.scene[i] != s.scene[i - 1]) ++sum.scenes;  // a scene's rows are contiguous
  }
  return sum;
}

}  // namespace voxgrasp
