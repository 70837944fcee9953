// Neighbourhood operations on small point clouds (a few thousand points) over a hash grid, Eigen
// only: exact Euclidean clustering and statistical outlier removal with PCL's semantics. They are
// perception's default (cluster_method: grid); data/perception/pcl_backend.h has PCL's own
// (cluster_method: pcl), tested to return exactly these indices. On the benchmark scene (2.75k
// downsampled points, BM_ClusterStep) ours take 1.2 ms + 5.3 ms, PCL's (FLANN kd-tree) 16 + 11 ms.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace voxgrasp {

// Connected components of the graph that links points closer than `tolerance` (metres, <=) —
// what pcl::EuclideanClusterExtraction computes. Components with fewer than `min_size` or more
// than `max_size` points are dropped. Largest first (ties: lowest first index); indices ascending.
std::vector<std::vector<int>> euclidean_clusters(const std::vector<Eigen::Vector3d>& points, double tolerance,
                                                 int min_size, int max_size);

// Indices (ascending) of the points whose mean distance to their `k` nearest neighbours (itself
// excluded) is at most mean + stddev_mul * stddev of that statistic over all points — what
// pcl::StatisticalOutlierRemoval keeps. Exact kNN on a grid of `cell` metres (> 0; about the
// distance to the k-th neighbour is fastest). Fewer than k + 1 points: all are kept.
std::vector<int> statistical_inliers(const std::vector<Eigen::Vector3d>& points, int k, double stddev_mul, double cell);

}  // namespace voxgrasp
