// Depth images: float metres, 0 = no reading, row-major [height][width]; PNG/TIFF I/O.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "data/render/camera.h"

namespace voxgrasp {

struct DepthImage {
  int width = 0, height = 0;
  std::vector<float> depth;  // [height * width], z-depth in metres along the optical axis, 0 = none

  DepthImage() = default;
  DepthImage(int w, int h, float fill = 0.0f) : width(w), height(h), depth(size_t(w) * h, fill) {}
  // Pixel (u = column, v = row). Unchecked.
  float at(int u, int v) const { return depth[size_t(v) * width + u]; }
  float& at(int u, int v) { return depth[size_t(v) * width + u]; }
  bool in_bounds(int u, int v) const { return u >= 0 && v >= 0 && u < width && v < height; }
  int valid_count() const;  // pixels with a reading (> 0)
};

// A read-only view of depth pixels held elsewhere: a DepthImage, or a caller's buffer (the Python
// module's float32 numpy arrays, read without a copy). Float metres, 0 = none, row-major
// [height][width]; the buffer must outlive the view.
struct DepthView {
  const float* data = nullptr;
  int width = 0, height = 0;

  DepthView() = default;
  DepthView(const float* pixels, int w, int h) : data(pixels), width(w), height(h) {}
  // Throws voxgrasp::Error when the image's buffer disagrees with its size.
  DepthView(const DepthImage& image);  // NOLINT: implicit, so every DepthImage is a view
  float at(int u, int v) const { return data[size_t(v) * width + u]; }
  size_t size() const { return size_t(width) * height; }
  int valid_count() const;  // pixels with a reading (> 0)
};

// Throws voxgrasp::Error if the buffer size disagrees with width*height, or if any value is NaN,
// infinite or negative (names the first bad pixel). `what` names the image in the message.
void validate_depth(const DepthImage& image, const std::string& what = "depth image");
void validate_depth(const DepthView& image, const std::string& what = "depth image");

// Reads a 16-bit PNG (millimetres) or a 32-bit float TIFF/EXR (metres). Other 8-bit images are
// rejected. Throws naming the path on an unreadable file, and on NaN/inf/negative values.
DepthImage read_depth(const std::string& path);
// The same, with a 16-bit PNG's units given: metres = value / depth_scale (1000 = millimetres;
// TUM RGB-D stores 5000 per metre). Float images are metres whatever the scale. Throws for a
// depth_scale that is not > 0.
DepthImage read_depth(const std::string& path, double depth_scale);
// 16-bit PNG, millimetres, rounded; depths beyond 65.535 m are written as 0 (no reading).
void write_depth_png(const DepthImage& image, const std::string& path);
// 32-bit float TIFF, metres (lossless).
void write_depth_tiff(const DepthImage& image, const std::string& path);
// 8-bit colourised preview (turbo colour map over the valid range, black = no reading).
void write_depth_preview(const DepthImage& image, const std::string& path);

// Camera-frame points (metres) of all pixels with a reading; `pixels` (optional) gets the
// pixel index v * width + u of each point.
std::vector<Eigen::Vector3d> backproject_depth(const DepthImage& image, const CameraIntrinsics& intrinsics,
                                               std::vector<int>* pixels = nullptr);

}  // namespace voxgrasp
