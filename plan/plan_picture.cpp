// Planned hand over the depth image.
#include "plan/plan_picture.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>

#include "core/error.h"

namespace voxgrasp {

void write_plan_png(const std::string& path, const DepthImage& depth, const CameraIntrinsics& k, const HandModel& hand,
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
    cv::putText(img, title, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  VG_CHECK(cv::imwrite(path, img), "plan picture: cannot write " << path);
}

}  // namespace voxgrasp
