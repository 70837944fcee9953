// Scene objects over the depth image; see objects_picture.h.
#include "plan/objects_picture.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <string>

#include "core/error.h"

namespace voxgrasp {

void write_objects_png(const std::string& path, const ScenePerception& s, int chosen) {
  const DepthImage& d = s.depth;
  float lo = 1e9f, hi = 0.0f;
  for (float z : d.depth)
    if (z > 0.0f) lo = std::min(lo, z), hi = std::max(hi, z);
  const float span = hi > lo ? hi - lo : 1.0f;
  cv::Mat img(d.height, d.width, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int v = 0; v < d.height; ++v)
    for (int u = 0; u < d.width; ++u) {
      const float z = d.at(u, v);
      if (!(z > 0.0f)) continue;
      const auto g = static_cast<unsigned char>(230.0f - 170.0f * (z - lo) / span);
      cv::Vec3b c(g, g, g);
      const int l = s.labels[static_cast<size_t>(v) * d.width + u];
      if (l == ScenePerception::kPlanePixel) {
        c = cv::Vec3b(static_cast<unsigned char>(std::min(255, g + 60)), static_cast<unsigned char>(g * 3 / 4),
                      static_cast<unsigned char>(g / 2));
      } else if (l >= 0) {
        c = s.objects[static_cast<size_t>(l)].graspable() ? cv::Vec3b(60, 200, 60) : cv::Vec3b(50, 50, 210);
      }
      img.at<cv::Vec3b>(v, u) = c;
    }
  for (const auto& o : s.objects) {
    const cv::Scalar box = o.id == chosen ? cv::Scalar(0, 230, 255) : cv::Scalar(200, 200, 200);
    cv::rectangle(img, cv::Point(o.u_min, o.v_min), cv::Point(o.u_max, o.v_max), box, o.id == chosen ? 2 : 1);
    const std::string text = std::to_string(o.id);
    int base = 0;
    const cv::Size sz = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.7, 2, &base);
    const cv::Point at(std::clamp(static_cast<int>(o.centre_pixel.x()) - sz.width / 2, 0, d.width - sz.width),
                       std::clamp(static_cast<int>(o.centre_pixel.y()) + sz.height / 2, sz.height, d.height - 1));
    cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(0, 0, 0), 4, cv::LINE_AA);
    cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
  }
  cv::putText(img, "green: graspable, red: not, blue: supporting plane", cv::Point(6, d.height - 8),
              cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  VG_CHECK(cv::imwrite(path, img), "plan: cannot write '" << path << "'");
}

}  // namespace voxgrasp
