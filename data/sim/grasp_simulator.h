// The grasp simulator (DESIGN.md "The grasp simulator"): labels a grasp on the true object mesh.
//   1. Place the hand at the preshape; a link penetrating the object or the table → "collision".
//   2. Close: each finger's closing joints move in small steps at their speeds (joint limits
//      clamp). A link that comes within `contact_distance` of the object stops itself and every
//      closing joint before it on its finger (the joints after it go on); a link reaching the table
//      stops the same way. A finger stops when all its closing joints are stopped or at limits.
//      Each contact event is located by bisection inside the step.
//      Pushing (push_distance > 0): the fingers close together, step by step. A link that
//      touches the object where no other contact opposes its push (no contact whose push into
//      the object, along the table, is within 60° of the opposite direction) does not stop: it
//      shoves the object along the table (the object translates with the contact point's motion
//      along the push), as a motor pressing on a free object does. Pushes mostly into the
//      table (or up) move nothing. Once the object has moved more than push_distance → "pushed".
//   3. Contacts: every hand shape within `contact_distance` of the object after closing gives a
//      contact: the closest point on the mesh and the normal from it towards the hand; Coulomb
//      friction cones (μ = `friction`) linearised with `cone_edges` edges.
//      Squeeze slip (squeeze_slip): a finger contact that the finger's continued closing would
//      push outside its friction cone, sliding up the surface, where the surface faces up (above
//      a round object's equator), slides up and off instead of pressing: it is dropped before the
//      lift test (slides_up_under_squeeze); none left → "slipped". MuJoCo's squeezing fingers
//      slide over the top of pinched spheres this way and lift nothing (docs/physics_judge.md).
//   4. Quasi-static lift test: the object's weight (mass from the options, or mesh volume ×
//      density) at its centre of mass, alone and with lateral (±x, ±y world) and torsional (±z
//      world) disturbances, each balanced by cone-edge forces α ∈ [0, force_limit / cone_edges]
//      (so a contact's normal force is at most `force_limit`): a bounded non-negative least-squares
//      problem per case (exact active-set BVLS by default, Ceres optional). Held = every case's residual wrench norm ≤
//      `residual_tolerance` × weight (torques divided by the object's radius).
// The Ferrari–Canny ε of the final contacts is stored with the verdict.
//
// The simulator works in the mesh's own frame; the caller gives the true pose of the mesh in the
// world (table z = 0, z up) and the palm pose in the world. Immutable and thread-safe.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <memory>
#include <string>
#include <vector>

#include "data/geometry/mesh.h"
#include "data/hand/grasp_config.h"
#include "data/hand/hand_collision.h"
#include "data/hand/hand_model.h"
#include "data/sim/grasp_quality.h"

namespace voxgrasp {

// How the lift test's bounded least squares is solved. kActiveSet: exact active-set BVLS
// (bounded_least_squares in grasp_quality.h), the default. kCeres: Ceres' trust-region solver
// with parameter bounds; measured on this problem (rank 6, 8·C unknowns, many bounds active) it
// stalls tens of iterations short of zero residual on feasible grasps and mislabels some as
// slipped, so it is kept for comparison only.
enum class LiftSolver { kActiveSet, kCeres };

// Squeeze slip applies where the outward surface normal points up by more than this (its z
// component, ~6°): contacts on vertical faces are left alone.
constexpr double kSqueezeSlipMinNormalUp = 0.1;

// True when a contact (outward unit `normal`) whose point the squeeze moves along `motion` slides
// up and off: the surface faces up (normal·up > kSqueezeSlipMinNormalUp), the motion lies outside
// the friction cone about the inward normal (angle > atan `friction`) and its part along the
// surface points up. Any frame; `up` is world +z in it.
bool slides_up_under_squeeze(const Eigen::Vector3d& normal, const Eigen::Vector3d& motion, const Eigen::Vector3d& up,
                             double friction);

struct SimulatorOptions {
  double friction = 0.5;                 // Coulomb friction coefficient μ
  int cone_edges = 8;                    // edges of the linearised friction cone
  double mass = 0.0;                     // kg; <= 0: density × mesh volume
  double density = 400.0;                // kg/m^3, used when mass <= 0
  double gravity = 9.81;                 // m/s^2
  double force_limit = 10.0;             // N, bound of each cone-edge force coefficient
  double lateral_disturbance = 0.25;     // lateral force, fraction of the weight (±x, ±y world)
  double torsional_disturbance = 0.25;   // torque about world z, fraction of weight × object radius
  double residual_tolerance = 0.02;      // held when every residual norm ≤ this × weight
  double contact_distance = 0.002;       // m: a link closer than this to the object touches it
  double penetration_tolerance = 0.001;  // m: placement overlaps deeper than this are collisions
  double closing_step = 0.04;            // rad per step for a joint of speed 1
  int max_closing_steps = 400;           // per finger
  int bisection_steps = 8;               // to locate a contact inside a step
  double push_distance = 0.02;           // m the object may be shoved while closing before "pushed"
                                         // (<= 0: no pushing, every touching link stops)
  bool squeeze_slip = false;             // drop the contacts that slide up under the squeeze (step 3 above)
  LiftSolver lift_solver = LiftSolver::kActiveSet;
  int solver_iterations = 200;    // Ceres iterations per lift case (kCeres)
  int quality_directions = 1000;  // directions sampled for Ferrari–Canny ε

  bool IsValid(std::string* why) const;
  void validate() const;  // throws voxgrasp::Error with IsValid's reason
};

enum class GraspOutcome { kHeld = 0, kCollision = 1, kNoContact = 2, kSlipped = 3, kPushed = 4 };
constexpr int kNumGraspOutcomes = 5;
// "held", "collision", "no_contact", "slipped", "pushed"
const char* grasp_outcome_name(GraspOutcome outcome);

// The object as the simulator sees it: its collision mesh and mass properties, mesh frame.
struct SimObject {
  std::shared_ptr<const CollisionMesh> collider;
  double volume = 0.0;  // m^3 (absolute)
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();
  double radius = 0.0;  // m, largest vertex distance from the centre of mass (torque scale)
  std::string name;
};
// Builds the BVH and mass properties once per mesh (shared by threads).
SimObject make_sim_object(const TriangleMesh& mesh);

struct SimulationResult {
  GraspOutcome outcome = GraspOutcome::kNoContact;
  std::string detail;                  // why, in words (e.g. the colliding link)
  std::vector<GraspContact> contacts;  // mesh frame
  Eigen::VectorXd preshape_joints;     // [J] as placed (clamped to the URDF limits)
  Eigen::VectorXd final_joints;        // [J] after closing
  double epsilon = 0.0;                // Ferrari–Canny ε (L1, sampled), 0 without closure
  double worst_residual = 0.0;         // largest relative residual over the lift cases
  int worst_case = -1;                 // which case (0 weight, 1-4 lateral, 5-6 torsion)
  double mass = 0.0;                   // kg used
  int closing_steps = 0;               // steps taken by all fingers together
  double push = 0.0;                   // m the closing shoved the object along the table

  explicit operator bool() const { return outcome == GraspOutcome::kHeld; }
  std::string str() const;  // one line
};

class GraspSimulator {
 public:
  GraspSimulator(std::shared_ptr<const HandModel> hand, const SimulatorOptions& options = {});

  // world_from_mesh: true pose of the mesh; world_from_palm: palm pose; joints [J] at the preshape.
  SimulationResult simulate(const SimObject& object, const Eigen::Isometry3d& world_from_mesh,
                            const Eigen::Isometry3d& world_from_palm, const Eigen::VectorXd& joints) const;
  // A grasp given in an object frame (e.g. the perceived one) whose pose in the world is
  // world_from_object: palm in world = world_from_object · grasp.object_from_palm.
  SimulationResult simulate(const SimObject& object, const Eigen::Isometry3d& world_from_mesh,
                            const Eigen::Isometry3d& world_from_object, const GraspConfig& grasp) const;

  const HandModel& hand() const { return *hand_; }
  const SimulatorOptions& options() const { return options_; }

 private:
  std::shared_ptr<const HandModel> hand_;
  SimulatorOptions options_;
};

}  // namespace voxgrasp
