#include "train/fit_gmm.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "train/evaluate.h"

namespace voxgrasp {

namespace {
constexpr const char* kTypeNames[] = {"side", "overhead"};  // grasp types 0 and 1 (DESIGN.md)
}  // namespace

int GraspGmmFit::iterations() const {
  int n = 0;
  for (const GmmFitSummary& s : summaries) n += s.iterations;
  return n;
}

bool GraspGmmFit::converged() const {
  for (const GmmFitSummary& s : summaries)
    if (!s.converged) return false;
  return !summaries.empty();
}

std::string GraspGmmFit::str() const {
  std::ostringstream os;
  os << "gmm (grasp vector version " << gmm.grasp_vector_version << "):";
  for (size_t i = 0; i < gmm.mixtures.size(); ++i) {
    if (gmm.mixtures.size() > 1) os << " " << kTypeNames[i] << ":";
    os << " " << gmm.mixtures[i].components() << " components, " << summaries[i].str() << ";";
  }
  os << " " << train_count << " grasps, train NLL " << train_nll;
  if (val_count > 0) os << ", validation NLL " << val_nll << " (" << val_count << " grasps)";
  return os.str();
}

GraspGmmFit fit_grasp_gmm(const GraspSet& set, const std::vector<std::int64_t>& train_rows,
                          const std::vector<std::int64_t>& val_rows, const GmmOptions& options) {
  options.validate();
  GraspGmmFit fit;
  fit.gmm.grasp_vector_version = set.grasp_vector_version;
  const int mixtures = set.grasp_vector_version >= 2 ? 2 : 1;
  for (int t = 0; t < mixtures; ++t) {
    std::vector<std::int64_t> rows;
    for (std::int64_t r : train_rows)
      if (mixtures == 1 || set.type[static_cast<size_t>(r)] == t) rows.push_back(r);
    const std::string which = mixtures == 1 ? "" : std::string(" ") + kTypeNames[t];
    VG_CHECK(static_cast<int>(rows.size()) >= options.components,
             "fit gmm: " << rows.size() << which << " training grasps for " << options.components << " components");
    fit.summaries.emplace_back();
    fit.gmm.mixtures.push_back(Gmm::fit(config_matrix(set, rows), options, &fit.summaries.back()));
  }
  fit.train_count = static_cast<std::int64_t>(train_rows.size());
  fit.val_count = static_cast<std::int64_t>(val_rows.size());
  fit.train_nll = gmm_mean_nll(fit.gmm, set, train_rows);
  fit.val_nll = val_rows.empty() ? std::numeric_limits<double>::quiet_NaN() : gmm_mean_nll(fit.gmm, set, val_rows);
  return fit;
}

}  // namespace voxgrasp
