// Planned hand over the depth image.
#include "plan/plan_picture.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace voxgrasp {

namespace {

// The picture of write_plan_png, as a BGR image of the depth image's size.
cv::Mat draw_plan(const DepthImage& depth, const CameraIntrinsics& k, const HandModel& hand,
                  const Eigen::Isometry3d& camera_from_palm, const Eigen::VectorXd& joints,
                  const std::vector<Eigen::Vector3d>& object_points, const std::string& title) {
  VG_CHECK(depth.width == k.width && depth.height == k.height,
           "plan picture: depth image is " << depth.width << "x" << depth.height << " but the camera is " << k.width
                                           << "x" << k.height);
  float lo = 1e30f, hi = 0.0f;
  for (float d : depth.depth)
    if (d > 0) {
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
  cv::Mat img(depth.height, depth.width, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int v = 0; v < depth.height; ++v)
    for (int u = 0; u < depth.width; ++u) {
      const float d = depth.at(u, v);
      if (d <= 0) continue;
      const int g = hi > lo ? static_cast<int>(230 - 180 * (d - lo) / (hi - lo)) : 200;
      img.at<cv::Vec3b>(v, u) = cv::Vec3b(g, g, g);
    }
  auto project = [&](const Eigen::Vector3d& p) {
    return cv::Point2f(static_cast<float>(k.fx * p.x() / p.z() + k.cx),
                       static_cast<float>(k.fy * p.y() / p.z() + k.cy));
  };
  for (const Eigen::Vector3d& p : object_points) {
    if (p.z() <= 0) continue;
    cv::Point2f q = project(p);
    const int u = static_cast<int>(q.x + 0.5f), v = static_cast<int>(q.y + 0.5f);
    if (u >= 0 && v >= 0 && u < depth.width && v < depth.height) img.at<cv::Vec3b>(v, u) = cv::Vec3b(60, 200, 60);
  }
  HandWorkspace ws;
  hand.forward_kinematics(camera_from_palm, joints, &ws);
  cv::Mat overlay = img.clone();
  std::vector<std::vector<cv::Point>> outlines;
  for (size_t s = 0; s < hand.shapes().size(); ++s) {
    const HandShape& shape = hand.shapes()[s];
    const Eigen::Isometry3d& pose = ws.shape_poses[s];
    if (shape.kind == HandShape::Kind::kSphere) {
      const Eigen::Vector3d c = pose.translation();
      if (c.z() <= 0.01) continue;
      const int r = std::max(1, static_cast<int>(k.fx * shape.radius / c.z()));
      cv::circle(overlay, project(c), r, cv::Scalar(40, 120, 255), cv::FILLED, cv::LINE_AA);
      cv::circle(img, project(c), r, cv::Scalar(0, 60, 200), 1, cv::LINE_AA);
      continue;
    }
    std::vector<cv::Point2f> corners;
    bool behind = false;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d local((c & 1 ? 1 : -1) * shape.half_extents.x(), (c & 2 ? 1 : -1) * shape.half_extents.y(),
                                  (c & 4 ? 1 : -1) * shape.half_extents.z());
      const Eigen::Vector3d p = pose * local;
      if (p.z() <= 0.01) behind = true;
      corners.push_back(project(p));
    }
    if (behind) continue;
    std::vector<cv::Point2f> hull;
    cv::convexHull(corners, hull);
    std::vector<cv::Point> poly;
    for (const auto& p : hull) poly.emplace_back(static_cast<int>(p.x), static_cast<int>(p.y));
    cv::fillConvexPoly(overlay, poly, cv::Scalar(40, 120, 255), cv::LINE_AA);
    outlines.push_back(poly);
  }
  cv::addWeighted(overlay, 0.55, img, 0.45, 0.0, img);
  cv::polylines(img, outlines, true, cv::Scalar(0, 60, 200), 1, cv::LINE_AA);
  if (!title.empty()) {
    // At 0.5, smaller when it would not fit between 8-pixel margins.
    int base = 0;
    const int wide = cv::getTextSize(title, cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, &base).width;
    const double scale = wide > img.cols - 16 ? 0.5 * (img.cols - 16) / wide : 0.5;
    cv::putText(img, title, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 1,
                cv::LINE_AA);
  }
  return img;
}

}  // namespace

void write_plan_png(const std::string& path, const DepthImage& depth, const CameraIntrinsics& k, const HandModel& hand,
                    const Eigen::Isometry3d& camera_from_palm, const Eigen::VectorXd& joints,
                    const std::vector<Eigen::Vector3d>& object_points, const std::string& title) {
  const cv::Mat img = draw_plan(depth, k, hand, camera_from_palm, joints, object_points, title);
  VG_CHECK(cv::imwrite(path, img), "plan picture: cannot write " << path);
}

constexpr int kMinMontageWidth = 520;  // pixels

void write_plan_montage_png(const std::string& path, const HandModel& hand, const std::vector<PlanTile>& tiles,
                            const std::string& title, int columns, int tile_width) {
  VG_CHECK(!tiles.empty(), "plan montage " << path << ": no plans to draw");
  VG_CHECK(columns >= 1 && tile_width >= 64,
           "plan montage: columns " << columns << " (>= 1), tile width " << tile_width << " (>= 64)");
  const cv::Scalar held(60, 180, 60), failed(50, 50, 220), white(255, 255, 255);
  const int border = 4, label_h = 22, head_h = 56, pad = 6;
  const DepthImage& first = tiles.front().depth;
  const int tile_h = static_cast<int>(std::lround(static_cast<double>(tile_width) * first.height / first.width));
  const int cols = std::min<int>(columns, static_cast<int>(tiles.size()));
  const int rows = (static_cast<int>(tiles.size()) + cols - 1) / cols;
  const int cell_w = tile_width + 2 * border + pad, cell_h = tile_h + 2 * border + label_h + pad;
  // At least as wide as the legend line (it ends near x = 500), however few the tiles.
  cv::Mat canvas(head_h + rows * cell_h + pad, std::max(cols * cell_w + pad, kMinMontageWidth), CV_8UC3, white);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  // The title, shrunk to fit, then the legend of the frames.
  int base = 0;
  const int wide = cv::getTextSize(title, font, 0.6, 1, &base).width;
  const double scale = wide > canvas.cols - 20 ? 0.6 * (canvas.cols - 20) / wide : 0.6;
  cv::putText(canvas, title, cv::Point(10, 22), font, scale, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::rectangle(canvas, cv::Rect(10, 34, 14, 14), held, cv::FILLED);
  cv::putText(canvas, "held in simulation", cv::Point(30, 46), font, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::rectangle(canvas, cv::Rect(190, 34, 14, 14), failed, cv::FILLED);
  cv::putText(canvas, "failed (the reason under the picture)", cv::Point(210, 46), font, 0.45, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  for (size_t i = 0; i < tiles.size(); ++i) {
    const PlanTile& t = tiles[i];
    const cv::Mat full = draw_plan(t.depth, t.intrinsics, hand, t.camera_from_palm, t.joints, t.object_points, "");
    cv::Mat small;
    cv::resize(full, small, cv::Size(tile_width, tile_h), 0, 0, cv::INTER_AREA);
    const int x = pad + static_cast<int>(i) % cols * cell_w, y = head_h + static_cast<int>(i) / cols * cell_h;
    cv::rectangle(canvas, cv::Rect(x, y, tile_width + 2 * border, tile_h + 2 * border), t.held ? held : failed,
                  cv::FILLED);
    small.copyTo(canvas(cv::Rect(x + border, y + border, tile_width, tile_h)));
    const int lw = cv::getTextSize(t.label, font, 0.4, 1, &base).width;
    const double ls = lw > tile_width + 2 * border ? 0.4 * (tile_width + 2 * border) / lw : 0.4;
    cv::putText(canvas, t.label, cv::Point(x, y + tile_h + 2 * border + 15), font, ls, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  VG_CHECK(cv::imwrite(path, canvas), "plan montage: cannot write " << path);
}

}  // namespace voxgrasp
