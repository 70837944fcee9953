// Kinect-style depth sensor noise applied to a clean render.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/random.h"
#include "data/render/camera.h"
#include "data/render/depth_image.h"

namespace voxgrasp {

// Defaults follow the structured-light/ToF Kinect measurements of Nguyen, Izadi and Lovell
// (3DIMPVT 2012): axial sigma_z(z) = a + b (z - z0)^2 with a = 1.2 mm, b = 1.9 mm/m^2, z0 = 0.4 m
// (we use a = 1.5 mm for a Kinect v2 floor), lateral sigma ~ 0.8 px, readings lost at grazing
// incidence and on depth discontinuities, millimetre quantisation.
struct SensorNoiseOptions {
  bool enabled = true;
  double axial_sigma_base = 0.0015;       // a, metres
  double axial_sigma_quadratic = 0.0019;  // b, metres per metre^2
  double axial_reference_depth = 0.4;     // z0, metres
  double lateral_sigma_px = 0.5;          // lateral jitter: sample depth at a pixel shifted by N(0, s^2) px
  double max_incidence_deg = 78.0;        // angle between ray and normal beyond which the reading is lost
  double edge_threshold = 0.02;           // metres: depth jump to a 4-neighbour that marks an edge pixel
  double edge_dropout = 0.7;              // probability that an edge pixel is lost
  double random_dropout = 0.002;          // probability that any pixel is lost
  double min_range = 0.3;                 // metres: readings nearer than this are lost
  double max_range = 4.5;                 // metres: readings farther than this are lost
  double quantization = 0.001;            // metres (millimetre steps); 0 = none

  bool IsValid(std::string* why) const;
  void validate() const;
};

// Axial standard deviation (metres) at z-depth z (metres).
double axial_sigma(const SensorNoiseOptions& options, double z);

// Applies, in order: lateral jitter, grazing-angle and depth-edge dropout, random dropout, axial
// Gaussian noise, range limits, quantisation. Normals (camera frame, unit, one per pixel, from
// DepthRenderer::render_full) are used when given, otherwise they are estimated from the depth.
// Deterministic for a given rng state whatever the thread count. No-op when !options.enabled.
void apply_sensor_noise(DepthImage& depth, const CameraIntrinsics& intrinsics, const SensorNoiseOptions& options,
                        Rng& rng, const std::vector<Eigen::Vector3f>* normals_camera = nullptr);

// Camera-frame unit normals estimated from depth by central differences of back-projected
// points (facing the camera); zero where a neighbour is missing or across a depth discontinuity
// (steep but planar surfaces keep their normal, so grazing incidence is detected from depth alone).
std::vector<Eigen::Vector3f> normals_from_depth(const DepthImage& depth, const CameraIntrinsics& intrinsics,
                                                double edge_threshold = 0.02);

}  // namespace voxgrasp
