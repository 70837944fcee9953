// Household-like shapes as revolved profiles, lofts of loops and, for the mug, a revolved body
// whose outer wall has two windows joined by a swept tube (the handle).
#include "data/geometry/household_shapes.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "data/geometry/mesh_builders.h"

namespace voxgrasp {

namespace {

constexpr double kPi = 3.14159265358979323846;
using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

// Profile step (metres) giving about 16 rings over the shape's larger dimension.
double profile_step(double a, double b) { return std::max(a, b) / 16.0; }

void check_segments(int segments, const char* who) {
  VG_CHECK(segments >= 8, who << ": segments " << segments << " must be >= 8");
}

// Rings from the loop `from` towards `to` (excluded) in `pieces` equal steps, `from` included.
void add_lerps(std::vector<Loop>& rings, const Loop& from, const Loop& to, int pieces) {
  for (int k = 0; k < pieces; ++k) rings.push_back(lerp_loop(from, to, double(k) / pieces));
}

Loop point_loop(const Vec3& p) { return Loop{p}; }

// Loops scaled towards the point c on their plane: fraction q of the way from c to the loop.
Loop shrink_loop(const Loop& l, const Vec3& c, double q) {
  Loop out(l.size());
  for (size_t i = 0; i < l.size(); ++i) out[i] = c + q * (l[i] - c);
  return out;
}

int pieces_for(double length, double step) { return std::max(1, int(std::ceil(length / step))); }

}  // namespace

TriangleMesh make_cup(const CupShape& s, int segments) {
  check_segments(segments, "make_cup");
  const double H = s.height, rb = s.bottom_radius, rt = s.top_radius, t = s.wall, b = s.bottom;
  VG_CHECK(H > 0 && rb > 0 && rt > 0 && t > 0 && b > 0 && b < H && t < std::min(rb, rt),
           "make_cup: height " << H << ", radii " << rb << ", " << rt << ", wall " << t << ", bottom " << b
                               << " need 0 < bottom < height and 0 < wall < both radii");
  auto outer = [&](double z) { return rb + (rt - rb) * z / H; };
  const std::vector<Vec2> corners = {{0, 0}, {rb, 0}, {rt, H}, {rt - t, H}, {outer(b) - t, b}, {0, b}};
  return make_revolved(refine_polyline(corners, profile_step(H, rt)), segments, "cup");
}

TriangleMesh make_mug(const MugShape& s, int segments) {
  check_segments(segments, "make_mug");
  const CupShape& c = s.cup;
  const double H = c.height, R = c.bottom_radius, t = c.wall, b = c.bottom;
  VG_CHECK(H > 0 && R > 0 && t > 0 && t < R && b > 0 && b < H,
           "make_mug: height " << H << ", radius " << R << ", wall " << t << ", bottom " << b
                               << " need 0 < wall < radius and 0 < bottom < height");
  VG_CHECK(s.handle_thickness > 0 && s.handle_width > 0 && s.handle_reach > 0 && s.handle_bottom < s.handle_top,
           "make_mug: handle thickness " << s.handle_thickness << ", width " << s.handle_width << ", reach "
                                         << s.handle_reach << " must be > 0 with bottom " << s.handle_bottom
                                         << " < top " << s.handle_top);
  const int S = segments;
  const double dphi = 2 * kPi / S;
  // Outer wall rows every dz; each handle end is a window of 2m rows by 2w segments.
  constexpr int m = 2;
  const int K = std::max(4 * m + 6, int(std::lround(H / (s.handle_thickness / (2 * m)))));
  const double dz = H / K;
  const int w = std::clamp(int(std::lround(0.5 * s.handle_width / (R * dphi))), 1, std::max(1, S / 8));
  int kt = std::clamp(int(std::lround(s.handle_top / dz)), 2 * m + 2, K - 1 - m);
  int kb = std::clamp(int(std::lround(s.handle_bottom / dz)), 1 + m, K - 1 - m);
  kb = std::min(kb, kt - 2 * m - 2);
  VG_CHECK(kb >= 1 + m, "make_mug: the handle's ends (" << s.handle_bottom << ", " << s.handle_top
                                                        << ") do not fit on the wall of height " << H);
  const double zt = kt * dz, zb = kb * dz, rho = 0.5 * (zt - zb), zm = 0.5 * (zt + zb);
  const double A = m * dz, B = R * std::sin(w * dphi);  // handle section half-axes (in plane, across)

  TriangleMesh mesh;
  mesh.name = "mug";
  const std::vector<double> angles = uniform_angles(S);
  // Body: bottom pole, bottom disk, outer wall rows 0..K, rim, inner wall, inner bottom, pole.
  std::vector<std::vector<int>> rings;
  rings.push_back({mesh.num_vertices()});
  mesh.vertices.emplace_back(0, 0, 0);
  const int disk = pieces_for(R, profile_step(H, R));
  for (int q = 1; q < disk; ++q) rings.push_back(add_loop(mesh, circle_loop(R * q / disk, 0, angles)));
  const size_t outer0 = rings.size();
  for (int k = 0; k <= K; ++k) rings.push_back(add_loop(mesh, circle_loop(R, k * dz, angles)));
  const int inner = pieces_for(H - b, profile_step(H, R));
  for (int k = 0; k <= inner; ++k) rings.push_back(add_loop(mesh, circle_loop(R - t, H - (H - b) * k / inner, angles)));
  const int idisk = pieces_for(R - t, profile_step(H, R));
  for (int q = idisk - 1; q >= 1; --q) rings.push_back(add_loop(mesh, circle_loop((R - t) * q / idisk, b, angles)));
  rings.push_back({mesh.num_vertices()});
  mesh.vertices.emplace_back(0, 0, b);
  auto in_window = [&](int row, int cell) {  // cell j spans angles j..j+1; windows straddle angle 0
    const bool rows = (row >= kt - m && row < kt + m) || (row >= kb - m && row < kb + m);
    return rows && (cell < w || cell >= S - w);
  };
  for (size_t i = 0; i + 1 < rings.size(); ++i) {
    if (rings[i].size() == 1) fan(mesh, rings[i][0], rings[i + 1]);
    else if (rings[i + 1].size() == 1) fan(mesh, rings[i + 1][0], rings[i]);
    else if (i >= outer0 && i < outer0 + K)
      join_loops(mesh, rings[i], rings[i + 1], [&](int j) { return in_window(int(i - outer0), j); });
    else join_loops(mesh, rings[i], rings[i + 1]);
  }
  // Window boundary as (row offset, segment offset) around the 2m x 2w rectangle.
  std::vector<Eigen::Vector2i> window;
  for (int dj = -w; dj < w; ++dj) window.emplace_back(-m, dj);
  for (int di = -m; di < m; ++di) window.emplace_back(di, w);
  for (int dj = w; dj > -w; --dj) window.emplace_back(m, dj);
  for (int di = m; di > -m; --di) window.emplace_back(di, -w);
  auto wall_vertex = [&](int row, int dj) { return rings[outer0 + row][(dj % S + S) % S]; };
  std::vector<int> top, bottom;
  for (const auto& o : window) {
    top.push_back(wall_vertex(kt + o.x(), o.y()));
    bottom.push_back(wall_vertex(kb - o.x(), o.y()));  // the frame's normal points down there
  }
  // Handle centreline: out from the wall at zt, a half circle of radius rho down, back at zb.
  // Section point = centre + a·N + b·y with N in the x-z plane (+z at the top, -z at the bottom).
  const double delta = std::max(0.5 * A, 0.002), reach = std::max(s.handle_reach, delta + 0.002 + rho);
  const double p = reach - rho;
  std::vector<std::pair<Vec3, Vec3>> path;  // (centre, N)
  for (int q = 0; q <= 2; ++q) path.emplace_back(Vec3(R + delta + (p - delta) * q / 2, 0, zt), Vec3(0, 0, 1));
  const int arc = std::max(8, S / 4);
  for (int k = 1; k < arc; ++k) {
    const double th = kPi * k / arc;
    path.emplace_back(Vec3(R + p + rho * std::sin(th), 0, zm + rho * std::cos(th)),
                      Vec3(std::sin(th), 0, std::cos(th)));
  }
  for (int q = 2; q >= 0; --q) path.emplace_back(Vec3(R + delta + (p - delta) * q / 2, 0, zb), Vec3(0, 0, -1));
  std::vector<int> prev = top;
  for (const auto& [centre, N] : path) {
    Loop l;
    for (const auto& o : window) {
      const double a = o.x() * dz, bb = R * std::sin(o.y() * dphi);
      const double alpha = std::atan2(bb / B, a / A);
      l.push_back(centre + A * std::cos(alpha) * N + B * std::sin(alpha) * Vec3::UnitY());
    }
    std::vector<int> cur = add_loop(mesh, l);
    join_loops(mesh, prev, cur);
    prev = cur;
  }
  join_loops(mesh, prev, bottom);
  remove_unused_vertices(mesh);  // the wall's vertices inside the windows
  orient_outward(mesh);
  return mesh;
}

TriangleMesh make_bottle(const BottleShape& s, int segments) {
  check_segments(segments, "make_bottle");
  const double R = s.body_radius, rn = s.neck_radius;
  VG_CHECK(R > 0 && s.body_height > 0 && s.shoulder_height > 0 && s.neck_height > 0 && rn > 0 && rn < R,
           "make_bottle: body " << R << " x " << s.body_height << ", shoulder " << s.shoulder_height << ", neck " << rn
                                << " x " << s.neck_height << " need positive sizes and neck < body radius");
  VG_CHECK(s.cap_height <= 0 || s.cap_radius > rn,
           "make_bottle: cap radius " << s.cap_radius << " must exceed the neck radius " << rn);
  const double z0 = s.body_height, z1 = z0 + s.shoulder_height, z2 = z1 + s.neck_height;
  const double step = profile_step(z2 + std::max(0.0, s.cap_height), R);
  std::vector<Vec2> pts = refine_polyline({{0, 0}, {R, 0}, {R, z0}}, step);
  if (s.rounded_shoulder) {
    for (int k = 1; k <= 8; ++k) {
      const double th = 0.5 * kPi * k / 8;  // quarter ellipse centred (rn, z0)
      pts.emplace_back(rn + (R - rn) * std::cos(th), z0 + s.shoulder_height * std::sin(th));
    }
  } else {
    pts.emplace_back(rn, z1);
  }
  std::vector<Vec2> top = {{rn, z1}, {rn, z2}};
  if (s.cap_height > 0) {
    top.emplace_back(s.cap_radius, z2);
    top.emplace_back(s.cap_radius, z2 + s.cap_height);
    top.emplace_back(0, z2 + s.cap_height);
  } else {
    top.emplace_back(0, z2);
  }
  top = refine_polyline(top, step);
  pts.insert(pts.end(), top.begin() + 1, top.end());
  return make_revolved(pts, segments, "bottle");
}

TriangleMesh make_bowl(const BowlShape& s, int segments) {
  check_segments(segments, "make_bowl");
  const double R = s.radius, h = s.height, t = s.wall, rf = s.foot_radius;
  VG_CHECK(R > 0 && h > 0 && t > 0 && t < 0.5 * h && rf > 0 && rf < R - 2 * t,
           "make_bowl: radius " << R << ", height " << h << ", wall " << t << ", foot " << rf
                                << " need 0 < wall < height / 2 and 0 < foot < radius - 2 wall");
  const double step = profile_step(h, R);
  std::vector<Vec2> pts = refine_polyline({{0, 0}, {rf, 0}}, step);
  std::vector<Vec2> inner;
  if (s.hemispherical) {
    const int n = std::max(8, pieces_for(0.5 * kPi * std::max(R - rf, h), step));
    for (int k = 1; k <= n; ++k) {
      const double th = 0.5 * kPi * k / n;
      pts.emplace_back(rf + (R - rf) * std::sin(th), h * (1 - std::cos(th)));
    }
    for (int k = n; k >= 0; --k) {
      const double th = 0.5 * kPi * k / n;
      inner.emplace_back(rf + (R - t - rf) * std::sin(th), t + (h - t) * (1 - std::cos(th)));
    }
  } else {
    // Inner wall: the outer line moved t along its normal into the bowl.
    const Vec2 d(R - rf, h), n_in = Vec2(-h, R - rf).normalized();
    auto inner_r = [&](double z) { return rf + t * n_in.x() + (z - t * n_in.y()) * d.x() / d.y(); };
    VG_CHECK(inner_r(t) > 0, "make_bowl: the frustum's wall " << t << " leaves no inner bottom");
    pts = refine_polyline({{0, 0}, {rf, 0}, {R, h}}, step);
    inner = refine_polyline({{inner_r(h), h}, {inner_r(t), t}}, step);
  }
  pts.insert(pts.end(), inner.begin(), inner.end());
  const std::vector<Vec2> floor = refine_polyline({inner.back(), {0, t}}, step);
  pts.insert(pts.end(), floor.begin() + 1, floor.end());
  return make_revolved(pts, segments, "bowl");
}

TriangleMesh make_banana(const BananaShape& s, int segments, int rings) {
  check_segments(segments, "make_banana");
  VG_CHECK(s.arc_radius > 0 && s.arc_angle > 0 && s.arc_angle < 1.5 * kPi && s.max_radius > 0 &&
               s.max_radius < 0.5 * s.arc_radius && rings >= 4,
           "make_banana: arc radius " << s.arc_radius << ", angle " << s.arc_angle << ", radius " << s.max_radius
                                      << ", rings " << rings
                                      << " need angle in (0, 1.5 pi), radius < arc radius / 2, rings >= 4");
  const std::vector<double> angles = uniform_angles(segments);
  std::vector<Loop> loops;
  const int n = 2 * rings;
  for (int k = 0; k <= n; ++k) {
    const double u = 0.5 * (1 - std::cos(kPi * k / n));  // denser near the tips
    const double psi = s.arc_angle * (u - 0.5);
    const Vec3 N(std::cos(psi), std::sin(psi), 0), c = s.arc_radius * N;
    if (k == 0 || k == n) {
      loops.push_back(point_loop(c));
      continue;
    }
    const double r = s.max_radius * std::pow(4 * u * (1 - u), 0.4);
    Loop l;
    for (double a : angles) l.push_back(c + r * (std::cos(a) * N + std::sin(a) * Vec3::UnitZ()));
    loops.push_back(l);
  }
  return make_loft(loops, "banana");
}

TriangleMesh make_hammer(const HammerShape& s, int segments) {
  check_segments(segments, "make_hammer");
  const Vec3 &hd = s.handle, &hh = s.head;
  VG_CHECK((hd.array() > 0).all() && (hh.array() > 0).all() && hh.x() > hd.x() && hh.y() > hd.y(),
           "make_hammer: handle (" << hd.transpose() << "), head (" << hh.transpose()
                                   << ") must be positive with the head wider than the handle in x and y");
  const std::vector<double> angles = add_rectangle_corners(
      add_rectangle_corners(uniform_angles(segments), 0.5 * hd.x(), 0.5 * hd.y()), 0.5 * hh.x(), 0.5 * hh.y());
  const double z1 = hd.z(), z2 = z1 + hh.z(), step = profile_step(z2, hh.x());
  const Loop handle0 = rectangle_loop(0.5 * hd.x(), 0.5 * hd.y(), 0, angles);
  const Loop handle1 = rectangle_loop(0.5 * hd.x(), 0.5 * hd.y(), z1, angles);
  const Loop head0 = rectangle_loop(0.5 * hh.x(), 0.5 * hh.y(), z1, angles);
  const Loop head1 = rectangle_loop(0.5 * hh.x(), 0.5 * hh.y(), z2, angles);
  std::vector<Loop> loops{point_loop(Vec3::Zero())};
  for (double q : {1.0 / 3, 2.0 / 3}) loops.push_back(shrink_loop(handle0, Vec3::Zero(), q));
  add_lerps(loops, handle0, handle1, pieces_for(z1, step));  // handle sides
  add_lerps(loops, handle1, head0, 3);                       // head's underside around the handle
  add_lerps(loops, head0, head1, pieces_for(hh.z(), step));  // head sides
  loops.push_back(head1);
  for (double q : {2.0 / 3, 1.0 / 3}) loops.push_back(shrink_loop(head1, Vec3(0, 0, z2), q));
  loops.push_back(point_loop(Vec3(0, 0, z2)));
  return make_loft(loops, "hammer");
}

TriangleMesh make_box_cylinder(const BoxCylinderShape& s, int segments) {
  check_segments(segments, "make_box_cylinder");
  const Vec3& bx = s.box;
  VG_CHECK((bx.array() > 0).all() && s.cylinder_radius > 0 && s.cylinder_height > 0 &&
               s.cylinder_radius < 0.5 * std::min(bx.x(), bx.y()),
           "make_box_cylinder: box (" << bx.transpose() << "), cylinder " << s.cylinder_radius << " x "
                                      << s.cylinder_height << " need the cylinder inside the box's top");
  const std::vector<double> angles = add_rectangle_corners(uniform_angles(segments), 0.5 * bx.x(), 0.5 * bx.y());
  const double z1 = bx.z(), z2 = z1 + s.cylinder_height, step = profile_step(z2, bx.x());
  const Loop box0 = rectangle_loop(0.5 * bx.x(), 0.5 * bx.y(), 0, angles);
  const Loop box1 = rectangle_loop(0.5 * bx.x(), 0.5 * bx.y(), z1, angles);
  const Loop cyl0 = circle_loop(s.cylinder_radius, z1, angles);
  const Loop cyl1 = circle_loop(s.cylinder_radius, z2, angles);
  std::vector<Loop> loops{point_loop(Vec3::Zero())};
  for (double q : {1.0 / 3, 2.0 / 3}) loops.push_back(shrink_loop(box0, Vec3::Zero(), q));
  add_lerps(loops, box0, box1, pieces_for(z1, step));                 // box sides
  add_lerps(loops, box1, cyl0, 3);                                    // box top around the cylinder
  add_lerps(loops, cyl0, cyl1, pieces_for(s.cylinder_height, step));  // cylinder side
  loops.push_back(cyl1);
  for (double q : {2.0 / 3, 1.0 / 3}) loops.push_back(shrink_loop(cyl1, Vec3(0, 0, z2), q));
  loops.push_back(point_loop(Vec3(0, 0, z2)));
  return make_loft(loops, "box_cylinder");
}

// ---- random shapes (sizes in metres before the final scaling to `largest`) --------------------

CupShape random_cup(Rng& rng, double L) {
  CupShape c;
  c.height = L;
  c.top_radius = L * rng.uniform(0.3, 0.5);
  c.bottom_radius = c.top_radius * rng.uniform(0.7, 1.0);
  c.wall = c.bottom_radius * rng.uniform(0.08, 0.15);
  c.bottom = L * rng.uniform(0.04, 0.1);
  return c;
}

MugShape random_mug(Rng& rng, double L) {
  MugShape m;
  m.cup.height = L;
  m.cup.bottom_radius = m.cup.top_radius = L * rng.uniform(0.3, 0.45);
  m.cup.wall = m.cup.bottom_radius * rng.uniform(0.08, 0.15);
  m.cup.bottom = L * rng.uniform(0.04, 0.08);
  m.handle_top = L * rng.uniform(0.7, 0.85);
  m.handle_bottom = L * rng.uniform(0.2, 0.35);
  m.handle_thickness = L * rng.uniform(0.06, 0.1);
  m.handle_width = m.cup.bottom_radius * rng.uniform(0.3, 0.5);
  m.handle_reach = 0.5 * (m.handle_top - m.handle_bottom) + L * rng.uniform(0.03, 0.12);
  return m;
}

BottleShape random_bottle(Rng& rng, double L) {
  BottleShape b;
  b.body_radius = L * rng.uniform(0.12, 0.2);
  b.body_height = L * rng.uniform(0.45, 0.6);
  b.shoulder_height = L * rng.uniform(0.1, 0.2);
  b.neck_radius = b.body_radius * rng.uniform(0.25, 0.45);
  b.rounded_shoulder = rng.bernoulli(0.6);
  const bool cap = rng.bernoulli(0.6);
  b.cap_radius = b.neck_radius * rng.uniform(1.1, 1.3);
  b.cap_height = cap ? L * rng.uniform(0.04, 0.07) : 0.0;
  b.neck_height = std::max(0.05 * L, L - b.body_height - b.shoulder_height - b.cap_height);
  return b;
}

BowlShape random_bowl(Rng& rng, double L) {
  BowlShape b;
  b.radius = 0.5 * L;
  b.height = b.radius * rng.uniform(0.4, 0.75);
  b.wall = b.radius * rng.uniform(0.05, 0.1);
  b.foot_radius = b.radius * rng.uniform(0.3, 0.5);
  b.hemispherical = rng.bernoulli(0.5);
  return b;
}

BananaShape random_banana(Rng& rng, double L) {
  BananaShape b;
  b.arc_angle = rng.uniform(1.0, 1.8);
  b.arc_radius = L / (2 * std::sin(0.5 * b.arc_angle));  // chord = L
  b.max_radius = L * rng.uniform(0.08, 0.12);
  return b;
}

Eigen::Vector3d random_plank(Rng& rng, double L) {
  const double width = std::min(rng.uniform(0.02, 0.06), 0.5 * L);
  const double thickness = std::min(rng.uniform(0.01, 0.03), width);
  return Eigen::Vector3d(L, width, thickness);
}

HammerShape random_hammer(Rng& rng, double L) {
  const double f = std::clamp(L / 0.2, 0.4, 1.0);  // thin parts shrink with small hammers
  HammerShape h;
  h.head.z() = f * rng.uniform(0.02, 0.035);
  h.handle = Eigen::Vector3d(f * rng.uniform(0.018, 0.03), f * rng.uniform(0.012, 0.025), L - h.head.z());
  h.head.x() = std::max(h.handle.x() + 0.01 * f, L * rng.uniform(0.35, 0.55));
  h.head.y() = std::max(h.handle.y() + 0.006 * f, f * rng.uniform(0.02, 0.035));
  return h;
}

BoxCylinderShape random_box_cylinder(Rng& rng, double L) {
  BoxCylinderShape b;
  b.box = Eigen::Vector3d(L * rng.uniform(0.5, 1.0), L * rng.uniform(0.5, 1.0), L * rng.uniform(0.3, 0.6));
  b.cylinder_radius = 0.5 * std::min(b.box.x(), b.box.y()) * rng.uniform(0.4, 0.85);
  b.cylinder_height = L * rng.uniform(0.2, 0.5);
  return b;
}

}  // namespace voxgrasp
