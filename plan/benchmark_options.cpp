// The benchmark's options and the names of its planners and parallel levels; see benchmark_options.h.
#include "plan/benchmark_options.h"

#include <algorithm>

#include <iterator>
#include <sstream>

#include "core/enum_names.h"
#include "core/error.h"
#include "data/datagen/view_pipeline.h"

namespace voxgrasp {

namespace {

constexpr EnumName<BenchmarkPlanner> kBenchmarkPlannerNames[] = {{BenchmarkPlanner::kHeuristic, "heuristic"},
                                                                 {BenchmarkPlanner::kUniform, "uniform"},
                                                                 {BenchmarkPlanner::kGmm, "gmm"},
                                                                 {BenchmarkPlanner::kMdn, "mdn"}};
static_assert(std::size(kBenchmarkPlannerNames) == kNumBenchmarkPlanners, "a name for every planner");
constexpr EnumName<BenchmarkParallel> kBenchmarkParallelNames[] = {{BenchmarkParallel::kTrials, "trials"},
                                                                   {BenchmarkParallel::kStarts, "starts"}};

}  // namespace

const char* benchmark_planner_name(BenchmarkPlanner p) { return enum_name(p, kBenchmarkPlannerNames); }

BenchmarkPlanner benchmark_planner_from_string(const std::string& name) {
  return enum_from_name(name, kBenchmarkPlannerNames, "benchmark: unknown planner");
}

const char* benchmark_parallel_name(BenchmarkParallel p) { return enum_name(p, kBenchmarkParallelNames); }

BenchmarkParallel benchmark_parallel_from_string(const std::string& name) {
  return enum_from_name(name, kBenchmarkParallelNames, "benchmark: unknown parallel level");
}

bool BenchmarkOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  std::string sub;
  if (mesh_paths.empty()) os << "no meshes";
  else if (models_dir.empty()) os << "no models folder";
  else if (!(mesh_scale > 0.0)) os << "mesh_scale must be > 0 (got " << mesh_scale << ")";
  else if (poses_per_object < 1) os << "poses_per_object must be >= 1 (got " << poses_per_object << ")";
  else if (types.empty()) os << "no grasp types";
  else if (planners.empty()) os << "no planners";
  else if (threads < 0) os << "threads must be >= 0 (got " << threads << ")";
  else if (!view_options_valid(scene, noise, render, perception, &sub)) os << sub;
  else if (!heuristic.IsValid(&sub)) os << sub;
  else if (!uniform.IsValid(&sub)) os << sub;
  else if (!simulator.IsValid(&sub)) os << sub;
  else if (uses_mujoco(judge) && !physics.IsValid(&sub)) os << sub;
  else if (uses_mujoco(judge) && !decomposition.IsValid(&sub)) os << "decomposition: " << sub;
  else if (!planner.IsValid(&sub)) os << sub;
  if (os.str().empty()) {
    for (size_t i = 0; i < planners.size(); ++i)
      for (size_t j = 0; j < i; ++j)
        if (planners[i] == planners[j]) os << "planner '" << benchmark_planner_name(planners[i]) << "' is listed twice";
    for (size_t i = 0; i < types.size(); ++i)
      for (size_t j = 0; j < i; ++j)
        if (types[i] == types[j]) os << "grasp type '" << grasp_type_name(types[i]) << "' is listed twice";
  }
  if (os.str().empty() && !montage_path.empty()) {
    if (std::find(planners.begin(), planners.end(), montage_planner) == planners.end())
      os << "montage planner '" << benchmark_planner_name(montage_planner) << "' is not among the planners run";
    else if (std::find(types.begin(), types.end(), montage_type) == types.end())
      os << "montage grasp type '" << grasp_type_name(montage_type) << "' is not among the types run";
  }
  if (why) *why = os.str();
  return os.str().empty();
}

void BenchmarkOptions::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), "benchmark: " << why);
}

}  // namespace voxgrasp
