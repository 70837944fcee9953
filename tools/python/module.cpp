// The Python module `voxgrasp._voxgrasp` (pybind11), wrapped by voxgrasp/__init__.py: cameras,
// perception, the planner and the simulated outcome of a plan, on numpy arrays. Errors of the
// library raise voxgrasp.Error with the command line's messages; bad arrays raise TypeError or
// ValueError. The GIL is released while perceiving, planning and simulating.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/version.h"
#include "data/hand/grasp_config.h"
#include "data/render/depth_image.h"
#include "tools/python/arrays.h"
#include "tools/python/planner.h"
#include "tools/python/simulate.h"
#include "tools/shipped_files.h"

namespace py = pybind11;
using namespace voxgrasp;
using namespace voxgrasp::python;

namespace {

Camera make_camera(double fx, double fy, double cx, double cy, int width, int height, const py::object& pose) {
  Camera c;
  c.intrinsics = CameraIntrinsics{width, height, fx, fy, cx, cy};
  c.intrinsics.validate();
  if (!pose.is_none()) {
    c.world_from_camera = pose_from_matrix(pose.cast<py::array>(), "Camera: world_from_camera");
    c.has_pose = true;
  }
  return c;
}

py::dict plan_timings(const PlanResult& r) {
  py::dict t;
  t["perception"] = r.plan.perception_seconds;
  t["encoder"] = r.plan.encoder_seconds;
  t["planning"] = r.plan.summary.seconds;
  t["total"] = r.plan.total_seconds;
  t["call"] = r.call_seconds;
  t["call_started"] = r.call_started;
  t["call_finished"] = r.call_finished;
  return t;
}

// The plan as `voxgrasp plan` writes plan.json.
std::string plan_json(const PlanResult& r) {
  const PlanSummary& s = r.plan.summary;
  GraspRecord rec = make_grasp_record(*r.hand, grasp_from_vector(*r.hand, s.theta, s.type));
  rec.camera_from_palm = r.plan.camera_from_palm;
  if (r.camera.has_pose) rec.world_from_palm = r.plan.world_from_palm;
  rec.success_probability = s.success_probability;
  rec.prior_log_density = s.prior_log_density;
  rec.iterations = s.iterations;
  rec.time_s = r.plan.total_seconds;
  return grasp_record_to_json(*r.hand, rec);
}

}  // namespace

PYBIND11_MODULE(_voxgrasp, m) {
  m.doc() = "voxgrasp: multi-fingered grasp planning from one depth image (C++ core)";
  m.attr("__version__") = version();
  py::register_exception<Error>(m, "Error", PyExc_RuntimeError);

  m.def("set_shipped_roots", &tools::set_shipped_roots, py::arg("roots"),
        "Folders searched for shipped files before the source tree.");
  m.def("shipped_roots", &tools::shipped_roots, "Folders searched for shipped files (configs/...), in order.");
  m.def("shipped_file", &tools::shipped_file, py::arg("relative"), "Absolute path of a shipped file.");
  m.def("shipped_hand", &tools::shipped_hand, py::arg("name"), "Hand YAML of the shipped hand `name`.");

  py::class_<Camera>(m, "Camera", "Pinhole depth camera, OpenCV axes; optional world_from_camera (4x4).")
      .def(py::init(&make_camera), py::arg("fx"), py::arg("fy"), py::arg("cx"), py::arg("cy"), py::arg("width"),
           py::arg("height"), py::arg("world_from_camera") = py::none())
      .def_static("from_yaml", &load_camera_yaml, py::arg("path"), "Camera YAML in the ROS camera_info layout.")
      .def_property_readonly("fx", [](const Camera& c) { return c.intrinsics.fx; })
      .def_property_readonly("fy", [](const Camera& c) { return c.intrinsics.fy; })
      .def_property_readonly("cx", [](const Camera& c) { return c.intrinsics.cx; })
      .def_property_readonly("cy", [](const Camera& c) { return c.intrinsics.cy; })
      .def_property_readonly("width", [](const Camera& c) { return c.intrinsics.width; })
      .def_property_readonly("height", [](const Camera& c) { return c.intrinsics.height; })
      .def_property_readonly("world_from_camera",
                             [](const Camera& c) -> py::object {
                               if (!c.has_pose) return py::none();
                               return matrix_from_pose(c.world_from_camera);
                             })
      .def("__repr__", [](const Camera& c) {
        const CameraIntrinsics& k = c.intrinsics;
        return "Camera(fx=" + std::to_string(k.fx) + ", fy=" + std::to_string(k.fy) + ", cx=" + std::to_string(k.cx) +
               ", cy=" + std::to_string(k.cy) + ", width=" + std::to_string(k.width) +
               ", height=" + std::to_string(k.height) + (c.has_pose ? ", with pose)" : ")");
      });

  py::class_<Perception>(m, "Perception", "The perceived object: object frame, size, partial voxel grid.")
      .def_property_readonly("camera_from_object",
                             [](const Perception& p) { return matrix_from_pose(p.result.camera_from_object); })
      .def_property_readonly("world_from_object",
                             [](const Perception& p) -> py::object {
                               if (!p.camera.has_pose) return py::none();
                               return matrix_from_pose(p.result.world_from_object(p.camera));
                             })
      .def_property_readonly("size", [](const Perception& p) { return vector_array(p.result.size); })
      .def_property_readonly("voxels",
                             [](const Perception& p) {
                               const int n = VoxelGrid::kSize;
                               py::array_t<std::uint8_t> a({n, n, n});
                               std::memcpy(a.mutable_data(), p.voxels.cells.data(), p.voxels.cells.size());
                               return a;
                             })
      .def_property_readonly("object_points",
                             [](const Perception& p) {
                               const auto& pts = p.result.object_points;
                               py::array_t<double> a({static_cast<py::ssize_t>(pts.size()), py::ssize_t(3)});
                               auto r = a.mutable_unchecked<2>();
                               for (size_t i = 0; i < pts.size(); ++i)
                                 for (int j = 0; j < 3; ++j) r(static_cast<py::ssize_t>(i), j) = pts[i][j];
                               return a;
                             })
      .def_property_readonly("table",
                             [](const Perception& p) {
                               py::dict t;
                               t["normal"] = vector_array(p.result.table.normal);
                               t["offset"] = p.result.table.offset;
                               return t;
                             })
      .def_property_readonly("seconds", [](const Perception& p) { return p.result.seconds; })
      .def("__repr__", [](const Perception& p) { return "Perception(" + p.result.str() + ")"; });

  m.def(
      "read_depth",
      [](const std::string& path) {
        const DepthImage d = read_depth(path);
        py::array_t<float> a({d.height, d.width});
        std::memcpy(a.mutable_data(), d.depth.data(), d.depth.size() * sizeof(float));
        return a;
      },
      py::arg("path"), "A depth image file (16-bit PNG mm, float TIFF/EXR m) as float32 metres [height, width].");
  m.def("_perceive", &perceive_depth, py::arg("depth"), py::arg("camera"), py::arg("settings"));

  py::class_<PlanResult>(m, "PlanResult", "A planned grasp (the contents of `voxgrasp plan`'s plan.json).")
      .def_property_readonly("theta", [](const PlanResult& r) { return vector_array(r.theta); })
      .def_property_readonly("joints",
                             [](const PlanResult& r) {
                               py::dict d;
                               const std::vector<std::string> names = r.hand->joint_names();
                               for (size_t i = 0; i < names.size(); ++i)
                                 d[py::str(names[i])] = r.plan.joints[static_cast<Eigen::Index>(i)];
                               return d;
                             })
      .def_property_readonly("palm_pose",
                             [](const PlanResult& r) {
                               py::dict d;
                               d["object"] = matrix_from_pose(r.plan.object_from_palm);
                               d["camera"] = matrix_from_pose(r.plan.camera_from_palm);
                               d["world"] = r.camera.has_pose ? py::object(matrix_from_pose(r.plan.world_from_palm))
                                                              : py::object(py::none());
                               return d;
                             })
      .def_property_readonly("success_probability",
                             [](const PlanResult& r) { return r.plan.summary.success_probability; })
      .def_property_readonly("initial_probability",
                             [](const PlanResult& r) { return r.plan.summary.initial_probability; })
      .def_property_readonly("prior_log_density", [](const PlanResult& r) { return r.plan.summary.prior_log_density; })
      .def_property_readonly("status",
                             [](const PlanResult& r) { return std::string(to_string(r.plan.summary.status)); })
      .def_property_readonly("grasp_type",
                             [](const PlanResult& r) { return std::string(grasp_type_name(r.plan.summary.type)); })
      .def_property_readonly("prior", [](const PlanResult& r) { return std::string(prior_kind_name(r.prior)); })
      .def_property_readonly("iterations", [](const PlanResult& r) { return r.plan.summary.iterations; })
      .def_property_readonly("timings", &plan_timings)
      .def_property_readonly("object",
                             [](const PlanResult& r) {
                               return Perception{r.plan.perception, r.plan.voxels, r.camera};
                             })
      .def("to_json", &plan_json, "The plan as `voxgrasp plan` writes plan.json.")
      .def("__bool__", [](const PlanResult& r) { return static_cast<bool>(r.plan.summary); })
      .def("__repr__", [](const PlanResult& r) { return "PlanResult(" + r.plan.summary.str() + ")"; });

  py::class_<Planner>(m, "_Planner")
      .def(py::init<const std::string&, const std::string&, const std::vector<std::string>&>(), py::arg("models_dir"),
           py::arg("hand_yaml"), py::arg("settings"))
      .def("plan", &Planner::plan, py::arg("depth"), py::arg("camera"), py::arg("prior") = "mdn",
           py::arg("grasp_type") = "side", py::arg("object") = nullptr)
      .def_property_readonly("models_dir", &Planner::models_dir)
      .def_property_readonly("hand_yaml", &Planner::hand_yaml);

  m.def("_simulate", &simulate_plan, py::arg("plan"), py::arg("scene_dir"), py::arg("judge"),
        py::arg("simulator_config"), py::arg("physics_config"));
}
