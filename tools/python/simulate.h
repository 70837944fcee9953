// voxgrasp.simulate: a plan judged on the true mesh of a scene folder (`voxgrasp render` writes
// scene.yaml, camera.yaml, depth.png), as `voxgrasp simulate --scene` judges a plan.json.
#pragma once

#include <pybind11/pybind11.h>

#include <string>

#include "tools/python/planner.h"

namespace voxgrasp::python {

namespace py = pybind11;

// judge: quasi_static, mujoco or both. The palm's world pose is the plan's (its camera had a pose)
// or, otherwise, the plan's camera-frame pose placed by the scene's camera.yaml. Empty config
// paths mean the shipped configs/sim/simulator.yaml and configs/sim/physics.yaml. Returns
// {"quasi_static": {"outcome", "held", "detail", "mass", "epsilon"}, "mujoco": {"outcome", "held",
// "detail", "lift", "push"}}, each key only for a judge that ran. Releases the GIL.
py::dict simulate_plan(const PlanResult& plan, const std::string& scene_dir, const std::string& judge,
                       const std::string& simulator_config, const std::string& physics_config);

}  // namespace voxgrasp::python
