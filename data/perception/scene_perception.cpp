// Objects on the supporting plane, their verdicts and the choice of one; see scene_perception.h.
#include "data/perception/scene_perception.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <sstream>

#include "core/enum_names.h"
#include "core/error.h"
#include "data/perception/object_frame.h"

namespace voxgrasp {

namespace {

constexpr EnumName<ObjectVerdict> kVerdictNames[] = {{ObjectVerdict::kGraspable, "graspable"},
                                                     {ObjectVerdict::kNotOnPlane, "not on the plane"},
                                                     {ObjectVerdict::kTouchesBorder, "touching the image border"},
                                                     {ObjectVerdict::kOutOfReach, "out of reach"},
                                                     {ObjectVerdict::kTooLarge, "too large for the hand"},
                                                     {ObjectVerdict::kTooSmall, "too small for the hand"}};

// Union-find over pixel indices.
int find_root(std::vector<int>& parent, int i) {
  while (parent[static_cast<size_t>(i)] != i) {
    parent[static_cast<size_t>(i)] = parent[static_cast<size_t>(parent[static_cast<size_t>(i)])];
    i = parent[static_cast<size_t>(i)];
  }
  return i;
}

// At most this many points (evenly strided) measure an object's box for its verdict.
constexpr size_t kVerdictPoints = 2000;

// Per-thread scratch arrays of one image (kept between calls: a fresh 10 MB each call costs more
// in page faults than the work that fills it).
struct Scratch {
  std::vector<Eigen::Vector3f> point;  // [H*W] camera frame, z = 0 where no reading in range
  std::vector<char> above;             // [H*W]
  std::vector<int> parent, count, id_of_root;
};

}  // namespace

const char* object_verdict_name(ObjectVerdict v) { return enum_name(v, kVerdictNames); }

bool GraspableOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (!(max_extent > 0.0 && max_width > 0.0)) os << "max_extent and max_width must be > 0";
  else if (!(min_extent >= 0.0 && min_extent < max_extent)) os << "need 0 <= min_extent < max_extent";
  else if (!(max_distance > 0.0)) os << "max_distance must be > 0 (got " << max_distance << ")";
  else if (border_margin < 0) os << "border_margin must be >= 0 (got " << border_margin << ")";
  else if (!(max_gap >= 0.0)) os << "max_gap must be >= 0 (got " << max_gap << ")";
  if (why) *why = os.str();
  return os.str().empty();
}

bool SceneOptions::IsValid(std::string* why) const {
  std::string sub;
  std::ostringstream os;
  if (!perception.IsValid(&sub)) os << "perception: " << sub;
  else if (!filters.IsValid(&sub)) os << "filters: " << sub;
  else if (!plane.IsValid(&sub)) os << "plane: " << sub;
  else if (!graspable.IsValid(&sub)) os << "graspable: " << sub;
  else if (!(link_distance > 0.0)) os << "link_distance must be > 0 (got " << link_distance << ")";
  else if (link_radius < 1 || link_radius > 4) os << "link_radius must be in 1..4 (got " << link_radius << ")";
  else if (min_object_pixels < 3) os << "min_object_pixels must be >= 3 (got " << min_object_pixels << ")";
  if (why) *why = os.str();
  return os.str().empty();
}

void SceneOptions::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), "scene options: " << why);
}

std::string ScenePerception::str() const {
  std::ostringstream os;
  os.precision(3);
  int graspable = 0;
  for (const auto& o : objects) graspable += o.graspable();
  os << "scene: " << valid_pixels << " readings (" << filtered.flying_pixels << " flying, " << filtered.speckle_pixels
     << " speckle removed), " << support.candidates.size() << " plane" << (support.candidates.size() == 1 ? "" : "s")
     << " found, supporting plane " << support.chosen << " (n " << plane().normal.x() << " " << plane().normal.y()
     << " " << plane().normal.z() << ", " << plane().offset << " m from the camera), " << above_pixels
     << " pixels above, " << objects.size() << " objects, " << graspable << " graspable, " << seconds * 1e3 << " ms";
  return os.str();
}

std::string ScenePerception::table() const {
  std::ostringstream os;
  char line[256];
  std::snprintf(line, sizeof line, "%3s  %-20s  %-22s  %7s  %7s  %s\n", "id", "size x y z (m)",
                "centre x y z (m, camera)", "dist m", "pixels", "verdict");
  os << line;
  for (const auto& o : objects) {
    std::snprintf(line, sizeof line, "%3d  %6.3f %6.3f %6.3f  %7.3f %7.3f %6.3f  %7.3f  %7d  %s\n", o.id, o.size.x(),
                  o.size.y(), o.size.z(), o.centre.x(), o.centre.y(), o.centre.z(), o.distance, o.pixels,
                  o.reason.c_str());
    os << line;
  }
  return os.str();
}

ScenePerception perceive_scene(const DepthView& depth, const Camera& camera, const SceneOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  o.validate();
  validate_depth_and_camera(depth, camera);
  const CameraIntrinsics& K = camera.intrinsics;
  ScenePerception s;
  s.intrinsics = K;
  s.filtered = filter_depth(depth, s.depth, o.filters);
  const int w = K.width, h = K.height;
  const PerceptionOptions& po = o.perception;

  // Readings in range, as camera-frame points (float: 640x480 of them); samples for the plane.
  thread_local Scratch scratch;
  std::vector<Eigen::Vector3f>& point = scratch.point;
  point.resize(static_cast<size_t>(w) * h);  // every pixel written below
  std::vector<Eigen::Vector3d> samples;
  const double ifx = 1.0 / K.fx, ify = 1.0 / K.fy;
  int valid_pixels = 0;
#pragma omp parallel for schedule(static) reduction(+ : valid_pixels)
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const double z = s.depth.at(u, v);
      const size_t i = static_cast<size_t>(v) * w + u;
      if (!(z > 0.0) || z < po.min_depth || z > po.max_depth) {
        point[i] = Eigen::Vector3f::Zero();
        continue;
      }
      point[i] = Eigen::Vector3d((u - K.cx) * z * ifx, (v - K.cy) * z * ify, z).cast<float>();
      ++valid_pixels;
    }
  s.valid_pixels = valid_pixels;
  for (int v = 0; v < h; v += o.plane.stride)
    for (int u = 0; u < w; u += o.plane.stride) {
      const size_t i = static_cast<size_t>(v) * w + u;
      if (point[i].z() > 0.0f) samples.push_back(backproject(K, u, v, s.depth.at(u, v)));
    }
  VG_CHECK(s.valid_pixels > 0, "perception: no depth readings between min_depth " << po.min_depth << " m and max_depth "
                                                                                  << po.max_depth << " m");
  const bool use_pose = po.use_camera_pose && camera.has_pose;
  const Eigen::Vector3d up = camera.world_from_camera.linear().transpose() * Eigen::Vector3d::UnitZ();
  s.support = find_supporting_plane(samples, use_pose ? &up : nullptr, o.plane);
  const TablePlane& plane = s.support.plane;

  // Pixel classes: plane, above (object candidates), other.
  s.labels.assign(point.size(), ScenePerception::kNoObject);
  std::vector<char>& above = scratch.above;
  above.assign(point.size(), 0);
  const long n_pixels = static_cast<long>(point.size());
  int above_pixels = 0;
#pragma omp parallel for schedule(static) reduction(+ : above_pixels)
  for (long i = 0; i < n_pixels; ++i) {
    if (!(point[i].z() > 0.0f)) continue;
    const Eigen::Vector3d p = point[i].cast<double>();
    const double hgt = plane.height(p);
    const double q = o.plane.quantisation * p.z() * p.z();
    if (std::abs(hgt) <= plane_threshold(o.plane, p.z())) s.labels[i] = ScenePerception::kPlanePixel;
    if (hgt > po.above_table_margin + q && hgt <= po.max_object_height) {
      above[i] = 1;
      ++above_pixels;
      s.labels[i] = ScenePerception::kNoObject;
    }
  }
  s.above_pixels = above_pixels;

  // Image-space Euclidean clustering of the above pixels (forward half of the window).
  // Only the entries of above pixels are initialised and read.
  std::vector<int>& parent = scratch.parent;
  parent.resize(point.size());
  for (long i = 0; i < n_pixels; ++i)
    if (above[static_cast<size_t>(i)]) parent[static_cast<size_t>(i)] = static_cast<int>(i);
  // Link distance grows with the depth step between neighbours (quantisation · z²).
  const float link0 = static_cast<float>(o.link_distance), q = static_cast<float>(o.plane.quantisation);
  const int r = o.link_radius;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const int i = v * w + u;
      if (!above[static_cast<size_t>(i)]) continue;
      const float zi = point[static_cast<size_t>(i)].z();
      const float link = link0 + q * zi * zi, link2 = link * link;
      for (int dv = 0; dv <= r; ++dv)
        for (int du = -r; du <= r; ++du) {
          if (dv == 0 && du <= 0) continue;
          const int uu = u + du, vv = v + dv;
          if (uu < 0 || uu >= w || vv >= h) continue;
          const int j = vv * w + uu;
          if (!above[static_cast<size_t>(j)]) continue;
          if ((point[static_cast<size_t>(i)] - point[static_cast<size_t>(j)]).squaredNorm() > link2) continue;
          const int a = find_root(parent, i), b = find_root(parent, j);
          if (a != b) parent[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
        }
    }
  // Regions by root; those large enough are objects, by size (ties: first pixel).
  std::vector<int>& count = scratch.count;
  count.resize(point.size());
  for (size_t i = 0; i < point.size(); ++i)
    if (above[i]) count[i] = 0;
  for (size_t i = 0; i < point.size(); ++i)
    if (above[i]) ++count[static_cast<size_t>(find_root(parent, static_cast<int>(i)))];
  std::vector<int> roots;
  for (size_t i = 0; i < point.size(); ++i)
    if (above[i] && parent[i] == static_cast<int>(i) && count[i] >= o.min_object_pixels)
      roots.push_back(static_cast<int>(i));
  std::stable_sort(roots.begin(), roots.end(),
                   [&](int a, int b) { return count[static_cast<size_t>(a)] > count[static_cast<size_t>(b)]; });
  std::vector<int>& id_of_root = scratch.id_of_root;
  id_of_root.resize(point.size());
  for (size_t i = 0; i < point.size(); ++i)
    if (above[i] && parent[i] == static_cast<int>(i)) id_of_root[i] = -1;
  for (size_t k = 0; k < roots.size(); ++k) id_of_root[static_cast<size_t>(roots[k])] = static_cast<int>(k);
  s.object_pixels.assign(roots.size(), {});
  for (size_t k = 0; k < roots.size(); ++k)
    s.object_pixels[k].reserve(static_cast<size_t>(count[static_cast<size_t>(roots[k])]));
  for (size_t i = 0; i < point.size(); ++i) {
    if (!above[i]) continue;
    const int id = id_of_root[static_cast<size_t>(find_root(parent, static_cast<int>(i)))];
    if (id < 0) continue;
    s.labels[i] = id;
    s.object_pixels[static_cast<size_t>(id)].push_back(static_cast<int>(i));
  }

  // The sensor's field: the bounding box of the readings (many sensors leave bands of the image
  // without any), whose edge cuts objects as the image's edge does.
  int field_u0 = w, field_v0 = h, field_u1 = -1, field_v1 = -1;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      if (depth.at(u, v) > 0.0f) {
        field_u0 = std::min(field_u0, u), field_u1 = std::max(field_u1, u);
        field_v0 = std::min(field_v0, v), field_v1 = std::max(field_v1, v);
      }

  // Each object's box and verdict.
  const GraspableOptions& g = o.graspable;
  s.objects.resize(roots.size());
  for (size_t k = 0; k < roots.size(); ++k) {
    PlaneObject& ob = s.objects[k];
    const std::vector<int>& px = s.object_pixels[k];
    ob.id = static_cast<int>(k);
    ob.pixels = static_cast<int>(px.size());
    ob.u_min = w, ob.v_min = h, ob.u_max = -1, ob.v_max = -1;
    ob.lowest = std::numeric_limits<double>::infinity();
    double highest = 0.0;
    for (int i : px) {
      const int u = i % w, v = i / w;
      ob.u_min = std::min(ob.u_min, u), ob.u_max = std::max(ob.u_max, u);
      ob.v_min = std::min(ob.v_min, v), ob.v_max = std::max(ob.v_max, v);
      const double hgt = plane.height(point[static_cast<size_t>(i)].cast<double>());
      ob.lowest = std::min(ob.lowest, hgt);
      highest = std::max(highest, hgt);
    }
    const size_t stride = std::max<size_t>(1, px.size() / kVerdictPoints);
    std::vector<Eigen::Vector3d> pts;
    pts.reserve(px.size() / stride + 1);
    for (size_t n = 0; n < px.size(); n += stride) pts.push_back(point[static_cast<size_t>(px[n])].cast<double>());
    const ObjectFrame frame = compute_object_frame(pts, plane, po.frame);
    ob.size = frame.size;
    ob.centre = frame.camera_from_object.translation();
    ob.distance = ob.centre.norm();
    ob.centre_pixel = project(K, ob.centre);
    const double largest = ob.size.maxCoeff(), width = std::min(ob.size.x(), ob.size.y());
    std::ostringstream why;
    why.precision(3);
    const int bm = g.border_margin;
    if (ob.lowest > g.max_gap && ob.lowest > 0.5 * highest) {
      ob.verdict = ObjectVerdict::kNotOnPlane;
      why << " (lowest point " << ob.lowest << " m above it > " << g.max_gap << " m and > half its top's " << highest
          << " m)";
    } else if (ob.u_min - field_u0 < bm || ob.v_min - field_v0 < bm || field_u1 - ob.u_max < bm ||
               field_v1 - ob.v_max < bm) {
      ob.verdict = ObjectVerdict::kTouchesBorder;
    } else if (ob.distance > g.max_distance) {
      ob.verdict = ObjectVerdict::kOutOfReach;
      why << " (" << ob.distance << " m > " << g.max_distance << " m)";
    } else if (largest > g.max_extent) {
      ob.verdict = ObjectVerdict::kTooLarge;
      why << " (" << largest << " m > " << g.max_extent << " m)";
    } else if (width > g.max_width) {
      ob.verdict = ObjectVerdict::kTooLarge;
      why << " (" << width << " m wide > the hand's " << g.max_width << " m)";
    } else if (largest < g.min_extent) {
      ob.verdict = ObjectVerdict::kTooSmall;
      why << " (" << largest << " m < " << g.min_extent << " m)";
    }
    ob.reason = std::string(object_verdict_name(ob.verdict)) + why.str();
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

int choose_object(const ScenePerception& s, const ObjectQuery& q) {
  const int w = s.depth.width, h = s.depth.height;
  switch (q.kind) {
    case ObjectQuery::Kind::kDefault: {
      int best = -1;
      double best_d = std::numeric_limits<double>::infinity();
      const Eigen::Vector2d c(s.intrinsics.cx, s.intrinsics.cy);
      for (const auto& o : s.objects) {
        if (!o.graspable()) continue;
        const double d = (o.centre_pixel - c).norm();
        if (d < best_d) best_d = d, best = o.id;
      }
      if (best >= 0) return best;
      if (s.objects.empty())
        VG_FAIL("no graspable object: no object stands on the supporting plane ("
                << s.above_pixels << " pixels above it, none in a region of at least the minimum object size)");
      int counts[6] = {0, 0, 0, 0, 0, 0};
      for (const auto& o : s.objects) ++counts[static_cast<int>(o.verdict)];
      std::ostringstream os;
      os << "no graspable object: " << s.objects.size() << " object" << (s.objects.size() == 1 ? "" : "s")
         << " on the supporting plane, none graspable (";
      bool first = true;
      for (int v = 1; v < 6; ++v) {
        if (!counts[v]) continue;
        os << (first ? "" : ", ") << counts[v] << " " << object_verdict_name(static_cast<ObjectVerdict>(v));
        first = false;
      }
      double nearest = std::numeric_limits<double>::infinity();
      for (const auto& o : s.objects) nearest = std::min(nearest, o.distance);
      os.precision(3);
      os << "; nearest " << nearest << " m away)";
      VG_FAIL(os.str());
    }
    case ObjectQuery::Kind::kId:
      VG_CHECK(q.id >= 0 && q.id < static_cast<int>(s.objects.size()),
               "object " << q.id << " does not exist (the scene has " << s.objects.size() << " objects, ids 0-"
                         << static_cast<int>(s.objects.size()) - 1 << ")");
      return q.id;
    case ObjectQuery::Kind::kPixel: {
      VG_CHECK(q.u >= 0 && q.v >= 0 && q.u < w && q.v < h,
               "pixel (" << q.u << ", " << q.v << ") is outside the " << w << "x" << h << " image");
      const int at = s.labels[static_cast<size_t>(q.v) * w + q.u];
      if (at >= 0) return at;
      VG_CHECK(at != ScenePerception::kPlanePixel,
               "pixel (" << q.u << ", " << q.v << ") is on the supporting plane, not on an object");
      // Nearest object pixel within 5 px (edges lose pixels to the filters).
      constexpr int kSnap = 5;
      int best = -1, best_d2 = kSnap * kSnap + 1;
      for (int dv = -kSnap; dv <= kSnap; ++dv)
        for (int du = -kSnap; du <= kSnap; ++du) {
          const int u = q.u + du, v = q.v + dv;
          if (u < 0 || v < 0 || u >= w || v >= h) continue;
          const int l = s.labels[static_cast<size_t>(v) * w + u];
          if (l >= 0 && du * du + dv * dv < best_d2) best_d2 = du * du + dv * dv, best = l;
        }
      VG_CHECK(best >= 0, "pixel (" << q.u << ", " << q.v << ") is on no object ("
                                    << (s.depth.at(q.u, q.v) > 0.0f ? "its reading is not above the supporting plane"
                                                                    : "no depth reading there")
                                    << ", and no object pixel within " << kSnap << " px)");
      return best;
    }
    case ObjectQuery::Kind::kRoi: {
      VG_CHECK(q.w > 0 && q.h > 0 && q.x >= 0 && q.y >= 0 && q.x + q.w <= w && q.y + q.h <= h,
               "ROI " << q.x << "," << q.y << "," << q.w << "," << q.h << " (x, y, width, height) is not inside the "
                      << w << "x" << h << " image");
      std::vector<int> inside(s.objects.size(), 0);
      for (int v = q.y; v < q.y + q.h; ++v)
        for (int u = q.x; u < q.x + q.w; ++u) {
          const int l = s.labels[static_cast<size_t>(v) * w + u];
          if (l >= 0) ++inside[static_cast<size_t>(l)];
        }
      const auto it = std::max_element(inside.begin(), inside.end());
      VG_CHECK(it != inside.end() && *it > 0,
               "ROI " << q.x << "," << q.y << "," << q.w << "," << q.h << " holds no object pixel");
      return static_cast<int>(it - inside.begin());
    }
  }
  VG_FAIL("choose_object: unknown query kind");
}

PerceptionResult object_perception(const ScenePerception& s, int id, const SceneOptions& o) {
  VG_CHECK(id >= 0 && id < static_cast<int>(s.objects.size()), "object " << id << " does not exist");
  const auto t0 = std::chrono::steady_clock::now();
  const int w = s.depth.width;
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(s.object_pixels[static_cast<size_t>(id)].size());
  for (int i : s.object_pixels[static_cast<size_t>(id)]) {
    const int u = i % w, v = i / w;
    pts.push_back(backproject(s.intrinsics, u, v, s.depth.at(u, v)));
  }
  PerceptionResult r = perceive_cluster(pts, s.plane(), o.perception);
  r.valid_pixels = s.valid_pixels;
  r.plane_samples = s.support.samples;
  r.table_inliers = s.support.candidates[static_cast<size_t>(s.support.chosen)].inliers;
  r.clusters = static_cast<int>(s.objects.size());
  r.seconds = s.seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace voxgrasp
