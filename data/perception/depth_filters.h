// Filters for the artefacts of real depth sensors (structured light and stereo), run on the depth
// image before perception of a scene. Eigen-free, own code (OpenCV's filterSpeckles works on 16-bit
// disparity with a fixed step; here the step grows with depth, as the sensors' error does).
//
//   - flying pixels: at a depth edge a sensor reports readings between the foreground and the
//     background (mixed pixels). A reading that differs by more than flying_pixel_ratio · z from
//     BOTH of its neighbours along its row, or along its column, lies off both surfaces and is
//     removed (both neighbours must have readings; a pixel next to a hole is kept).
//   - speckle: small islands of readings (matching noise of stereo, multipath of structured
//     light). 4-connected regions whose neighbours differ by at most speckle_step_ratio · z, of at
//     most speckle_max_pixels pixels, are removed. Off by default: an island above the plane is
//     a region of its own in scene perception's clustering and is dropped below
//     min_object_pixels, and islands on the plane do not move RANSAC; on both real captures the
//     object list is the same with speckle_max_pixels 30, which costs 2-3 ms per 640x480 image.
//   - holes (no reading, 0) are not filled: filling would invent geometry; perception links object
//     pixels across gaps of one pixel instead (scene_perception.h).
//   - quantisation: the depth step of a disparity sensor grows as z²; perception's plane and
//     height thresholds grow with it (supporting_plane.h, `quantisation`).
#pragma once

#include <string>

#include "data/render/depth_image.h"

namespace voxgrasp {

struct DepthFilterOptions {
  double flying_pixel_ratio = 0.03;  // relative depth jump to both neighbours; 0 = off
  int speckle_max_pixels = 0;        // regions of at most this many pixels are removed; 0 = off
                                     // (default: scene perception drops regions below
                                     // min_object_pixels instead, see scene_perception.h)
  double speckle_step_ratio = 0.03;  // relative depth step that links 4-neighbours into a region
  bool IsValid(std::string* why) const;
};

struct DepthFilterStats {
  int flying_pixels = 0;   // readings removed as flying pixels
  int speckle_pixels = 0;  // readings removed in speckle regions
};

// `out` = `in` (metres, 0 = none) with the filtered readings set to 0. Throws on bad options.
DepthFilterStats filter_depth(const DepthView& in, DepthImage& out, const DepthFilterOptions& options = {});

}  // namespace voxgrasp
