// Voxel grid helpers and exports (PLY cubes, PNG projections + isometric view).
#include "data/geometry/voxel_grid.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <fstream>

#include "core/error.h"

namespace voxgrasp {

int VoxelGrid::count() const {
  int n = 0;
  for (auto c : cells) n += c != 0;
  return n;
}

VoxelMapping VoxelMapping::from_size(const Eigen::Vector3d& size) {
  VG_CHECK(size.allFinite() && (size.array() > 0).all(),
           "voxel mapping: object size (" << size.transpose() << ") must be finite and > 0 along every axis");
  VoxelMapping m;
  m.voxel_size = size.maxCoeff() / VoxelGrid::kInner;
  m.origin = Eigen::Vector3d::Constant(-0.5 * VoxelGrid::kSize * m.voxel_size);
  return m;
}

Eigen::Vector3i VoxelMapping::cell_of(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = (p - origin) / voxel_size;
  return Eigen::Vector3i(int(std::floor(q.x())), int(std::floor(q.y())), int(std::floor(q.z())));
}

Eigen::Vector3d VoxelMapping::center_of(int i, int j, int k) const {
  return origin + voxel_size * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
}

VoxelGrid dilate(const VoxelGrid& g, int r) {
  VG_CHECK(r >= 0, "dilate: radius " << r << " must be >= 0");
  constexpr int N = VoxelGrid::kSize;
  VoxelGrid out;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j)
      for (int k = 0; k < N; ++k) {
        if (!g.at(i, j, k)) continue;
        for (int a = std::max(0, i - r); a <= std::min(N - 1, i + r); ++a)
          for (int b = std::max(0, j - r); b <= std::min(N - 1, j + r); ++b)
            for (int c = std::max(0, k - r); c <= std::min(N - 1, k + r); ++c) out.at(a, b, c) = 1;
      }
  return out;
}

void write_voxel_ply(const VoxelGrid& g, const std::string& path, double s) {
  VG_CHECK(s > 0, "write_voxel_ply: voxel size " << s << " must be > 0");
  constexpr int N = VoxelGrid::kSize;
  const int n = g.count();
  std::ofstream os(path);
  VG_CHECK(os.good(), "write_voxel_ply: cannot write '" << path << "'");
  os << "ply\nformat ascii 1.0\ncomment voxgrasp 32^3 voxel grid, one cube per filled cell, edge " << s
     << "\nelement vertex " << 8 * n << "\nproperty float x\nproperty float y\nproperty float z\n"
     << "element face " << 6 * n << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j)
      for (int k = 0; k < N; ++k) {
        if (!g.at(i, j, k)) continue;
        for (int c = 0; c < 8; ++c)
          os << (i - N / 2 + (c & 1)) * s << ' ' << (j - N / 2 + ((c >> 1) & 1)) * s << ' '
             << (k - N / 2 + ((c >> 2) & 1)) * s << '\n';
      }
  // Quads with outward winding; corner bit 0 = x, 1 = y, 2 = z.
  static const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int c = 0; c < n; ++c)
    for (const auto& f : faces)
      os << "4 " << 8 * c + f[0] << ' ' << 8 * c + f[1] << ' ' << 8 * c + f[2] << ' ' << 8 * c + f[3] << '\n';
  VG_CHECK(os.good(), "write_voxel_ply: error while writing '" << path << "'");
}

namespace {

// Max-projection along `axis`, shaded by how near the first filled cell is to the viewer
// (viewer on the + side of the axis). Rows/cols: the other two axes (u right, w up).
cv::Mat projection(const VoxelGrid& g, int axis, int px) {
  constexpr int N = VoxelGrid::kSize;
  const int ua = axis == 0 ? 1 : 0, wa = axis == 2 ? 1 : 2;
  cv::Mat img(N * px, N * px, CV_8UC3, cv::Scalar(40, 40, 40));
  for (int u = 0; u < N; ++u)
    for (int w = 0; w < N; ++w) {
      int hit = -1;
      for (int d = N - 1; d >= 0 && hit < 0; --d) {
        int l[3];
        l[axis] = d, l[ua] = u, l[wa] = w;
        if (g.at(l[0], l[1], l[2])) hit = d;
      }
      if (hit < 0) continue;
      const double shade = 0.35 + 0.65 * hit / double(N - 1);
      cv::rectangle(img, cv::Rect(u * px, (N - 1 - w) * px, px, px), cv::Scalar(90 * shade, 180 * shade, 255 * shade),
                    cv::FILLED);
    }
  // Cell grid of the central 26^3 region.
  const int a = VoxelGrid::kOffset * px, b = (VoxelGrid::kOffset + VoxelGrid::kInner) * px;
  cv::rectangle(img, cv::Rect(a, N * px - b, b - a, b - a), cv::Scalar(120, 120, 120), 1);
  return img;
}

cv::Mat isometric(const VoxelGrid& g, int c) {
  constexpr int N = VoxelGrid::kSize;
  const double cs = std::cos(M_PI / 6), sn = std::sin(M_PI / 6);
  const int width = int(2 * N * cs * c) + 2 * c, height = int(N * c + 2 * N * sn * c) + 2 * c;
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(40, 40, 40));
  const double ox = N * cs * c + c, oy = N * c + c;
  auto screen = [&](double i, double j, double k) {
    return cv::Point(int(std::lround(ox + (i - j) * cs * c)), int(std::lround(oy + ((i + j) * sn - k) * c)));
  };
  auto filled = [&](int i, int j, int k) { return VoxelGrid::in_bounds(i, j, k) && g.at(i, j, k); };
  for (int sum = 0; sum <= 3 * (N - 1); ++sum)
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) {
        const int k = sum - i - j;
        if (k < 0 || k >= N || !g.at(i, j, k)) continue;
        auto quad = [&](cv::Point a, cv::Point b, cv::Point d, cv::Point e, cv::Scalar col) {
          cv::Point pts[4] = {a, b, d, e};
          cv::fillConvexPoly(img, pts, 4, col, cv::LINE_AA);
          cv::polylines(img, std::vector<std::vector<cv::Point>>{{a, b, d, e}}, true, col * 0.6, 1, cv::LINE_AA);
        };
        if (!filled(i, j, k + 1))
          quad(screen(i, j, k + 1), screen(i + 1, j, k + 1), screen(i + 1, j + 1, k + 1), screen(i, j + 1, k + 1),
               cv::Scalar(120, 220, 255));
        if (!filled(i + 1, j, k))
          quad(screen(i + 1, j, k), screen(i + 1, j + 1, k), screen(i + 1, j + 1, k + 1), screen(i + 1, j, k + 1),
               cv::Scalar(60, 140, 200));
        if (!filled(i, j + 1, k))
          quad(screen(i, j + 1, k), screen(i + 1, j + 1, k), screen(i + 1, j + 1, k + 1), screen(i, j + 1, k + 1),
               cv::Scalar(40, 100, 150));
      }
  return img;
}

}  // namespace

void write_voxel_png(const VoxelGrid& g, const std::string& path) {
  VG_CHECK(g.cells.size() == size_t(VoxelGrid::kCells),
           "write_voxel_png: grid has " << g.cells.size() << " cells, expected " << VoxelGrid::kCells);
  const int px = 6;
  cv::Mat views[3] = {projection(g, 2, px), projection(g, 1, px), projection(g, 0, px)};
  cv::Mat iso = isometric(g, 8);
  const int label_h = 24, gap = 8;
  int width = gap, height = std::max(views[0].rows, iso.rows) + label_h + gap;
  for (auto& v : views) width += v.cols + gap;
  width += iso.cols + gap;
  cv::Mat canvas(height, width, CV_8UC3, cv::Scalar(20, 20, 20));
  const char* names[4] = {"top (x right, y up)", "side (x, z)", "side (y, z)", "isometric"};
  int x = gap;
  for (int p = 0; p < 4; ++p) {
    const cv::Mat& v = p < 3 ? views[p] : iso;
    v.copyTo(canvas(cv::Rect(x, label_h, v.cols, v.rows)));
    cv::putText(canvas, names[p], cv::Point(x, 17), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(230, 230, 230), 1,
                cv::LINE_AA);
    x += v.cols + gap;
  }
  cv::putText(canvas, std::to_string(g.count()) + " cells", cv::Point(gap, height - 6), cv::FONT_HERSHEY_SIMPLEX, 0.4,
              cv::Scalar(200, 200, 200), 1, cv::LINE_AA);
  VG_CHECK(cv::imwrite(path, canvas), "write_voxel_png: cannot write '" << path << "'");
}

}  // namespace voxgrasp
