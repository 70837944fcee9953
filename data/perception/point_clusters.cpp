// Hash-grid Euclidean clustering and statistical outlier removal; see point_clusters.h.
#include "data/perception/point_clusters.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "core/error.h"

namespace voxgrasp {

namespace {

// Points bucketed into cubic cells: each occupied cell holds a contiguous range of a permutation
// of the points, and knows its occupied 26-neighbours (found once per cell, not once per point:
// the hash lookups dominate otherwise).
class HashGrid {
 public:
  HashGrid(const std::vector<Eigen::Vector3d>& pts, double cell) : inv_(1.0 / cell) {
    const size_t n = pts.size();
    std::vector<std::pair<std::uint64_t, int>> keyed(n);
    for (size_t i = 0; i < n; ++i) keyed[i] = {key(coords(pts[i])), static_cast<int>(i)};
    std::sort(keyed.begin(), keyed.end());
    order_.resize(n);
    sorted_.resize(n);
    point_cell_.resize(n);
    for (size_t i = 0; i < n;) {
      size_t j = i;
      while (j < n && keyed[j].first == keyed[i].first) ++j;
      const int id = static_cast<int>(cells_.size());
      cells_.push_back({coords(pts[static_cast<size_t>(keyed[i].second)]), static_cast<int>(i), static_cast<int>(j)});
      index_.emplace(keyed[i].first, id);
      for (size_t s = i; s < j; ++s) {
        order_[s] = keyed[s].second;
        sorted_[s] = pts[static_cast<size_t>(keyed[s].second)];
        point_cell_[static_cast<size_t>(keyed[s].second)] = id;
      }
      i = j;
    }
    // Occupied neighbours (including itself) of every cell.
    neighbour_begin_.assign(cells_.size() + 1, 0);
    for (size_t c = 0; c < cells_.size(); ++c) {
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const int other = find(cells_[c].coords + Eigen::Vector3i(dx, dy, dz));
            if (other >= 0) neighbours_.push_back(other);
          }
      neighbour_begin_[c + 1] = static_cast<int>(neighbours_.size());
    }
  }
  Eigen::Vector3i coords(const Eigen::Vector3d& p) const {
    return Eigen::Vector3i(static_cast<int>(std::floor(p.x() * inv_)), static_cast<int>(std::floor(p.y() * inv_)),
                           static_cast<int>(std::floor(p.z() * inv_)));
  }
  static std::uint64_t key(const Eigen::Vector3i& c) {
    const auto u = [](int v) {
      return static_cast<std::uint64_t>(static_cast<std::uint32_t>(v + (1 << 20))) & 0x1FFFFF;
    };
    return (u(c.x()) << 42) | (u(c.y()) << 21) | u(c.z());
  }
  int find(const Eigen::Vector3i& c) const {
    auto it = index_.find(key(c));
    return it == index_.end() ? -1 : it->second;
  }
  int cell_of_point(int i) const { return point_cell_[static_cast<size_t>(i)]; }
  const Eigen::Vector3i& coords_of_cell(int c) const { return cells_[static_cast<size_t>(c)].coords; }
  // f(j, p_j) for every point j in cell c.
  template <typename F>
  void for_cell(int c, F&& f) const {
    if (c < 0) return;
    const Cell& cell = cells_[static_cast<size_t>(c)];
    for (int s = cell.begin; s < cell.end; ++s) f(order_[static_cast<size_t>(s)], sorted_[static_cast<size_t>(s)]);
  }
  // f(j, p_j) for every point j in the 27 cells around cell c.
  template <typename F>
  void for_neighbourhood(int c, F&& f) const {
    for (int k = neighbour_begin_[static_cast<size_t>(c)]; k < neighbour_begin_[static_cast<size_t>(c) + 1]; ++k)
      for_cell(neighbours_[static_cast<size_t>(k)], f);
  }

 private:
  struct Cell {
    Eigen::Vector3i coords;
    int begin, end;
  };
  double inv_;
  std::vector<Cell> cells_;
  std::vector<int> order_;               // point index at each sorted position
  std::vector<Eigen::Vector3d> sorted_;  // points in sorted order (locality)
  std::vector<int> point_cell_;          // cell id of each point
  std::vector<int> neighbours_, neighbour_begin_;
  std::unordered_map<std::uint64_t, int> index_;
};

}  // namespace

std::vector<std::vector<int>> euclidean_clusters(const std::vector<Eigen::Vector3d>& points, double tolerance,
                                                 int min_size, int max_size) {
  VG_CHECK(tolerance > 0.0, "euclidean_clusters: tolerance " << tolerance << ", expected > 0");
  const HashGrid grid(points, tolerance);  // neighbours within tolerance lie in the 27 cells around
  const double tol2 = tolerance * tolerance;
  const int n = static_cast<int>(points.size());
  std::vector<int> label(static_cast<size_t>(n), -1);
  std::vector<std::vector<int>> clusters;
  std::vector<int> queue;
  for (int seed = 0; seed < n; ++seed) {
    if (label[seed] >= 0) continue;
    const int id = static_cast<int>(clusters.size());
    queue.assign(1, seed);
    label[seed] = id;
    for (size_t q = 0; q < queue.size(); ++q) {
      const int i = queue[q];
      const Eigen::Vector3d p = points[static_cast<size_t>(i)];
      grid.for_neighbourhood(grid.cell_of_point(i), [&](int j, const Eigen::Vector3d& pj) {
        if (label[static_cast<size_t>(j)] < 0 && (pj - p).squaredNorm() <= tol2) {
          label[static_cast<size_t>(j)] = id;
          queue.push_back(j);
        }
      });
    }
    std::sort(queue.begin(), queue.end());
    clusters.push_back(queue);
  }
  std::vector<std::vector<int>> kept;
  for (auto& c : clusters)
    if (static_cast<int>(c.size()) >= min_size && static_cast<int>(c.size()) <= max_size) kept.push_back(std::move(c));
  std::stable_sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return kept;
}

std::vector<int> statistical_inliers(const std::vector<Eigen::Vector3d>& points, int k, double stddev_mul,
                                     double cell) {
  VG_CHECK(k >= 1 && cell > 0.0, "statistical_inliers: k " << k << " and cell " << cell << ", expected >= 1 and > 0");
  const int n = static_cast<int>(points.size());
  std::vector<int> all(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) all[i] = i;
  if (n < k + 1) return all;
  const HashGrid grid(points, cell);
  std::vector<double> mean_dist(static_cast<size_t>(n));
#pragma omp parallel
  {
    // The k smallest squared distances so far, ascending (insertion into a short sorted array).
    std::vector<double> best(static_cast<size_t>(k));
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d p = points[static_cast<size_t>(i)];
      const int ci = grid.cell_of_point(i);
      const Eigen::Vector3i c = grid.coords_of_cell(ci);
      int found = 0;  // candidates seen (best holds min(found, k) of them)
      const auto add = [&](int j, const Eigen::Vector3d& q) {
        if (j == i) return;
        const double d = (q - p).squaredNorm();
        int m = std::min(found, k);
        ++found;
        if (m == k) {
          if (d >= best[static_cast<size_t>(k - 1)]) return;
          --m;
        }
        while (m > 0 && best[static_cast<size_t>(m - 1)] > d) {
          best[static_cast<size_t>(m)] = best[static_cast<size_t>(m - 1)];
          --m;
        }
        best[static_cast<size_t>(m)] = d;
      };
      // The 27 cells around first; then grow the searched block until the k-th distance lies
      // inside it (exact: any point outside a block of radius r cells is farther than r * cell).
      grid.for_neighbourhood(ci, add);
      // Distance from p to the faces of its own cell: a block of radius r cells around it holds
      // every point closer than r * cell + margin.
      const Eigen::Vector3d lo = c.cast<double>() * cell;
      const double margin = std::min((p - lo).minCoeff(), (lo + Eigen::Vector3d::Constant(cell) - p).minCoeff());
      for (int r = 1;; ++r) {
        if (found >= k) {
          const double kth = best[static_cast<size_t>(k - 1)];
          const double reach = r * cell + std::max(0.0, margin);
          if (kth <= reach * reach || found == n - 1) break;
        }
        if (r >= 4) {  // an isolated point: brute force is cheaper than more rings
          found = 0;
          for (int j = 0; j < n; ++j) add(j, points[static_cast<size_t>(j)]);
          break;
        }
        const int rr = r + 1;
        for (int dx = -rr; dx <= rr; ++dx)
          for (int dy = -rr; dy <= rr; ++dy)
            for (int dz = -rr; dz <= rr; ++dz)
              if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) == rr)
                grid.for_cell(grid.find(c + Eigen::Vector3i(dx, dy, dz)), add);
      }
      double sum = 0.0;
      for (int m = 0; m < k; ++m) sum += std::sqrt(best[static_cast<size_t>(m)]);
      mean_dist[static_cast<size_t>(i)] = sum / k;
    }
  }
  double mean = 0.0, sq = 0.0;
  for (double d : mean_dist) {
    mean += d;
    sq += d * d;
  }
  mean /= n;
  const double var = std::max(0.0, (sq - n * mean * mean) / (n - 1));
  const double limit = mean + stddev_mul * std::sqrt(var);
  std::vector<int> kept;
  kept.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i)
    if (mean_dist[static_cast<size_t>(i)] <= limit) kept.push_back(i);
  return kept;
}

}  // namespace voxgrasp
