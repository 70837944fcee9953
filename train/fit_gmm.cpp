#include "train/fit_gmm.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "train/evaluate.h"

namespace voxgrasp {

std::string GraspGmmFit::str() const {
  std::ostringstream os;
  os << "gmm: " << gmm.components() << " components on " << train_count << " grasps, " << summary.str()
     << "; train NLL " << train_nll;
  if (val_count > 0) os << ", validation NLL " << val_nll << " (" << val_count << " grasps)";
  return os.str();
}

GraspGmmFit fit_grasp_gmm(const GraspSet& set, const std::vector<std::int64_t>& train_rows,
                          const std::vector<std::int64_t>& val_rows, const GmmOptions& options) {
  options.validate();
  VG_CHECK(static_cast<int>(train_rows.size()) >= options.components,
           "fit gmm: " << train_rows.size() << " training grasps for " << options.components << " components");
  GraspGmmFit fit;
  fit.gmm = Gmm::fit(config_matrix(set, train_rows), options, &fit.summary);
  fit.train_count = static_cast<std::int64_t>(train_rows.size());
  fit.val_count = static_cast<std::int64_t>(val_rows.size());
  fit.train_nll = gmm_mean_nll(fit.gmm, set, train_rows);
  fit.val_nll = val_rows.empty() ? std::numeric_limits<double>::quiet_NaN() : gmm_mean_nll(fit.gmm, set, val_rows);
  return fit;
}

}  // namespace voxgrasp
