// PCL's table plane, Euclidean clusters and statistical outlier removal; see pcl_backend.h. The
// only file of the project that includes PCL headers.
#include "data/perception/pcl_backend.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/console/print.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>

#include "core/error.h"

namespace voxgrasp::pcl_backend {

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// Only safe when this build's Eigen alignment matches the one Debian's PCL was built with (16
// bytes): with 32/64-byte alignment (-march=native without EIGEN_MAX_ALIGN_BYTES=16) the
// executable interposes Eigen::internal::aligned_malloc into PCL, whose inline frees then corrupt
// the heap ("double free or corruption" inside RandomSampleConsensus::computeModel was seen).
void require_compatible_build(const char* what) {
#if EIGEN_MAX_ALIGN_BYTES > 16
  VG_FAIL(
      "perception: " << what << " 'pcl' is disabled in this build: Eigen aligns to " << EIGEN_MAX_ALIGN_BYTES
                     << " bytes but Debian's PCL to 16, which corrupts the heap; use our implementation or build with "
                        "-DEIGEN_MAX_ALIGN_BYTES=16 everywhere (the default CMakeLists.txt does)");
#else
  (void)what;
#endif
}

// PCL prints warnings (e.g. "not enough inliers") on stderr; perception reports through errors.
void quiet_pcl() {
  static const bool quiet = [] {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    return true;
  }();
  (void)quiet;
}

Cloud::Ptr to_cloud(const std::vector<Eigen::Vector3d>& points) {
  Cloud::Ptr cloud(new Cloud);
  cloud->reserve(points.size());
  for (const auto& p : points)
    cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
  return cloud;  // width = size, height = 1: unorganized, so PCL searches with a kd-tree
}

}  // namespace

int fit_plane(const std::vector<Eigen::Vector3d>& points, double distance, int max_iterations,
              const Eigen::Vector3d* up, double eps_angle_rad, Eigen::Vector3d* normal, double* offset) {
  require_compatible_build("plane_method");
  quiet_pcl();
  const Cloud::Ptr cloud = to_cloud(points);
  pcl::SACSegmentation<pcl::PointXYZ> seg;  // fixed seed (12345) unless constructed random
  seg.setOptimizeCoefficients(true);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(distance);
  seg.setMaxIterations(max_iterations);
  if (up) {
    seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
    seg.setAxis(up->cast<float>());
    seg.setEpsAngle(eps_angle_rad);
  } else {
    seg.setModelType(pcl::SACMODEL_PLANE);
  }
  seg.setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coeffs;
  seg.segment(inliers, coeffs);
  if (coeffs.values.size() != 4) return 0;
  const Eigen::Vector3d n(coeffs.values[0], coeffs.values[1], coeffs.values[2]);
  if (!(n.norm() > 0.0)) return 0;
  *normal = n.normalized();
  *offset = coeffs.values[3] / n.norm();
  return static_cast<int>(inliers.indices.size());
}

std::vector<std::vector<int>> euclidean_clusters(const std::vector<Eigen::Vector3d>& points, double tolerance,
                                                 int min_size, int max_size) {
  VG_CHECK(tolerance > 0.0, "euclidean_clusters (pcl): tolerance " << tolerance << ", expected > 0");
  VG_CHECK(min_size >= 1 && max_size >= min_size, "euclidean_clusters (pcl): min_size "
                                                      << min_size << ", max_size " << max_size
                                                      << ", expected 1 <= min <= max");
  require_compatible_build("cluster_method");
  quiet_pcl();
  std::vector<std::vector<int>> out;
  if (points.empty()) return out;
  const Cloud::Ptr cloud = to_cloud(points);
  // Unsorted radius results: clustering only needs the set (PCL then checks index 0 too).
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>(false));
  tree->setInputCloud(cloud);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance);
  ec.setMinClusterSize(min_size);
  ec.setMaxClusterSize(max_size);
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  std::vector<pcl::PointIndices> clusters;
  ec.extract(clusters);
  out.reserve(clusters.size());
  for (const auto& c : clusters) out.emplace_back(c.indices.begin(), c.indices.end());  // ascending (PCL sorts)
  // PCL sorts by size with std::sort (ties in any order); each cluster's first index is its seed,
  // and seeds grow, so (size desc, first index asc) is the order of voxgrasp::euclidean_clusters.
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.size() != b.size() ? a.size() > b.size() : a.front() < b.front();
  });
  return out;
}

std::vector<int> statistical_inliers(const std::vector<Eigen::Vector3d>& points, int k, double stddev_mul) {
  VG_CHECK(k >= 1, "statistical_inliers (pcl): k " << k << ", expected >= 1");
  require_compatible_build("cluster_method");
  quiet_pcl();
  const int n = static_cast<int>(points.size());
  std::vector<int> kept;
  if (n < k + 1) {
    kept.resize(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) kept[static_cast<size_t>(i)] = i;
    return kept;
  }
  const Cloud::Ptr cloud = to_cloud(points);
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
  sor.setInputCloud(cloud);
  sor.setMeanK(k);
  sor.setStddevMulThresh(stddev_mul);
  pcl::Indices indices;
  sor.filter(indices);  // in input order
  kept.assign(indices.begin(), indices.end());
  return kept;
}

}  // namespace voxgrasp::pcl_backend
