// numpy at the edge of the Python module: depth images in, poses and vectors out. Bad arrays
// raise TypeError (dtype) or ValueError (shape, layout) naming what was expected.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "data/render/camera.h"
#include "data/render/depth_image.h"

namespace voxgrasp::python {

namespace py = pybind11;

// A depth array as perception reads it: float32 metres viewed in place (no copy), uint16
// millimetres converted into `owned` (as read_depth converts a 16-bit PNG). Not copyable: `view`
// may point into `owned`. The numpy array must outlive it.
struct DepthInput {
  DepthImage owned;
  DepthView view;
  DepthInput() = default;
  DepthInput(DepthInput&&) = default;  // a moved vector keeps its buffer
  DepthInput& operator=(DepthInput&&) = default;
  DepthInput(const DepthInput&) = delete;
  DepthInput& operator=(const DepthInput&) = delete;
};

// A depth image [height, width], C-contiguous, uint16 (millimetres, 0 = no reading) or float32
// (metres), of the camera's size; its values are checked by perception. `who` starts the
// messages ("plan", "perceive"). Call with the GIL held.
DepthInput depth_from_array(const py::array& depth, const CameraIntrinsics& camera, const std::string& who);

// 4×4 float64 homogeneous matrix of a rigid transform, and back (checked: 4×4, last row 0 0 0 1).
py::array_t<double> matrix_from_pose(const Eigen::Isometry3d& pose);
Eigen::Isometry3d pose_from_matrix(const py::array& matrix, const std::string& what);
py::object optional_matrix(const std::optional<Eigen::Isometry3d>& pose);  // None when absent
// A copy of `v` as a 1-D float64 array.
py::array_t<double> vector_array(const Eigen::VectorXd& v);

}  // namespace voxgrasp::python
