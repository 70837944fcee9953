// Object inputs of the grasp networks after the encoder features.
#include "nn/grasp_condition.h"

#include "core/error.h"

namespace voxgrasp {

namespace {

int condition_width(int size_dim, int grasp_vector_version) {
  VG_CHECK(size_dim == 0 || size_dim == 3, "grasp condition: size_dim " << size_dim << ", expected 0 or 3");
  return size_dim + (grasp_vector_version >= 2 ? 1 : 0);
}

}  // namespace

template <typename T>
Tensor<T> grasp_condition(const Eigen::Vector3d& size, int type, int size_dim, int grasp_vector_version) {
  VG_CHECK(type == 0 || type == 1, "grasp condition: type " << type << ", expected 0 (side) or 1 (overhead)");
  const int w = condition_width(size_dim, grasp_vector_version);
  Tensor<T> c(Shape{1, w});
  for (int i = 0; i < size_dim; ++i) c[i] = static_cast<T>(size[i]);
  if (w > size_dim) c[size_dim] = static_cast<T>(type);
  return c;
}

template Tensor<float> grasp_condition<float>(const Eigen::Vector3d&, int, int, int);
template Tensor<double> grasp_condition<double>(const Eigen::Vector3d&, int, int, int);

Tensor<float> gather_grasp_condition(const std::vector<float>& sizes, const std::vector<std::int32_t>& types,
                                     const std::vector<std::int64_t>& rows, int size_dim, int grasp_vector_version) {
  const int w = condition_width(size_dim, grasp_vector_version);
  const auto n = static_cast<std::int64_t>(types.size());
  VG_CHECK(static_cast<std::int64_t>(sizes.size()) == 3 * n,
           "grasp condition: " << sizes.size() << " size values for " << n << " types");
  Tensor<float> c(Shape{static_cast<Index>(rows.size()), w});
  for (size_t i = 0; i < rows.size(); ++i) {
    const std::int64_t r = rows[i];
    VG_CHECK(r >= 0 && r < n, "grasp condition: row " << r << " outside [0, " << n << ")");
    float* out = c.data() + static_cast<std::ptrdiff_t>(i) * w;
    for (int k = 0; k < size_dim; ++k) out[k] = sizes[static_cast<size_t>(3 * r + k)];
    if (w > size_dim) {
      const std::int32_t t = types[static_cast<size_t>(r)];
      VG_CHECK(t == 0 || t == 1, "grasp condition: type[" << r << "] is " << t << ", expected 0 or 1");
      out[size_dim] = static_cast<float>(t);
    }
  }
  return c;
}

}  // namespace voxgrasp
