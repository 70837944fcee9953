// Depth image I/O (OpenCV) and validation.
#include "data/render/depth_image.h"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.h"

namespace voxgrasp {

int DepthImage::valid_count() const {
  int n = 0;
  for (float d : depth) n += d > 0.0f;
  return n;
}

DepthView::DepthView(const DepthImage& image) : data(image.depth.data()), width(image.width), height(image.height) {
  VG_CHECK(image.depth.size() == size_t(image.width) * image.height,
           "depth image: buffer holds " << image.depth.size() << " values, expected " << image.width << "x"
                                        << image.height << " = " << size_t(image.width) * image.height);
}

int DepthView::valid_count() const {
  int n = 0;
  for (size_t i = 0; i < size(); ++i) n += data[i] > 0.0f;
  return n;
}

void validate_depth(const DepthImage& image, const std::string& what) {
  VG_CHECK(image.width > 0 && image.height > 0,
           what << ": size " << image.width << "x" << image.height << " must be positive");
  VG_CHECK(image.depth.size() == size_t(image.width) * image.height,
           what << ": buffer holds " << image.depth.size() << " values, expected " << image.width << "x" << image.height
                << " = " << size_t(image.width) * image.height);
  validate_depth(DepthView(image), what);
}

void validate_depth(const DepthView& image, const std::string& what) {
  VG_CHECK(image.width > 0 && image.height > 0,
           what << ": size " << image.width << "x" << image.height << " must be positive");
  for (size_t i = 0; i < image.size(); ++i) {
    const float d = image.data[i];
    VG_CHECK(std::isfinite(d) && d >= 0.0f, what << ": pixel (u " << i % image.width << ", v " << i / image.width
                                                 << ") has depth " << d
                                                 << " (expected finite and >= 0, 0 = no reading)");
  }
}

DepthImage read_depth(const std::string& path) { return read_depth(path, 1000.0); }

DepthImage read_depth(const std::string& path, double depth_scale) {
  VG_CHECK(depth_scale > 0.0 && std::isfinite(depth_scale),
           "read_depth: depth scale " << depth_scale << " (values per metre) must be > 0");
  std::error_code ec;
  VG_CHECK(std::filesystem::is_regular_file(path, ec), "read_depth: file '" << path << "' does not exist");
  cv::Mat m;
  try {  // OpenCV throws for some files it refuses (a header claiming more pixels than it reads)
    m = cv::imread(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE);
    if (m.empty()) m = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    VG_FAIL("read_depth: cannot read image '" << path << "' (OpenCV: " << e.err << ")");
  }
  VG_CHECK(!m.empty(), "read_depth: cannot read image '" << path << "'");
  VG_CHECK(m.channels() == 1,
           "read_depth: '" << path << "' has " << m.channels() << " channels, expected a single-channel depth image");
  DepthImage img(m.cols, m.rows);
  if (m.depth() == CV_16U) {
    const bool mm = depth_scale == 1000.0;  // millimetres: the float product of earlier files, bit for bit
    for (int v = 0; v < m.rows; ++v)
      for (int u = 0; u < m.cols; ++u)
        img.at(u, v) =
            mm ? 0.001f * m.at<std::uint16_t>(v, u) : static_cast<float>(m.at<std::uint16_t>(v, u) / depth_scale);
  } else if (m.depth() == CV_32F) {
    for (int v = 0; v < m.rows; ++v)
      for (int u = 0; u < m.cols; ++u) img.at(u, v) = m.at<float>(v, u);
  } else {
    VG_FAIL("read_depth: '" << path << "' has pixel depth " << m.depth()
                            << " (OpenCV code), expected 16-bit millimetres (PNG) or 32-bit float metres (TIFF/EXR)");
  }
  validate_depth(img, "read_depth: '" + path + "'");
  return img;
}

void write_depth_png(const DepthImage& image, const std::string& path) {
  validate_depth(image, "write_depth_png");
  cv::Mat m(image.height, image.width, CV_16UC1);
  for (int v = 0; v < image.height; ++v)
    for (int u = 0; u < image.width; ++u) {
      const double mm = std::round(1000.0 * image.at(u, v));
      m.at<std::uint16_t>(v, u) = mm > 65535.0 ? 0 : static_cast<std::uint16_t>(mm);
    }
  VG_CHECK(cv::imwrite(path, m), "write_depth_png: cannot write '" << path << "'");
}

void write_depth_tiff(const DepthImage& image, const std::string& path) {
  validate_depth(image, "write_depth_tiff");
  cv::Mat m(image.height, image.width, CV_32FC1, const_cast<float*>(image.depth.data()));
  VG_CHECK(cv::imwrite(path, m), "write_depth_tiff: cannot write '" << path << "'");
}

void write_depth_preview(const DepthImage& image, const std::string& path) {
  validate_depth(image, "write_depth_preview");
  // Colour range: 1st to 99th percentile of the readings, so a far horizon does not wash out
  // the object.
  std::vector<float> valid_depths;
  for (float d : image.depth)
    if (d > 0) valid_depths.push_back(d);
  float lo = 0.0f, hi = 0.0f;
  if (!valid_depths.empty()) {
    const size_t a = valid_depths.size() / 100, b = valid_depths.size() - 1 - valid_depths.size() / 100;
    std::nth_element(valid_depths.begin(), valid_depths.begin() + a, valid_depths.end());
    lo = valid_depths[a];
    std::nth_element(valid_depths.begin(), valid_depths.begin() + b, valid_depths.end());
    hi = valid_depths[b];
  }
  cv::Mat gray(image.height, image.width, CV_8UC1, cv::Scalar(0));
  cv::Mat valid(image.height, image.width, CV_8UC1, cv::Scalar(0));
  if (hi > 0) {
    const float range = std::max(hi - lo, 1e-6f);
    for (int v = 0; v < image.height; ++v)
      for (int u = 0; u < image.width; ++u) {
        const float d = image.at(u, v);
        if (d <= 0) continue;
        const float f = std::clamp((d - lo) / range, 0.0f, 1.0f);
        gray.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(255.0f * (1.0f - f));  // near = warm
        valid.at<std::uint8_t>(v, u) = 255;
      }
  }
  cv::Mat colour;
  cv::applyColorMap(gray, colour, cv::COLORMAP_TURBO);
  // Hill shading from the depth gradient (pixel angle of a ~365 px focal length) so surfaces stand
  // out from a table at similar depth; no shading across depth steps of more than 2 cm.
  constexpr float kPixelAngle = 1.0f / 365.0f;
  const Eigen::Vector3f light = Eigen::Vector3f(-1.0f, -1.0f, 2.0f).normalized();
  constexpr int r = 2;  // gradient over +-2 px: less speckle from sensor noise
  for (int v = r; v + r < image.height; ++v)
    for (int u = r; u + r < image.width; ++u) {
      const float z = image.at(u, v), zl = image.at(u - r, v), zr = image.at(u + r, v), zu = image.at(u, v - r),
                  zd = image.at(u, v + r);
      if (!(z > 0 && zl > 0 && zr > 0 && zu > 0 && zd > 0)) continue;
      if (std::max({std::abs(zl - z), std::abs(zr - z), std::abs(zu - z), std::abs(zd - z)}) > 0.02f) continue;
      const float gx = (zr - zl) / (2.0f * r * z * kPixelAngle), gy = (zd - zu) / (2.0f * r * z * kPixelAngle);
      const Eigen::Vector3f n = Eigen::Vector3f(-gx, -gy, 1.0f).normalized();
      const float shade = 0.45f + 0.55f * std::max(0.0f, n.dot(light));
      cv::Vec3b& c = colour.at<cv::Vec3b>(v, u);
      for (int ch = 0; ch < 3; ++ch) c[ch] = static_cast<std::uint8_t>(std::min(255.0f, c[ch] * shade / 0.85f));
    }
  cv::Mat black(colour.size(), colour.type(), cv::Scalar::all(0));
  black.copyTo(colour, valid == 0);
  VG_CHECK(cv::imwrite(path, colour), "write_depth_preview: cannot write '" << path << "'");
}

std::vector<Eigen::Vector3d> backproject_depth(const DepthImage& image, const CameraIntrinsics& k,
                                               std::vector<int>* pixels) {
  VG_CHECK(image.width == k.width && image.height == k.height,
           "backproject_depth: depth image is " << image.width << "x" << image.height << " but the camera is "
                                                << k.width << "x" << k.height);
  std::vector<Eigen::Vector3d> pts;
  if (pixels) pixels->clear();
  for (int v = 0; v < image.height; ++v)
    for (int u = 0; u < image.width; ++u) {
      const float d = image.at(u, v);
      if (!(d > 0)) continue;
      pts.push_back(backproject(k, u, v, d));
      if (pixels) pixels->push_back(v * image.width + u);
    }
  return pts;
}

}  // namespace voxgrasp
