// Kinect-style sensor noise: lateral jitter, grazing-angle and edge dropout, axial noise growing
// quadratically with depth, range limits and millimetre quantisation.
#include "data/render/sensor_noise.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "core/error.h"

namespace voxgrasp {

bool SensorNoiseOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  auto prob = [](double p) { return p >= 0 && p <= 1; };
  if (!(axial_sigma_base >= 0 && axial_sigma_quadratic >= 0))
    os << "sensor noise: axial sigma terms (" << axial_sigma_base << ", " << axial_sigma_quadratic << ") must be >= 0";
  else if (!(lateral_sigma_px >= 0)) os << "sensor noise: lateral_sigma_px " << lateral_sigma_px << " must be >= 0";
  else if (!(max_incidence_deg > 0 && max_incidence_deg <= 90))
    os << "sensor noise: max_incidence_deg " << max_incidence_deg << " must be in (0, 90]";
  else if (!(edge_threshold > 0)) os << "sensor noise: edge_threshold " << edge_threshold << " must be > 0";
  else if (!prob(edge_dropout) || !prob(random_dropout))
    os << "sensor noise: dropout probabilities (" << edge_dropout << ", " << random_dropout << ") must be in [0, 1]";
  else if (!(min_range >= 0 && max_range > min_range))
    os << "sensor noise: range [" << min_range << ", " << max_range << "] must satisfy 0 <= min < max";
  else if (!(quantization >= 0)) os << "sensor noise: quantization " << quantization << " must be >= 0";
  if (os.str().empty()) return true;
  if (why) *why = os.str();
  return false;
}

void SensorNoiseOptions::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), why);
}

double axial_sigma(const SensorNoiseOptions& o, double z) {
  const double dz = z - o.axial_reference_depth;
  return o.axial_sigma_base + o.axial_sigma_quadratic * dz * dz;
}

namespace {

// Neighbours (zm, z, zp) along one image axis belong to one smooth surface: small depth steps, or
// a steep plane (a plane's inverse depth is affine in the pixel coordinates, so its second
// difference vanishes even where the depth steps are large at grazing incidence).
// SplitMix64 as a standard URBG: a cheap per-row generator seeded from an Rng stream.
struct SplitMix64 {
  using result_type = std::uint64_t;
  std::uint64_t state;
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type(0); }
  result_type operator()() { return mix_seed(state += 0x9E3779B97F4A7C15ull); }
};

bool smooth_triple(float zm, float z, float zp, double threshold) {
  if (!(zm > 0 && z > 0 && zp > 0)) return false;
  if (std::abs(zm - z) <= threshold && std::abs(zp - z) <= threshold) return true;
  const double im = 1.0 / zm, i0 = 1.0 / z, ip = 1.0 / zp;
  const double step = std::max(std::abs(im - i0), std::abs(ip - i0));
  return std::abs(im + ip - 2 * i0) <= 0.05 * step && (im - i0) * (i0 - ip) > 0;
}

}  // namespace

std::vector<Eigen::Vector3f> normals_from_depth(const DepthImage& depth, const CameraIntrinsics& k,
                                                double edge_threshold) {
  const int W = depth.width, H = depth.height;
  std::vector<Eigen::Vector3f> n(size_t(W) * H, Eigen::Vector3f::Zero());
#pragma omp parallel for schedule(static)
  for (int v = 1; v < H - 1; ++v)
    for (int u = 1; u < W - 1; ++u) {
      const float z = depth.at(u, v);
      if (!(z > 0)) continue;
      const float zl = depth.at(u - 1, v), zr = depth.at(u + 1, v), zu = depth.at(u, v - 1), zd = depth.at(u, v + 1);
      if (!smooth_triple(zl, z, zr, edge_threshold) || !smooth_triple(zu, z, zd, edge_threshold)) continue;
      const Eigen::Vector3d dx = backproject(k, u + 1, v, zr) - backproject(k, u - 1, v, zl);
      const Eigen::Vector3d dy = backproject(k, u, v + 1, zd) - backproject(k, u, v - 1, zu);
      Eigen::Vector3d nn = dx.cross(dy);
      const double len = nn.norm();
      if (!(len > 0)) continue;
      nn /= len;
      if (nn.dot(backproject(k, u, v, z)) > 0) nn = -nn;
      n[size_t(v) * W + u] = nn.cast<float>();
    }
  return n;
}

void apply_sensor_noise(DepthImage& depth, const CameraIntrinsics& k, const SensorNoiseOptions& o, Rng& rng,
                        const std::vector<Eigen::Vector3f>* normals_in) {
  if (!o.enabled) return;
  o.validate();
  k.validate();
  VG_CHECK(depth.width == k.width && depth.height == k.height,
           "apply_sensor_noise: depth image is " << depth.width << "x" << depth.height << " but the camera is "
                                                 << k.width << "x" << k.height);
  validate_depth(depth, "apply_sensor_noise");
  const int W = depth.width, H = depth.height;
  std::vector<Eigen::Vector3f> estimated;
  if (normals_in) {
    VG_CHECK(normals_in->size() == size_t(W) * H,
             "apply_sensor_noise: " << normals_in->size() << " normals for " << W << "x" << H << " pixels");
  } else {
    estimated = normals_from_depth(depth, k, o.edge_threshold);
  }
  const std::vector<Eigen::Vector3f>& normals = normals_in ? *normals_in : estimated;
  const DepthImage clean = depth;
  const double cos_max = std::cos(o.max_incidence_deg * M_PI / 180.0);
  const std::uint64_t seed = rng.next();

  // Depth edges of the clean image, once: a missing neighbour, or a discontinuity along either
  // image axis (inverse depths precomputed so the smoothness test needs no division).
  std::vector<float> inv(clean.depth.size(), 0.0f);
  for (size_t i = 0; i < inv.size(); ++i) inv[i] = clean.depth[i] > 0 ? 1.0f / clean.depth[i] : 0.0f;
  std::vector<std::uint8_t> edge(clean.depth.size(), 0);
  const float thr = static_cast<float>(o.edge_threshold);
  auto smooth = [&](size_t m, size_t c, size_t p) {
    const float zm = clean.depth[m], z = clean.depth[c], zp = clean.depth[p];
    if (std::abs(zm - z) <= thr && std::abs(zp - z) <= thr) return true;
    const float im = inv[m], i0 = inv[c], ip = inv[p];
    const float step = std::max(std::abs(im - i0), std::abs(ip - i0));
    return std::abs(im + ip - 2 * i0) <= 0.05f * step && (im - i0) * (i0 - ip) > 0;
  };
#pragma omp parallel for schedule(static)
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const size_t c = size_t(v) * W + u;
      const float z = clean.depth[c];
      if (!(z > 0)) continue;
      bool e = false;
      for (int axis = 0; axis < 2 && !e; ++axis) {
        const int du = axis == 0, dv = axis == 1;
        const bool has_m = clean.in_bounds(u - du, v - dv), has_p = clean.in_bounds(u + du, v + dv);
        const size_t m = has_m ? c - (du + size_t(dv) * W) : c, p = has_p ? c + (du + size_t(dv) * W) : c;
        if (!(clean.depth[m] > 0) || !(clean.depth[p] > 0)) e = true;
        else if (has_m && has_p) e = !smooth(m, c, p);
        else e = std::abs(clean.depth[m] - z) > thr || std::abs(clean.depth[p] - z) > thr;
      }
      edge[c] = e;
    }
  auto is_edge = [&](int u, int v) { return edge[size_t(v) * W + u] != 0; };

  // Lateral jitter = the source pixel offset round(N(0, s^2)) per axis, sampled from its exact
  // discrete distribution by table look-up (cheaper than a normal per pixel and axis).
  std::vector<double> jitter_cdf;
  int jitter_k = 0;
  if (o.lateral_sigma_px > 0) {
    jitter_k = static_cast<int>(std::ceil(5.0 * o.lateral_sigma_px));
    auto phi = [&](double x) { return 0.5 * std::erfc(-x / (o.lateral_sigma_px * std::sqrt(2.0))); };
    for (int q = -jitter_k; q <= jitter_k; ++q) jitter_cdf.push_back(phi(q + 0.5));
    jitter_cdf.back() = 1.0;
  }
  auto jitter = [&](double uniform) {
    if (jitter_cdf.empty()) return 0;
    const int q = int(std::lower_bound(jitter_cdf.begin(), jitter_cdf.end(), uniform) - jitter_cdf.begin());
    return q - jitter_k;
  };
  constexpr double k2pow32 = 1.0 / 4294967296.0;
  constexpr double k2pow53 = 1.0 / 9007199254740992.0;

#pragma omp parallel for schedule(static)
  for (int v = 0; v < H; ++v) {
    // Per-row stream: the same result for any thread count.
    SplitMix64 r{Rng::stream(seed, std::uint64_t(v)).next()};
    std::normal_distribution<double> gauss(0.0, 1.0);
    for (int u = 0; u < W; ++u) {
      // One 64-bit draw gives both jitter offsets (32 bits each) for every pixel.
      const std::uint64_t bits = r();
      const int su = u + jitter((double(bits & 0xFFFFFFFFu) + 0.5) * k2pow32);
      const int sv = v + jitter((double(bits >> 32) + 0.5) * k2pow32);
      float out = 0.0f;
      if (clean.in_bounds(su, sv)) {
        double z = clean.at(su, sv);
        if (z > 0) {
          bool keep = true;
          const Eigen::Vector3f& n = normals[size_t(sv) * W + su];
          if (n.squaredNorm() > 0) {
            const Eigen::Vector3d ray = backproject(k, su, sv, 1.0).normalized();
            if (std::abs(ray.dot(n.cast<double>())) < cos_max) keep = false;  // grazing incidence
          }
          const double p_edge = double(r() >> 11) * k2pow53, p_drop = double(r() >> 11) * k2pow53;
          if (keep && p_edge < o.edge_dropout && is_edge(su, sv)) keep = false;
          if (keep && p_drop < o.random_dropout) keep = false;
          if (keep) {
            z += axial_sigma(o, z) * gauss(r);
            if (z < o.min_range || z > o.max_range) keep = false;
          }
          if (keep) {
            if (o.quantization > 0) z = std::round(z / o.quantization) * o.quantization;
            out = static_cast<float>(z);
          }
        }
      }
      depth.at(u, v) = out;
    }
  }
}

}  // namespace voxgrasp
