// The physics judge: a grasp tested under dynamics in MuJoCo, the independent check of the
// quasi-static simulator (grasp_simulator.h). It shares nothing with that simulator but the hand
// description (HandModel: links, joints, limits, collision boxes and spheres, closing joints and
// speeds) and the object mesh. The protocol (configs/sim/physics.yaml, docs/physics_judge.md):
//   0. the object, a free body at the scene's pose, settles on the table (world z = 0) while the
//      hand waits far above;
//   1. the hand is placed at the preshape: a hand shape penetrating the object or the table
//      deeper than `penetration_limit` → collision;
//   2. closing: each closing joint's position target moves towards its upper limit at the hand
//      YAML's speed × `closing_speed`; when a link touches the object, the closing joints before
//      it on its finger hold their angle then (the quasi-static stopping rule); once every joint
//      holds or is at its limit, the holding joints squeeze together to `squeeze` past their
//      angle at contact, so the fingers press past contact until they stall, with torques capped
//      at the URDF's effort limits. The object moving more than `push_distance` meanwhile → pushed;
//      no hand-object contact at the end → no_contact;
//   3. the palm (a free body welded to a mocap target) lifts `lift_height` in `lift_time`;
//   4. a shake: ±`shake_amplitude` along world x, then y, then z, one sine period each;
//   5. held = the object is off the table and within `success_distance` and `success_angle` of
//      its pose relative to the palm at the end of closing; otherwise dropped.
// MuJoCo's headers stay inside physics_judge.cpp. A PhysicsScene (one compiled model of table,
// object and hand) is made once per object and shared by threads; each judge() call has its own
// MuJoCo data, so calls are thread-safe and deterministic (same input, same bits).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <memory>
#include <string>
#include <vector>

#include "data/geometry/mesh.h"
#include "data/hand/hand_model.h"

namespace voxgrasp {

struct PhysicsOptions {
  // World and contacts.
  double timestep = 0.004;               // s
  double gravity = 9.81;                 // m/s^2
  double friction = 0.5;                 // Coulomb μ (sliding) between the hand and the object
  double table_friction = 0.5;           // Coulomb μ between the object (or the hand) and the table
  double torsional_friction = 0.005;     // m, MuJoCo's torsional coefficient (condim 4)
  double density = 150.0;                // kg/m^3, used when mass <= 0 (the quasi-static setting)
  double mass = 0.0;                     // kg; <= 0: density × mesh volume
  double contact_time_constant = 0.008;  // s, MuJoCo solref time constant of contacts (>= 2 timesteps)
  double impratio = 10.0;                // MuJoCo's friction-to-normal impedance ratio (elliptic cones)
  int solver_iterations = 50;            // MuJoCo solver iterations per step
  std::string solver = "Newton";         // MuJoCo constraint solver: Newton, CG or PGS
  std::string cone = "elliptic";         // friction cones: elliptic or pyramidal
  // The hand.
  double joint_stiffness = 8.0;      // N·m/rad, position actuator gain kp
  double joint_damping = 0.05;       // N·m·s/rad
  double joint_armature = 0.001;     // kg·m², reflected rotor inertia per joint
  double torque_limit = 0.7;         // N·m, used for joints whose URDF effort is 0
  double link_density = 1000.0;      // kg/m^3 of the finger links' collision shapes
  double palm_mass = 0.4;            // kg
  double weld_time_constant = 0.01;  // s, solref of the palm-to-target weld
  // The protocol.
  double settle_time = 0.3;         // s, object alone on the table
  double penetration_limit = 0.01;  // m, deeper placement overlaps are collisions
  double closing_speed = 2.0;       // rad/s for a closing joint of speed 1 (hand YAML speeds)
  double squeeze = 0.1;             // rad past its angle at contact a holding joint squeezes to once
                                    // every joint holds (< 0: no holding, every target runs to its limit)
  double max_closing_time = 2.0;    // s, closing ends here if the fingers have not stalled
  double stall_velocity = 0.05;     // rad/s, every finger joint slower than this ...
  double stall_time = 0.1;          // s, ... for this long = stalled
  double push_distance = 0.02;      // m, object displacement while closing that counts as pushed
  double lift_height = 0.2;         // m
  double lift_time = 2.0;           // s
  double shake_amplitude = 0.03;    // m, along each world axis in turn
  double shake_period = 0.5;        // s, one sine period per axis
  double hold_time = 0.2;           // s, held still after the shake
  double success_distance = 0.05;   // m, object drift relative to the palm
  double success_angle = 0.2618;    // rad (15°)

  bool IsValid(std::string* why) const;
  void validate() const;  // throws voxgrasp::Error with IsValid's reason
};

enum class PhysicsOutcome { kHeld = 0, kDropped = 1, kPushed = 2, kCollision = 3, kNoContact = 4 };
const char* physics_outcome_name(PhysicsOutcome outcome);  // "held", "dropped", "pushed", "collision", "no_contact"

// The object as MuJoCo sees it: convex parts for collisions, mass properties from the mesh.
struct PhysicsObject {
  std::string name;
  std::vector<std::vector<Eigen::Vector3d>> parts;                // convex parts' vertices, mesh frame, metres
  std::string decomposition;                                      // how the parts were made ("hull", "hacd", ...)
  std::string warning;                                            // e.g. an open mesh judged by its hull ("" = none)
  double volume = 0.0;                                            // m^3, of the solid the mass comes from
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();       // mesh frame, metres
  Eigen::Matrix3d inertia_per_density = Eigen::Matrix3d::Zero();  // about the centre of mass, m^5
};

struct PhysicsResult {
  PhysicsOutcome outcome = PhysicsOutcome::kNoContact;
  std::string detail;                      // why, in words
  int contacts = 0;                        // hand–object contacts at the end of closing
  std::vector<std::string> contact_links;  // the hand links touching the object then (sorted, unique)
  Eigen::VectorXd final_joints;            // [J] joint angles at the end of closing
  double push = 0.0;                       // m, object displacement while closing
  double push_horizontal = 0.0;            // m, its part along the table
  double drift = 0.0;                      // m, object drift relative to the palm at the end
  double drift_angle = 0.0;                // rad
  double lift = 0.0;                       // m, object centre height gained over its settled height
  double mass = 0.0;                       // kg used
  double sim_time = 0.0;                   // s of simulated time
  int steps = 0;                           // MuJoCo steps

  explicit operator bool() const { return outcome == PhysicsOutcome::kHeld; }
  std::string str() const;  // one line
};

// One compiled MuJoCo model: table, object, hand. Opaque; made by PhysicsJudge::prepare.
class PhysicsScene;

class PhysicsJudge {
 public:
  // Throws voxgrasp::Error for invalid options or a hand without collision shapes.
  PhysicsJudge(std::shared_ptr<const HandModel> hand, const PhysicsOptions& options = {});

  // Builds and compiles the model for one object (milliseconds to tens of ms; do it once per
  // object). Throws naming the object if MuJoCo rejects it (e.g. a part with no volume).
  std::shared_ptr<const PhysicsScene> prepare(const PhysicsObject& object) const;
  // world_from_mesh: the object's pose on the table; world_from_palm: palm pose; joints [J] the
  // preshape (clamped to the URDF limits).
  PhysicsResult judge(const PhysicsScene& scene, const Eigen::Isometry3d& world_from_mesh,
                      const Eigen::Isometry3d& world_from_palm, const Eigen::VectorXd& joints) const;

  // The MJCF text prepare() compiles (for debugging: `voxgrasp simulate --write-mjcf`).
  std::string mjcf(const PhysicsObject& object) const;
  // kg: options().mass, or density × the object's volume.
  double object_mass(const PhysicsObject& object) const;

  const HandModel& hand() const { return *hand_; }
  const PhysicsOptions& options() const { return options_; }

 private:
  std::shared_ptr<const HandModel> hand_;
  PhysicsOptions options_;
};

}  // namespace voxgrasp
