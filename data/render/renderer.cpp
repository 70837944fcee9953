// Embree 3 depth renderer: object BVH in the object frame, rays moved into it per pose; the table
// plane z = 0 is intersected analytically.
#include "data/render/renderer.h"

#include <embree3/rtcore.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>

#include "core/error.h"

namespace voxgrasp {

bool RenderOptions::IsValid(std::string* why) const {
  if (!(max_depth > 0) || !std::isfinite(max_depth)) {
    if (why) *why = "render: max_depth " + std::to_string(max_depth) + " must be finite and > 0";
    return false;
  }
  if (!std::isfinite(table_half_extent)) {
    if (why) *why = "render: table_half_extent must be finite (<= 0 means infinite)";
    return false;
  }
  return true;
}

struct DepthRenderer::Impl {
  RenderOptions options;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  Eigen::AlignedBox3d bounds;  // object frame
  std::string name;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);  // the reference this renderer took on the shared device
  }

  void render(const Camera& camera, const Eigen::Isometry3d& world_from_object, DepthImage* depth,
              std::vector<std::uint8_t>* labels, std::vector<Eigen::Vector3f>* normals) const;
};

namespace {

// The first Embree error raised on this thread since the last clear (Embree calls the device's
// error function on the thread whose API call failed).
thread_local std::string embree_error_message;

void embree_error(void*, RTCError code, const char* str) {
  if (embree_error_message.empty())
    embree_error_message = std::string("embree error ") + std::to_string(int(code)) + ": " + (str ? str : "");
}

// One Embree device for the process (Embree: "an application typically creates a single device"):
// a device per renderer exhausted Embree after about a thousand objects in one job. BVH builds use
// one thread (rendering threads are ours, OpenMP). The device lives until exit; each renderer
// holds a reference.
RTCDevice shared_device() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice("threads=1");
    if (d) rtcSetDeviceErrorFunction(d, embree_error, nullptr);
    return d;
  }();
  return device;
}

// Serialises BVH builds: the shared device has one build thread, and builds are short.
std::mutex& build_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

DepthRenderer::DepthRenderer(const TriangleMesh& mesh, const RenderOptions& options) : impl_(std::make_unique<Impl>()) {
  std::string why;
  VG_CHECK(options.IsValid(&why), why);
  VG_CHECK(!mesh.triangles.empty(), "DepthRenderer: mesh '" << mesh.name << "' has no triangles");
  const int nv = mesh.num_vertices();
  for (const auto& t : mesh.triangles)
    for (int c = 0; c < 3; ++c)
      VG_CHECK(t[c] >= 0 && t[c] < nv, "DepthRenderer: mesh '" << mesh.name << "' has a triangle index " << t[c]
                                                               << " outside [0, " << nv << ")");
  impl_->options = options;
  impl_->name = mesh.name;
  impl_->bounds = mesh.bounds();
  embree_error_message.clear();
  RTCDevice device = shared_device();
  VG_CHECK(device != nullptr,
           "DepthRenderer: cannot create an Embree device (error " << int(rtcGetDeviceError(nullptr)) << ")");
  rtcRetainDevice(device);
  impl_->device = device;
  std::lock_guard<std::mutex> lock(build_mutex());
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), size_t(nv)));
  auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                            3 * sizeof(unsigned), mesh.triangles.size()));
  VG_CHECK(vb && ib,
           "DepthRenderer: Embree buffer allocation failed for '" << mesh.name << "': " << embree_error_message);
  for (int i = 0; i < nv; ++i)
    for (int c = 0; c < 3; ++c) vb[3 * i + c] = static_cast<float>(mesh.vertices[i][c]);
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c) ib[3 * t + c] = static_cast<unsigned>(mesh.triangles[t][c]);
  rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
  VG_CHECK(embree_error_message.empty(),
           "DepthRenderer: building the BVH of '" << mesh.name << "' failed: " << embree_error_message);
}

DepthRenderer::~DepthRenderer() = default;
DepthRenderer::DepthRenderer(DepthRenderer&&) noexcept = default;
DepthRenderer& DepthRenderer::operator=(DepthRenderer&&) noexcept = default;

const RenderOptions& DepthRenderer::options() const { return impl_->options; }

namespace {

// The camera of one render in the world and object frames. R_ab turns frame-b vectors into
// frame a; o_w, o_o: the camera centre in the world / object frame, metres.
struct RayFrames {
  Eigen::Matrix3d R_wc;
  Eigen::Vector3d o_w;
  Eigen::Isometry3d object_from_camera;
  Eigen::Matrix3d R_oc;
  Eigen::Vector3d o_o;
  Eigen::Matrix3d R_co;
  Eigen::Vector3d table_n_c;  // table normal (world +z) in the camera frame, for table pixels
  // World-frame ray direction change per pixel along u: the direction of pixel (u, v) is affine
  // in u along a row, so the table hit t = -o_z / d_z costs one division per pixel.
  Eigen::Vector3d du_w;
};

RayFrames ray_frames(const Camera& camera, const Eigen::Isometry3d& world_from_object) {
  const CameraIntrinsics& k = camera.intrinsics;
  RayFrames f;
  f.R_wc = camera.world_from_camera.rotation();
  f.o_w = camera.world_from_camera.translation();
  f.object_from_camera = world_from_object.inverse() * camera.world_from_camera;
  f.R_oc = f.object_from_camera.rotation();
  f.o_o = f.object_from_camera.translation();
  f.R_co = f.R_oc.transpose();
  f.table_n_c = f.R_wc.transpose() * Eigen::Vector3d::UnitZ();
  f.du_w = f.R_wc.col(0) / k.fx;
  return f;
}

// Pixels [u0, u1] × [v0, v1] (inclusive) that can see the object.
struct PixelWindow {
  int u0, u1, v0, v1;
  bool empty() const { return !(u0 <= u1 && v0 <= v1); }
};

// The window of the projected corners of the object's bounding box (object frame, metres), one
// pixel wider: the whole image when a corner is behind the camera, empty when all are.
PixelWindow object_window(const CameraIntrinsics& k, const Eigen::Isometry3d& camera_from_object,
                          const Eigen::AlignedBox3d& bounds) {
  const int W = k.width, H = k.height;
  PixelWindow w{0, W - 1, 0, H - 1};
  double umin = INFINITY, umax = -INFINITY, vmin = INFINITY, vmax = -INFINITY;
  bool behind = false, all_behind = true;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d p = camera_from_object * bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
    if (p.z() <= 1e-6) {
      behind = true;
      continue;
    }
    all_behind = false;
    const Eigen::Vector2d px = project(k, p);
    umin = std::min(umin, px.x()), umax = std::max(umax, px.x());
    vmin = std::min(vmin, px.y()), vmax = std::max(vmax, px.y());
  }
  if (all_behind) {
    w.u0 = 1, w.u1 = 0;  // empty window: the object is behind the camera
  } else if (!behind) {
    w.u0 = std::max(0, int(std::floor(umin)) - 1), w.u1 = std::min(W - 1, int(std::ceil(umax)) + 1);
    w.v0 = std::max(0, int(std::floor(vmin)) - 1), w.v1 = std::min(H - 1, int(std::ceil(vmax)) + 1);
  }
  return w;
}

// One image row of the outputs, [W] each; labels and normals may be null.
struct RowOutput {
  float* depth;              // z-depth, metres, 0 = no hit
  std::uint8_t* labels;      // PixelLabel values
  Eigen::Vector3f* normals;  // camera frame, unit, facing the camera
};

// The table plane (world z = 0) in the row with yc = (v − cy) / fy: z-depth where the ray hits it
// within max_depth (and within the square of half extent e when e > 0), label kTable, and the
// table normal turned towards the camera.
void render_table_row(const CameraIntrinsics& k, const RayFrames& f, const RenderOptions& options, double yc,
                      const RowOutput& row) {
  const int W = k.width;
  const double max_depth = options.max_depth;
  const double table_e = options.table_half_extent;
  const bool table_finite = table_e > 0;
  const Eigen::Vector3d& o_w = f.o_w;
  const Eigen::Vector3d& du_w = f.du_w;
  const Eigen::Vector3d d0 = f.R_wc * Eigen::Vector3d(-k.cx / k.fx, yc, 1.0);                // u = 0
  const Eigen::Vector3f n_table = f.table_n_c.cast<float>() * (o_w.z() < 0 ? -1.0f : 1.0f);  // faces the camera
  for (int u = 0; u < W; ++u) {
    const double dz = d0.z() + u * du_w.z();
    const double t = -o_w.z() / dz;
    if (!(t > 0 && t <= max_depth)) continue;
    if (table_finite) {
      const double x = o_w.x() + t * (d0.x() + u * du_w.x()), y = o_w.y() + t * (d0.y() + u * du_w.y());
      if (std::abs(x) > table_e || std::abs(y) > table_e) continue;
    }
    row.depth[u] = static_cast<float>(t);
    if (row.labels) row.labels[u] = std::uint8_t(PixelLabel::kTable);
    if (row.normals) row.normals[u] = n_table;
  }
}

// An object hit at pixel u of the row with yc = (v − cy) / fy: z-depth t (metres), label
// kObject, and the geometric normal Ng (object frame, any length) as a camera-frame unit normal
// facing the camera.
inline void store_object_hit(const CameraIntrinsics& k, const Eigen::Matrix3d& R_co, double yc, const RowOutput& row,
                             int u, float t, float ngx, float ngy, float ngz) {
  row.depth[u] = t;
  if (row.labels) row.labels[u] = std::uint8_t(PixelLabel::kObject);
  if (row.normals) {
    const Eigen::Vector3d d_c((u - k.cx) / k.fx, yc, 1.0);
    Eigen::Vector3d n = R_co * Eigen::Vector3d(ngx, ngy, ngz);
    if (n.dot(d_c) > 0) n = -n;
    const double len = n.norm();
    row.normals[u] = len > 0 ? Eigen::Vector3f((n / len).cast<float>()) : Eigen::Vector3f::Zero();
  }
}

// The object-frame rays of one row: from the camera centre o (metres), pixel u's direction is
// dir0 + u · dir_u (camera-frame z = 1, so the ray parameter is the z-depth).
struct RowRays {
  Eigen::Vector3d o;
  Eigen::Vector3d dir0;
  Eigen::Vector3d dir_u;
};

// Traces pixels u0..u1 of a row in packets of 8 (rtcIntersect8); each ray ends at the table
// depth already in the row, or at max_depth (metres).
void trace_row_packets(RTCScene scene, RTCIntersectContext* context, const CameraIntrinsics& k,
                       const Eigen::Matrix3d& R_co, const RowRays& rays, double yc, int u0, int u1, double max_depth,
                       const RowOutput& row) {
  const Eigen::Vector3d& o_o = rays.o;
  for (int ub = u0; ub <= u1; ub += 8) {
    alignas(32) RTCRayHit8 rh;
    alignas(32) int valid[8];
    for (int l = 0; l < 8; ++l) {
      const int u = ub + l;
      valid[l] = u <= u1 ? -1 : 0;
      const Eigen::Vector3d d = rays.dir0 + double(std::min(u, u1)) * rays.dir_u;
      rh.ray.org_x[l] = float(o_o.x()), rh.ray.org_y[l] = float(o_o.y()), rh.ray.org_z[l] = float(o_o.z());
      rh.ray.dir_x[l] = float(d.x()), rh.ray.dir_y[l] = float(d.y()), rh.ray.dir_z[l] = float(d.z());
      rh.ray.tnear[l] = 0.0f;
      const float t_table = u <= u1 ? row.depth[u] : 0.0f;
      rh.ray.tfar[l] = t_table > 0 ? t_table : float(max_depth);
      rh.ray.mask[l] = 0xFFFFFFFFu;
      rh.ray.flags[l] = 0;
      rh.ray.time[l] = 0.0f;
      rh.hit.geomID[l] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][l] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect8(valid, scene, context, &rh);
    for (int l = 0; l < 8; ++l)
      if (valid[l] && rh.hit.geomID[l] != RTC_INVALID_GEOMETRY_ID)
        store_object_hit(k, R_co, yc, row, ub + l, rh.ray.tfar[l], rh.hit.Ng_x[l], rh.hit.Ng_y[l], rh.hit.Ng_z[l]);
  }
}

// The same one ray at a time (rtcIntersect1).
void trace_row_single(RTCScene scene, RTCIntersectContext* context, const CameraIntrinsics& k,
                      const Eigen::Matrix3d& R_co, const RowRays& rays, double yc, int u0, int u1, double max_depth,
                      const RowOutput& row) {
  const Eigen::Vector3d& o_o = rays.o;
  for (int u = u0; u <= u1; ++u) {
    const Eigen::Vector3d d = rays.dir0 + double(u) * rays.dir_u;
    RTCRayHit rh;
    rh.ray.org_x = float(o_o.x()), rh.ray.org_y = float(o_o.y()), rh.ray.org_z = float(o_o.z());
    rh.ray.dir_x = float(d.x()), rh.ray.dir_y = float(d.y()), rh.ray.dir_z = float(d.z());
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = row.depth[u] > 0 ? row.depth[u] : float(max_depth);
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.flags = 0;
    rh.ray.time = 0.0f;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, context, &rh);
    if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID)
      store_object_hit(k, R_co, yc, row, u, rh.ray.tfar, rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  }
}

}  // namespace

void DepthRenderer::Impl::render(const Camera& camera, const Eigen::Isometry3d& world_from_object, DepthImage* depth,
                                 std::vector<std::uint8_t>* labels, std::vector<Eigen::Vector3f>* normals) const {
  const CameraIntrinsics& k = camera.intrinsics;
  k.validate();
  const int W = k.width, H = k.height;
  *depth = DepthImage(W, H, 0.0f);
  if (labels) labels->assign(size_t(W) * H, std::uint8_t(PixelLabel::kNone));
  if (normals) normals->assign(size_t(W) * H, Eigen::Vector3f::Zero());

  const RayFrames f = ray_frames(camera, world_from_object);
  const PixelWindow window = object_window(k, f.object_from_camera.inverse(), bounds);
  float* out = depth->depth.data();
#pragma omp parallel for schedule(dynamic, 16)
  for (int v = 0; v < H; ++v) {
    const RowOutput row{out + size_t(v) * W, labels ? labels->data() + size_t(v) * W : nullptr,
                        normals ? normals->data() + size_t(v) * W : nullptr};
    const double yc = (v - k.cy) / k.fy;
    if (options.table) render_table_row(k, f, options, yc, row);
    if (window.empty() || v < window.v0 || v > window.v1) continue;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    const RowRays rays{f.o_o, f.R_oc * Eigen::Vector3d(-k.cx / k.fx, yc, 1.0), f.R_oc.col(0) / k.fx};
    if (options.ray_packets)
      trace_row_packets(scene, &context, k, f.R_co, rays, yc, window.u0, window.u1, options.max_depth, row);
    else trace_row_single(scene, &context, k, f.R_co, rays, yc, window.u0, window.u1, options.max_depth, row);
  }
}

DepthImage DepthRenderer::render(const Camera& camera, const Eigen::Isometry3d& world_from_object) const {
  DepthImage depth;
  impl_->render(camera, world_from_object, &depth, nullptr, nullptr);
  return depth;
}

RenderOutput DepthRenderer::render_full(const Camera& camera, const Eigen::Isometry3d& world_from_object) const {
  RenderOutput out;
  impl_->render(camera, world_from_object, &out.depth, &out.labels, &out.normals);
  return out;
}

}  // namespace voxgrasp
