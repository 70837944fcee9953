// numpy conversions of the Python module; see arrays.h.
#include "tools/python/arrays.h"

#include <cstdint>
#include <cstring>
#include <sstream>

namespace voxgrasp::python {

namespace {

std::string shape_text(const py::array& a) {
  std::ostringstream os;
  os << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) os << (i ? ", " : "") << a.shape(i);
  os << (a.ndim() == 1 ? ",)" : ")");
  return os.str();
}

}  // namespace

DepthInput depth_from_array(const py::array& depth, const CameraIntrinsics& camera, const std::string& who) {
  const bool mm = py::isinstance<py::array_t<std::uint16_t>>(depth);  // native byte order only
  const bool metres = py::isinstance<py::array_t<float>>(depth);
  if (!mm && !metres)
    throw py::type_error(who + ": depth has dtype " + py::str(depth.dtype()).cast<std::string>() +
                         "; expected uint16 (millimetres, 0 = no reading) or float32 (metres)");
  if (depth.ndim() != 2)
    throw py::value_error(who + ": depth has shape " + shape_text(depth) + "; expected 2-D [height, width]");
  if (!(depth.flags() & py::array::c_style))
    throw py::value_error(who + ": depth of shape " + shape_text(depth) +
                          " is not C-contiguous (a slice or a transpose?); pass numpy.ascontiguousarray(depth)");
  const int height = static_cast<int>(depth.shape(0)), width = static_cast<int>(depth.shape(1));
  if (width != camera.width || height != camera.height) {
    std::ostringstream os;
    os << who << ": depth image is " << width << "x" << height << " but the camera is " << camera.width << "x"
       << camera.height;
    throw py::value_error(os.str());
  }
  constexpr int kNumpyAligned = 0x0100;  // NPY_ARRAY_ALIGNED
  DepthInput in;
  if (metres && (depth.flags() & kNumpyAligned)) {
    in.view = DepthView(static_cast<const float*>(depth.data()), width, height);
    return in;
  }
  in.owned = DepthImage(width, height);
  const size_t n = in.owned.depth.size();
  if (metres) {  // a misaligned buffer: copied
    std::memcpy(in.owned.depth.data(), depth.data(), n * sizeof(float));
  } else {
    const auto* src = static_cast<const std::uint16_t*>(depth.data());
    for (size_t i = 0; i < n; ++i) in.owned.depth[i] = 0.001f * src[i];  // as read_depth
  }
  in.view = DepthView(in.owned);
  return in;
}

py::array_t<double> matrix_from_pose(const Eigen::Isometry3d& pose) {
  py::array_t<double> m({4, 4});
  auto r = m.mutable_unchecked<2>();
  const Eigen::Matrix4d t = pose.matrix();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r(i, j) = t(i, j);
  return m;
}

Eigen::Isometry3d pose_from_matrix(const py::array& matrix, const std::string& what) {
  const auto m = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(matrix);
  if (!m || m.ndim() != 2 || m.shape(0) != 4 || m.shape(1) != 4)
    throw py::value_error(what + ": expected a 4x4 matrix");
  auto r = m.unchecked<2>();
  Eigen::Matrix4d t;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) t(i, j) = r(i, j);
  if (t.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) throw py::value_error(what + ": last row must be 0 0 0 1");
  const Eigen::Matrix3d rot = t.topLeftCorner<3, 3>();
  if (!(rot * rot.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || rot.determinant() < 0)
    throw py::value_error(what + ": the upper-left 3x3 block is not a rotation");
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rot;
  pose.translation() = t.topRightCorner<3, 1>();
  return pose;
}

py::object optional_matrix(const std::optional<Eigen::Isometry3d>& pose) {
  if (!pose) return py::none();
  return matrix_from_pose(*pose);
}

py::array_t<double> vector_array(const Eigen::VectorXd& v) {
  py::array_t<double> a(v.size());
  std::memcpy(a.mutable_data(), v.data(), static_cast<size_t>(v.size()) * sizeof(double));
  return a;
}

}  // namespace voxgrasp::python
