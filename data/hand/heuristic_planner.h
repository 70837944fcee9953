// The heuristic grasp planner used for data collection (after Lu et al. / Veres et al.): side and
// overhead preshapes sampled around the segmented object's box (object frame + size).
//
// Object frame (data/perception/object_frame.h): origin at the box centre, z up (table normal), the box
// [-size/2, size/2]; the table is the plane z = -size.z/2.
// Palm directions come from the hand YAML (PalmFrame): n = palm normal, f = finger direction,
// t = thumb side; the palm's "grasp point" is palm.center + grasp_point_offset · f (the spot in
// front of the palm that thumb and fingers close on).
// (grasp_point_offset for side grasps, overhead_grasp_point_offset for overhead ones)
//   side:     n = -(outward normal of one of the 4 vertical faces: with probability
//             prefer_narrow_probability one whose tangent horizontal extent is the smaller), t = up (thumb up) or down
//             with probability thumb_down_probability, f = t × n completes the frame; the grasp
//             point sits `standoff` in front of the face centre, at the face's centre height
//             raised, if needed, so the palm clears the table by `table_clearance`.
//   overhead: n = -z (palm facing down), f along ±x or ±y of the object (along the smaller
//             horizontal extent with probability prefer_narrow_probability), the grasp point above
//             the top face centre by `standoff`.
// Objects wider than the hand: the hand closes on the box's extent along the finger direction f
// (the width between thumb and fingers), so a side grasp on a face whose normal runs along one
// horizontal axis closes across the other one, and an overhead grasp with f along an axis closes
// across that axis. A face or finger axis is taken only when that extent is at most span() (the
// hand's thumb-to-finger span, below); when the chosen one does not fit and the other horizontal
// axis does, the other is taken instead (boxes that fit both ways sample as before). A box that
// fits neither way has no face the hand can enclose: fits() is false, and sample() then samples
// as before the rule (a grasp that cannot close on the box; the grasp job checks fits() first and
// skips such views and objects, data/datagen/hand_fit.h).
// Then uniform perturbations of position (± position_noise per axis) and orientation (a random
// rotation vector with components ± orientation_noise) and the 8 preshape joints sampled
// uniformly in their ranges (intersected with the hand's preshape ranges).
//   pinch (an overhead grasp of a low object): on a box at most `pinch_height` tall, an overhead
//             grasp is, with probability pinch_probability, a pinch at the table: the palm
//             faces down as above, the preshape joints come from the pinch ranges (the fingers
//             pointing down at the table, the thumb opposite them; drawn until the opening clears
//             the box, pinch_opening_margin below), and the palm is placed so that
//             the box centre (plus the x-y noise) lies, horizontally, midway between the thumb's
//             fingertip sphere and the mean of the other fingertip spheres, at the height that
//             puts the lowest hand shape pinch_table_clearance above the table. Closing then
//             brings the fingertips in from both sides near the table, below the top edges of an
//             object a few centimetres tall, where an overhead grasp from the top face touches
//             nothing or only the top.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "core/random.h"
#include "data/hand/grasp_config.h"
#include "data/hand/hand_model.h"

namespace voxgrasp {

struct HeuristicPlannerOptions {
  double overhead_probability = 0.5;  // chance of an overhead grasp (else side)
  double standoff_min = 0.0;          // m, palm-face gap before perturbation
  double standoff_max = 0.04;
  double overhead_standoff_min = 0.0;  // m, gap above the top face
  double overhead_standoff_max = 0.04;
  double grasp_point_offset = 0.03;           // m along the finger direction from palm.center (side)
  double overhead_grasp_point_offset = -1.0;  // the same for overhead grasps; < 0: grasp_point_offset
  double table_clearance = 0.01;              // m the palm keeps above the table (side grasps)
  double thumb_down_probability = 0.0;        // side grasps with the thumb down
  // Chance of choosing the approach so that the finger direction runs along the smaller
  // horizontal extent of the box (the width closed on between thumb and fingers); otherwise the
  // face (side) or finger axis (overhead) is uniform.
  double prefer_narrow_probability = 0.5;
  double position_noise = 0.01;     // m, uniform per axis
  double orientation_noise = 0.15;  // rad, uniform per rotation-vector component
  // Joint sampling ranges per preshape joint (radians), in the hand's preshape order; empty:
  // the hand's preshape ranges. Each range is intersected with the hand's preshape range.
  std::vector<double> joint_lower;
  std::vector<double> joint_upper;
  // The pinch of low objects (above). pinch_height <= 0: no pinches.
  double pinch_height = 0.0;             // m, the tallest box an overhead grasp may pinch
  double pinch_probability = 1.0;        // chance that such an overhead grasp is a pinch
  double pinch_table_clearance = 0.003;  // m, the lowest hand shape above the table
  // Pinch preshapes are drawn (up to pinch_draws times) until the opening between the thumb's
  // fingertip sphere and the nearest other one, along the fingers, exceeds the box's extent along
  // them by 2 × pinch_opening_margin; otherwise the widest draw is kept.
  double pinch_opening_margin = 0.005;  // m
  int pinch_draws = 8;
  // Pinch joint sampling ranges (radians, the hand's preshape order); empty: the hand's preshape
  // ranges. Each range is intersected with the hand's preshape range.
  std::vector<double> pinch_joint_lower;
  std::vector<double> pinch_joint_upper;

  bool IsValid(std::string* why) const;
  void validate() const;
};

struct PlannedGrasp {
  Eigen::VectorXd theta;  // [grasp_dims] grasp vector in the object frame
  GraspType type = GraspType::kSide;
};

// The `heuristic_planner` section of a hand YAML (configs/hands/allegro.yaml) over the defaults
// above; joint ranges are given by preshape name. Throws naming the file and key on bad input.
HeuristicPlannerOptions load_heuristic_planner_options(const std::string& hand_yaml_path, const HandModel& hand);

class HeuristicPlanner {
 public:
  HeuristicPlanner(std::shared_ptr<const HandModel> hand, const HeuristicPlannerOptions& options = {});

  // One grasp for the box `size` (metres, object frame as above). `type` < 0: random type.
  PlannedGrasp sample(const Eigen::Vector3d& size, Rng& rng, int type = -1) const;
  // The hand's thumb-to-finger span (metres): the widest gap between the surface of the thumb's
  // fingertip sphere and that of another finger's fingertip sphere over the preshapes this planner
  // samples (every preshape joint at the lower end, the middle and the upper end of its sampling
  // range, all other joints 0), from the hand's forward kinematics. The closing joints only
  // narrow the gap from there.
  double span() const { return span_; }
  // Whether overhead grasps of a box `size` tall may be pinches (pinch_height above).
  bool pinches(const Eigen::Vector3d& size) const { return size.z() <= options_.pinch_height; }
  // Whether some face fits: the smaller horizontal extent of `size` is at most span().
  bool fits(const Eigen::Vector3d& size) const { return std::min(size.x(), size.y()) <= span_; }
  GraspConfig to_config(const PlannedGrasp& g) const { return grasp_from_vector(*hand_, g.theta, g.type); }

  const HeuristicPlannerOptions& options() const { return options_; }

 private:
  std::shared_ptr<const HandModel> hand_;
  HeuristicPlannerOptions options_;
  Eigen::VectorXd lower_, upper_;              // [P] sampling ranges
  Eigen::VectorXd pinch_lower_, pinch_upper_;  // [P] pinch sampling ranges
  std::vector<int> tips_;                      // fingertip sphere per finger (fingertip_spheres)
  int thumb_ = -1;                             // the thumb's entry of tips_
  double span_ = 0.0;                          // metres, see span()
};

// The fingertip sphere of each finger of `hand` (shape indices, in finger order: the sphere on the
// finger's outermost link that has one); *thumb gets the entry of the finger named "thumb". Throws
// when the hand has no finger named "thumb" or a finger without a fingertip sphere.
std::vector<int> fingertip_spheres(const HandModel& hand, int* thumb);

// The thumb-to-finger span of `hand` over the preshape joint ranges [lower, upper] (radians, the
// hand's preshape order): HeuristicPlanner::span(). Throws when the hand has no finger named
// "thumb" or a finger without a fingertip sphere.
double thumb_finger_span(const HandModel& hand, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);

}  // namespace voxgrasp
