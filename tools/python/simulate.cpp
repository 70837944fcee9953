// voxgrasp.simulate; see simulate.h.
#include "tools/python/simulate.h"

#include <filesystem>
#include <optional>

#include "core/error.h"
#include "data/render/mesh_file.h"
#include "data/render/scene.h"
#include "data/sim/grasp_simulator.h"
#include "data/sim/judge_choice.h"
#include "data/sim/physics_judge.h"
#include "data/sim/physics_object.h"
#include "tools/config.h"
#include "tools/sim_config.h"

namespace voxgrasp::python {

py::dict simulate_plan(const PlanResult& plan, const std::string& scene_dir, const std::string& judge_name,
                       const std::string& simulator_config, const std::string& physics_config) {
  namespace fs = std::filesystem;
  const JudgeChoice judge = judge_choice_from_string(judge_name, "simulate: judge");
  tools::Config sim_cfg = tools::Config::load(tools::given_or_shipped(simulator_config, "configs/sim/simulator.yaml"));
  const SimulatorOptions sim_options = tools::read_simulator_options(sim_cfg, "");
  sim_cfg.check_all_used();
  PhysicsOptions physics_options;
  DecompositionOptions decomposition;
  if (uses_mujoco(judge)) {
    tools::Config cfg = tools::Config::load(tools::given_or_shipped(physics_config, "configs/sim/physics.yaml"));
    physics_options = tools::read_physics_options(cfg, "");
    decomposition = tools::read_decomposition_options(cfg);
    cfg.check_all_used();
  }
  const fs::path dir(scene_dir);
  VG_CHECK(fs::is_directory(dir), "simulate: scene folder " << scene_dir << " does not exist");
  const SceneFile scene = load_scene_yaml((dir / "scene.yaml").string());

  std::optional<SimulationResult> quasi;
  std::optional<PhysicsResult> physics;
  {
    py::gil_scoped_release nogil;
    const TriangleMesh mesh = load_mesh(scene.mesh);
    Eigen::Isometry3d world_from_camera = plan.camera.world_from_camera;
    if (!plan.camera.has_pose) {
      const Camera scene_camera = load_camera_yaml((dir / "camera.yaml").string());
      VG_CHECK(scene_camera.has_pose, "simulate: the plan's camera has no pose and " << (dir / "camera.yaml").string()
                                                                                     << " has no world_from_camera");
      world_from_camera = scene_camera.world_from_camera;
    }
    const Eigen::Isometry3d world_from_palm = world_from_camera * plan.plan.camera_from_palm;
    const Eigen::VectorXd& joints = plan.plan.joints;
    if (uses_mujoco(judge)) {
      PhysicsJudge pj(plan.hand, physics_options);
      const PhysicsObject body = make_physics_object(mesh, decomposition);
      physics = pj.judge(*pj.prepare(body), scene.world_from_object, world_from_palm, joints);
    }
    if (uses_quasi_static(judge)) {
      GraspSimulator simulator(plan.hand, sim_options);
      quasi = simulator.simulate(make_sim_object(mesh), scene.world_from_object, world_from_palm, joints);
    }
  }
  py::dict out;
  if (quasi) {
    py::dict q;
    q["outcome"] = grasp_outcome_name(quasi->outcome);
    q["held"] = quasi->outcome == GraspOutcome::kHeld;
    q["detail"] = quasi->detail;
    q["mass"] = quasi->mass;
    q["epsilon"] = quasi->epsilon;
    out["quasi_static"] = q;
  }
  if (physics) {
    py::dict m;
    m["outcome"] = physics_outcome_name(physics->outcome);
    m["held"] = physics->outcome == PhysicsOutcome::kHeld;
    m["detail"] = physics->detail;
    m["lift"] = physics->lift;
    m["push"] = physics->push;
    out["mujoco"] = m;
  }
  return out;
}

}  // namespace voxgrasp::python
