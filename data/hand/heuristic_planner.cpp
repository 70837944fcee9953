// Heuristic side / overhead preshapes around the object's box.
#include "data/hand/heuristic_planner.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <yaml-cpp/yaml.h>

#include "core/config_keys.h"
#include "core/error.h"
#include "data/hand/hand_collision.h"

namespace voxgrasp {

bool HeuristicPlannerOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "heuristic planner options: " + m;
    return false;
  };
  if (!(overhead_probability >= 0.0 && overhead_probability <= 1.0))
    return fail("overhead_probability must be in [0, 1]");
  if (!(prefer_narrow_probability >= 0.0 && prefer_narrow_probability <= 1.0))
    return fail("prefer_narrow_probability must be in [0, 1]");
  if (!(thumb_down_probability >= 0.0 && thumb_down_probability <= 1.0))
    return fail("thumb_down_probability must be in [0, 1]");
  if (!(standoff_min <= standoff_max) || !(overhead_standoff_min <= overhead_standoff_max))
    return fail("standoff ranges must have min <= max");
  if (!(position_noise >= 0.0) || !(orientation_noise >= 0.0)) return fail("noise must be >= 0");
  if (joint_lower.size() != joint_upper.size())
    return fail("joint_lower has " + std::to_string(joint_lower.size()) + " values, joint_upper " +
                std::to_string(joint_upper.size()));
  for (size_t k = 0; k < joint_lower.size(); ++k)
    if (!(joint_lower[k] <= joint_upper[k])) return fail("joint range " + std::to_string(k) + " has lower > upper");
  if (!(pinch_probability >= 0.0 && pinch_probability <= 1.0)) return fail("pinch probability must be in [0, 1]");
  if (!std::isfinite(pinch_height)) return fail("pinch height must be a number");
  if (!(pinch_table_clearance >= 0.0) || !std::isfinite(pinch_table_clearance))
    return fail("pinch table_clearance must be a finite number >= 0");
  if (pinch_draws < 1) return fail("pinch draws must be >= 1");
  if (!(pinch_opening_margin >= 0.0) || !std::isfinite(pinch_opening_margin))
    return fail("pinch opening_margin must be a finite number >= 0");
  if (pinch_joint_lower.size() != pinch_joint_upper.size())
    return fail("pinch_joint_lower has " + std::to_string(pinch_joint_lower.size()) + " values, pinch_joint_upper " +
                std::to_string(pinch_joint_upper.size()));
  for (size_t k = 0; k < pinch_joint_lower.size(); ++k)
    if (!(pinch_joint_lower[k] <= pinch_joint_upper[k]))
      return fail("pinch joint range " + std::to_string(k) + " has lower > upper");
  return true;
}

void HeuristicPlannerOptions::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), why);
}

HeuristicPlannerOptions load_heuristic_planner_options(const std::string& hand_yaml_path, const HandModel& hand) {
  HeuristicPlannerOptions o;
  YAML::Node root;
  try {
    root = YAML::LoadFile(hand_yaml_path);
  } catch (const YAML::Exception& e) {
    VG_FAIL("hand YAML " << hand_yaml_path << ": cannot read: " << e.what());
  }
  YAML::Node n = root["heuristic_planner"];
  if (!n) return o;
  const std::string src = "hand YAML " + hand_yaml_path + ": heuristic_planner.";
  // The number at node[key], if given; `path` names the node's keys in errors ("" or "pinch.").
  auto number_at = [&](const YAML::Node& node, const std::string& path, const char* key, double* out) {
    if (!node[key]) return;
    try {
      *out = node[key].as<double>();
    } catch (const YAML::Exception&) {
      VG_FAIL(src << path << key << " must be a number");
    }
  };
  auto num = [&](const char* key, double* out) { number_at(n, "", key, out); };
  auto range = [&](const YAML::Node& r, const std::string& key, double* lo, double* hi) {
    VG_CHECK(r.IsSequence() && r.size() == 2, src << key << " must be [lower, upper]");
    try {
      *lo = r[0].as<double>();
      *hi = r[1].as<double>();
    } catch (const YAML::Exception&) {
      VG_FAIL(src << key << " must be [lower, upper] numbers");
    }
  };
  // A map key as a name; a key that is itself a list or map is one error naming where it is.
  auto key_name = [&](const YAML::Node& k, const std::string& where) {
    VG_CHECK(k.IsScalar(), src << where << ": keys must be names");
    return k.as<std::string>();
  };
  std::set<std::string> known = {"overhead_probability",
                                 "standoff",
                                 "overhead_standoff",
                                 "grasp_point_offset",
                                 "overhead_grasp_point_offset",
                                 "table_clearance",
                                 "thumb_down_probability",
                                 "prefer_narrow_probability",
                                 "position_noise",
                                 "orientation_noise",
                                 "joints",
                                 "pinch"};
  std::vector<std::string> keys;
  for (const auto& kv : n) keys.push_back(key_name(kv.first, "heuristic_planner"));
  check_known_keys(keys, known, src, "", KeyNaming::kPath);
  num("overhead_probability", &o.overhead_probability);
  if (n["standoff"]) range(n["standoff"], "standoff", &o.standoff_min, &o.standoff_max);
  if (n["overhead_standoff"])
    range(n["overhead_standoff"], "overhead_standoff", &o.overhead_standoff_min, &o.overhead_standoff_max);
  num("grasp_point_offset", &o.grasp_point_offset);
  num("overhead_grasp_point_offset", &o.overhead_grasp_point_offset);
  num("table_clearance", &o.table_clearance);
  num("thumb_down_probability", &o.thumb_down_probability);
  num("prefer_narrow_probability", &o.prefer_narrow_probability);
  num("position_noise", &o.position_noise);
  num("orientation_noise", &o.orientation_noise);
  // A map of preshape names to [lower, upper] over the hand's preshape ranges.
  auto joint_map = [&](const YAML::Node& j, const std::string& key, std::vector<double>* lower,
                       std::vector<double>* upper) {
    VG_CHECK(j.IsMap(), src << key << " must map preshape names to [lower, upper]");
    for (const auto& p : hand.preshape()) {
      lower->push_back(p.lower);
      upper->push_back(p.upper);
    }
    for (const auto& kv : j) {
      const std::string name = key_name(kv.first, key);
      int k = -1;
      for (int i = 0; i < hand.num_preshape(); ++i)
        if (hand.preshape()[i].name == name) k = i;
      VG_CHECK(k >= 0, src << key << "." << name << ": not a preshape joint of hand '" << hand.name() << "'");
      range(kv.second, key + "." + name, &(*lower)[k], &(*upper)[k]);
    }
  };
  if (YAML::Node j = n["joints"]) joint_map(j, "joints", &o.joint_lower, &o.joint_upper);
  if (YAML::Node pinch = n["pinch"]) {
    VG_CHECK(pinch.IsMap(),
             src << "pinch must be a map (height, probability, table_clearance, opening_margin, draws, joints)");
    std::vector<std::string> pinch_keys;
    for (const auto& kv : pinch) pinch_keys.push_back(key_name(kv.first, "pinch"));
    check_known_keys(pinch_keys, {"height", "probability", "table_clearance", "opening_margin", "draws", "joints"},
                     src + "pinch.", "", KeyNaming::kPath);
    number_at(pinch, "pinch.", "height", &o.pinch_height);
    number_at(pinch, "pinch.", "probability", &o.pinch_probability);
    number_at(pinch, "pinch.", "table_clearance", &o.pinch_table_clearance);
    number_at(pinch, "pinch.", "opening_margin", &o.pinch_opening_margin);
    if (pinch["draws"]) {
      try {
        o.pinch_draws = pinch["draws"].as<int>();
      } catch (const YAML::Exception&) {
        VG_FAIL(src << "pinch.draws must be a whole number");
      }
    }
    if (YAML::Node j = pinch["joints"]) joint_map(j, "pinch.joints", &o.pinch_joint_lower, &o.pinch_joint_upper);
  }
  o.validate();
  return o;
}

HeuristicPlanner::HeuristicPlanner(std::shared_ptr<const HandModel> hand, const HeuristicPlannerOptions& options)
    : hand_(std::move(hand)), options_(options) {
  VG_CHECK(hand_ != nullptr, "HeuristicPlanner: no hand model");
  options_.validate();
  const int P = hand_->num_preshape();
  // The hand's preshape ranges intersected with the given ones (empty: the hand's).
  auto sampling_ranges = [&](const std::vector<double>& lo, const std::vector<double>& hi, const char* what,
                             Eigen::VectorXd* lower, Eigen::VectorXd* upper) {
    VG_CHECK(lo.empty() || static_cast<int>(lo.size()) == P,
             "heuristic planner options: " << what << " ranges have " << lo.size() << " values, expected " << P
                                           << " (the hand's preshape joints)");
    lower->resize(P);
    upper->resize(P);
    for (int k = 0; k < P; ++k) {
      const PreshapeJoint& pj = hand_->preshape()[k];
      (*lower)[k] = pj.lower;
      (*upper)[k] = pj.upper;
      if (lo.empty()) continue;
      (*lower)[k] = std::max((*lower)[k], lo[k]);
      (*upper)[k] = std::min((*upper)[k], hi[k]);
      VG_CHECK((*lower)[k] <= (*upper)[k], "heuristic planner options: " << what << " range of '" << pj.name << "' ["
                                                                         << lo[k] << ", " << hi[k]
                                                                         << "] misses the hand's preshape range ["
                                                                         << pj.lower << ", " << pj.upper << "]");
    }
  };
  sampling_ranges(options_.joint_lower, options_.joint_upper, "joint", &lower_, &upper_);
  sampling_ranges(options_.pinch_joint_lower, options_.pinch_joint_upper, "pinch joint", &pinch_lower_, &pinch_upper_);
  tips_ = fingertip_spheres(*hand_, &thumb_);
  span_ = thumb_finger_span(*hand_, lower_, upper_);
}

std::vector<int> fingertip_spheres(const HandModel& hand, int* thumb) {
  std::vector<int> tips;
  *thumb = -1;
  for (size_t f = 0; f < hand.fingers().size(); ++f) {
    const Finger& finger = hand.fingers()[f];
    int tip = -1;
    for (int link : finger.links)
      for (int si : hand.links()[static_cast<size_t>(link)].shapes)
        if (hand.shapes()[static_cast<size_t>(si)].kind == HandShape::Kind::kSphere) tip = si;
    VG_CHECK(tip >= 0, "hand '" << hand.name() << "': finger '" << finger.name << "' has no fingertip sphere");
    if (finger.name == "thumb") *thumb = static_cast<int>(tips.size());
    tips.push_back(tip);
  }
  VG_CHECK(*thumb >= 0, "hand '" << hand.name() << "' has no finger named 'thumb'");
  return tips;
}

double thumb_finger_span(const HandModel& hand, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  int thumb = -1;
  const std::vector<int> tips = fingertip_spheres(hand, &thumb);
  const int P = hand.num_preshape();
  int combos = 1;
  for (int k = 0; k < P; ++k) combos *= 3;
  double widest = 0.0;
  HandWorkspace ws;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<int>(hand.joints().size()));
  for (int c = 0; c < combos; ++c) {
    for (int k = 0, rest = c; k < P; ++k, rest /= 3)
      q[hand.preshape()[k].joint] = lower[k] + 0.5 * (rest % 3) * (upper[k] - lower[k]);
    hand.forward_kinematics(Eigen::Isometry3d::Identity(), hand.clamp_to_limits(q), &ws);
    const HandShape& ts = hand.shapes()[static_cast<size_t>(tips[static_cast<size_t>(thumb)])];
    const Eigen::Vector3d tp = ws.shape_poses[static_cast<size_t>(tips[static_cast<size_t>(thumb)])].translation();
    for (size_t f = 0; f < tips.size(); ++f) {
      if (static_cast<int>(f) == thumb) continue;
      const HandShape& fs = hand.shapes()[static_cast<size_t>(tips[f])];
      const double gap =
          (ws.shape_poses[static_cast<size_t>(tips[f])].translation() - tp).norm() - ts.radius - fs.radius;
      widest = std::max(widest, gap);
    }
  }
  return widest;
}

PlannedGrasp HeuristicPlanner::sample(const Eigen::Vector3d& size, Rng& rng, int type) const {
  VG_CHECK(size.allFinite() && (size.array() > 0).all(),
           "heuristic planner: object size " << size.transpose() << " must be positive");
  const HeuristicPlannerOptions& o = options_;
  const PalmFrame& palm = hand_->palm();
  const bool overhead = type < 0 ? rng.bernoulli(o.overhead_probability) : type == 1;
  // Palm directions in the palm frame; sign so that fingers = s · normal × thumb.
  const Eigen::Vector3d n_p = palm.normal, t_p = palm.thumb, f_p = palm.fingers;
  const double s = f_p.dot(n_p.cross(t_p)) >= 0.0 ? 1.0 : -1.0;
  Eigen::Matrix3d palm_basis;
  palm_basis << n_p, t_p, f_p;
  const Eigen::Vector3d half = 0.5 * size;

  Eigen::Vector3d n, t, f, g;  // object-frame directions and grasp point
  bool pinch = false;          // an overhead pinch of a low object
  if (!overhead) {
    int face = static_cast<int>(rng.integer(0, 3));
    if (rng.bernoulli(o.prefer_narrow_probability)) {
      // Fingers along the narrower horizontal axis: face normal along the wider one.
      int wide = size.x() >= size.y() ? 0 : 1;
      face = 2 * wide + face % 2;
    }
    // The hand closes across the other horizontal axis: take the other faces when that one is
    // too wide and they fit.
    if (size[1 - face / 2] > span_ && size[face / 2] <= span_) face = 2 * (1 - face / 2) + face % 2;
    int axis = face / 2;
    double sign = face % 2 == 0 ? 1.0 : -1.0;
    Eigen::Vector3d out = sign * Eigen::Vector3d::Unit(axis);
    n = -out;
    t = Eigen::Vector3d(0, 0, rng.bernoulli(o.thumb_down_probability) ? -1.0 : 1.0);
    f = s * n.cross(t);
    double standoff = rng.uniform(o.standoff_min, o.standoff_max);
    g = out * (half[axis] + standoff);
  } else {
    int dir = static_cast<int>(rng.integer(0, 3));
    if (rng.bernoulli(o.prefer_narrow_probability)) {
      int narrow = size.x() <= size.y() ? 0 : 1;
      dir = 2 * narrow + dir % 2;
    }
    if (size[dir / 2] > span_ && size[1 - dir / 2] <= span_)
      dir = 2 * (1 - dir / 2) + dir % 2;  // closes across dir's axis
    n = -Eigen::Vector3d::UnitZ();
    f = (dir % 2 == 0 ? 1.0 : -1.0) * Eigen::Vector3d::Unit(dir / 2);
    t = s * f.cross(n);
    pinch = pinches(size) && rng.bernoulli(o.pinch_probability);
    double standoff = pinch ? 0.0 : rng.uniform(o.overhead_standoff_min, o.overhead_standoff_max);
    g = Eigen::Vector3d(0, 0, half.z() + standoff);
  }
  Eigen::Matrix3d obj_basis;
  obj_basis << n, t, f;
  Eigen::Matrix3d R = obj_basis * palm_basis.transpose();  // object_from_palm rotation
  const double offset =
      overhead && o.overhead_grasp_point_offset >= 0.0 ? o.overhead_grasp_point_offset : o.grasp_point_offset;
  const Eigen::Vector3d g_palm = palm.center + offset * f_p;

  // Perturb: rotate about the grasp point, then shift.
  Eigen::Vector3d rv(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  rv *= o.orientation_noise;
  Eigen::Matrix3d dR =
      rv.norm() > 0 ? Eigen::AngleAxisd(rv.norm(), rv.normalized()).toRotationMatrix() : Eigen::Matrix3d::Identity();
  R = dR * R;
  Eigen::Vector3d shift(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  g += o.position_noise * shift;
  Eigen::Vector3d p = g - R * g_palm;

  PlannedGrasp out;
  out.type = overhead ? GraspType::kOverhead : GraspType::kSide;
  out.theta = Eigen::VectorXd::Zero(hand_->grasp_dims());  // pose entries are set below
  const Eigen::VectorXd& lower = pinch ? pinch_lower_ : lower_;
  const Eigen::VectorXd& upper = pinch ? pinch_upper_ : upper_;
  for (int k = 0; k < hand_->num_preshape(); ++k) out.theta[6 + k] = rng.uniform(lower[k], upper[k]);

  TablePlane table;  // z = -half.z in the object frame
  table.normal = Eigen::Vector3d::UnitZ();
  table.offset = half.z();
  // The preshaped hand at rotation R and palm position `at`: its lowest shape's height above the
  // table (metres); ws gets the shapes' poses.
  HandWorkspace ws;
  auto lowest = [&](const Eigen::Vector3d& at) {
    Eigen::Isometry3d object_from_palm = Eigen::Isometry3d::Identity();
    object_from_palm.linear() = R;
    object_from_palm.translation() = at;
    GraspConfig cfg = grasp_from_vector(*hand_, out.theta, out.type);
    hand_->forward_kinematics(object_from_palm, hand_->clamp_to_limits(cfg.joints), &ws);
    double low = 1e9;
    for (size_t si = 0; si < hand_->shapes().size(); ++si)
      low = std::min(low, shape_table_height(hand_->shapes()[si], ws.shape_poses[si], table));
    return low;
  };
  if (pinch) {
    // Pinch preshapes are drawn until the opening (along the fingers, from the thumb tip's sphere
    // to the nearest other tip's) exceeds the box's extent along the fingers by 2 margins; when
    // no draw does, the widest one is kept.
    const Eigen::Vector3d along = R * f_p;  // the finger direction in the object frame
    const double extent = (along.array().abs() * size.array()).sum();
    // Finger fi's fingertip sphere (centre in the object frame, as ws last placed it; radius).
    auto tip_at = [&](size_t fi) { return ws.shape_poses[static_cast<size_t>(tips_[fi])].translation(); };
    auto tip_radius = [&](size_t fi) { return hand_->shapes()[static_cast<size_t>(tips_[fi])].radius; };
    const size_t thumb = static_cast<size_t>(thumb_);
    auto opening = [&] {
      double gap = 1e9;
      for (size_t fi = 0; fi < tips_.size(); ++fi)
        if (fi != thumb)
          gap = std::min(gap, along.dot(tip_at(fi) - tip_at(thumb)) - tip_radius(fi) - tip_radius(thumb));
      return gap;
    };
    Eigen::VectorXd widest = out.theta;
    lowest(Eigen::Vector3d::Zero());
    double widest_gap = opening();
    for (int draw = 1; draw < o.pinch_draws && widest_gap < extent + 2.0 * o.pinch_opening_margin; ++draw) {
      for (int k = 0; k < hand_->num_preshape(); ++k) out.theta[6 + k] = rng.uniform(lower[k], upper[k]);
      lowest(Eigen::Vector3d::Zero());
      const double gap = opening();
      if (gap > widest_gap) {
        widest_gap = gap;
        widest = out.theta;
      }
    }
    out.theta = widest;
    // The box centre (plus the x-y noise) midway between the thumb tip and the other tips; the
    // lowest shape at the pinch clearance (the table is horizontal, so heights shift with p.z).
    const double low = lowest(Eigen::Vector3d::Zero());
    Eigen::Vector3d others = Eigen::Vector3d::Zero();
    for (size_t fi = 0; fi < tips_.size(); ++fi)
      if (fi != thumb) others += tip_at(fi);
    others /= static_cast<double>(tips_.size() - 1);
    const Eigen::Vector3d mid = 0.5 * (tip_at(thumb) + others);
    p = Eigen::Vector3d(g.x() - mid.x(), g.y() - mid.y(), o.pinch_table_clearance - low);
  } else {
    // Keep the whole preshaped hand `table_clearance` above the table: lift it.
    const double low = lowest(p);
    if (low < o.table_clearance) p.z() += o.table_clearance - low;
  }
  out.theta.head<3>() = p;
  out.theta.segment<3>(3) = grasp_vector_angles(*hand_, R, out.type);
  return out;
}

}  // namespace voxgrasp
