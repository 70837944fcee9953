// Bounding-volume hierarchy over mesh triangles and the hand-shape proximity queries on it.
#include "data/hand/hand_collision.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace voxgrasp {
namespace {

constexpr int kLeafSize = 4;
constexpr double kInf = std::numeric_limits<double>::infinity();

double box_sq_distance(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& p) {
  Eigen::Vector3d d = (box.min() - p).cwiseMax(p - box.max()).cwiseMax(0.0);
  return d.squaredNorm();
}

// Möller–Trumbore; returns t > eps of the hit or -1.
double ray_triangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  Eigen::Vector3d e1 = b - a, e2 = c - a;
  Eigen::Vector3d pv = d.cross(e2);
  double det = e1.dot(pv);
  if (std::abs(det) < 1e-18) return -1.0;
  double inv = 1.0 / det;
  Eigen::Vector3d tv = o - a;
  double u = tv.dot(pv) * inv;
  if (u < 0.0 || u > 1.0) return -1.0;
  Eigen::Vector3d qv = tv.cross(e1);
  double v = d.dot(qv) * inv;
  if (v < 0.0 || u + v > 1.0) return -1.0;
  double t = e2.dot(qv) * inv;
  return t > 1e-12 ? t : -1.0;
}

bool ray_hits_box(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& o, const Eigen::Vector3d& inv_d) {
  double t0 = 0.0, t1 = kInf;
  for (int k = 0; k < 3; ++k) {
    double a = (box.min()[k] - o[k]) * inv_d[k];
    double b = (box.max()[k] - o[k]) * inv_d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  return true;
}

// Separation of the triangle's projection on `axis` from the box's (box centred at the origin
// with half extents h): > 0 means separated by that much (in units of |axis|).
inline double axis_gap(const Eigen::Vector3d& axis, const Eigen::Vector3d& h, const Eigen::Vector3d& a,
                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  double p0 = axis.dot(a), p1 = axis.dot(b), p2 = axis.dot(c);
  double r = h.x() * std::abs(axis.x()) + h.y() * std::abs(axis.y()) + h.z() * std::abs(axis.z());
  double lo = std::min({p0, p1, p2}), hi = std::max({p0, p1, p2});
  return std::max(lo - r, -r - hi);
}

}  // namespace

Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c) {
  Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  Eigen::Vector3d bp = p - b;
  double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  Eigen::Vector3d cp = p - c;
  double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

namespace {

// Closest points c1 on segment p1q1 and c2 on p2q2; returns |c1 − c2|² (Ericson, Real-Time
// Collision Detection 5.1.9).
double segment_segment_closest(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                               const Eigen::Vector3d& q2, Eigen::Vector3d* c1, Eigen::Vector3d* c2) {
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kTiny = 1e-30;  // squared length of a segment that is a point
  double s = 0.0, t = 0.0;
  if (a <= kTiny && e <= kTiny) {
    // Both points.
  } else if (a <= kTiny) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kTiny) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;  // >= 0; 0 for parallel segments
      s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  *c1 = p1 + d1 * s;
  *c2 = p2 + d2 * t;
  return (*c1 - *c2).squaredNorm();
}

}  // namespace

double box_triangle_distance(const Eigen::Vector3d& h, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c, Eigen::Vector3d* on_tri, Eigen::Vector3d* on_box) {
  const Eigen::Vector3d tri[3] = {a, b, c};
  double best = kInf;
  auto keep = [&](double d2, const Eigen::Vector3d& t, const Eigen::Vector3d& q) {
    if (d2 < best) {
      best = d2;
      *on_tri = t;
      *on_box = q;
    }
  };
  // Triangle vertices against the solid box.
  for (const Eigen::Vector3d& v : tri) {
    const Eigen::Vector3d q = v.cwiseMax(-h).cwiseMin(h);
    keep((v - q).squaredNorm(), v, q);
  }
  // A corner or edge of the box can hold the closest point only if the triangle reaches into its
  // Voronoi region, which needs, per axis of the feature's sign s, a vertex with s·x >= h (the
  // slack keeps the boundary cases).
  constexpr double kSlack = 1e-9;  // m
  const Eigen::Vector3d lo = a.cwiseMin(b).cwiseMin(c), hi = a.cwiseMax(b).cwiseMax(c);
  bool reach_pos[3], reach_neg[3];
  for (int k = 0; k < 3; ++k) {
    reach_pos[k] = hi[k] >= h[k] - kSlack;
    reach_neg[k] = lo[k] <= -h[k] + kSlack;
  }
  // Box corners against the triangle.
  for (int corner = 0; corner < 8; ++corner) {
    bool reached = true;
    Eigen::Vector3d q;
    for (int k = 0; k < 3; ++k) {
      const bool pos = (corner >> k) & 1;
      reached = reached && (pos ? reach_pos[k] : reach_neg[k]);
      q[k] = pos ? h[k] : -h[k];
    }
    if (!reached) continue;
    const Eigen::Vector3d t = closest_point_on_triangle(q, a, b, c);
    keep((t - q).squaredNorm(), t, q);
  }
  // Box edges (4 along each axis) against triangle edges.
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    for (int side = 0; side < 4; ++side) {
      const bool pos_u = side & 1, pos_w = side & 2;
      if (!(pos_u ? reach_pos[u] : reach_neg[u]) || !(pos_w ? reach_pos[w] : reach_neg[w])) continue;
      Eigen::Vector3d lo_end;
      lo_end[axis] = -h[axis];
      lo_end[u] = pos_u ? h[u] : -h[u];
      lo_end[w] = pos_w ? h[w] : -h[w];
      Eigen::Vector3d hi_end = lo_end;
      hi_end[axis] = h[axis];
      for (int e = 0; e < 3; ++e) {
        Eigen::Vector3d t, q;
        const double d2 = segment_segment_closest(tri[e], tri[(e + 1) % 3], lo_end, hi_end, &t, &q);
        keep(d2, t, q);
      }
    }
  }
  return std::sqrt(best);
}

bool box_triangle_overlap(const Eigen::Vector3d& h, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const Eigen::Vector3d& c) {
  // Box face normals.
  for (int k = 0; k < 3; ++k) {
    double lo = std::min({a[k], b[k], c[k]}), hi = std::max({a[k], b[k], c[k]});
    if (lo > h[k] || hi < -h[k]) return false;
  }
  // Triangle normal.
  Eigen::Vector3d e0 = b - a, e1 = c - b, e2 = a - c;
  Eigen::Vector3d n = e0.cross(-e2);
  if (n.squaredNorm() > 0.0 && axis_gap(n, h, a, b, c) > 0.0) return false;
  // Edge cross products.
  const Eigen::Vector3d* edges[3] = {&e0, &e1, &e2};
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d ax = Eigen::Vector3d::Unit(k);
    for (int e = 0; e < 3; ++e) {
      Eigen::Vector3d axis = ax.cross(*edges[e]);
      if (axis.squaredNorm() < 1e-24) continue;
      if (axis_gap(axis, h, a, b, c) > 0.0) return false;
    }
  }
  return true;
}

CollisionMesh::CollisionMesh(const TriangleMesh& mesh) {
  VG_CHECK(mesh.num_triangles() > 0, "CollisionMesh: mesh '" << mesh.name << "' has no triangles");
  const int n = mesh.num_triangles();
  std::vector<Tri> tris;
  tris.reserve(n);
  for (int t = 0; t < n; ++t) {
    const Eigen::Vector3i& f = mesh.triangles[t];
    for (int k = 0; k < 3; ++k)
      VG_CHECK(f[k] >= 0 && f[k] < mesh.num_vertices(), "CollisionMesh: mesh '"
                                                            << mesh.name << "' triangle " << t << " has vertex index "
                                                            << f[k] << " outside [0, " << mesh.num_vertices() << ")");
    Tri tri;
    for (int k = 0; k < 3; ++k) tri.v[k] = mesh.vertices[f[k]];
    Eigen::Vector3d nn = (tri.v[1] - tri.v[0]).cross(tri.v[2] - tri.v[0]);
    double len = nn.norm();
    if (!(len > 0.0)) continue;  // degenerate: no surface, no normal
    tri.normal = nn / len;
    tris.push_back(tri);
  }
  VG_CHECK(!tris.empty(), "CollisionMesh: mesh '" << mesh.name << "' has only degenerate triangles");
  tris_ = std::move(tris);
  std::vector<Eigen::Vector3d> centroids(tris_.size());
  for (size_t t = 0; t < tris_.size(); ++t) centroids[t] = (tris_[t].v[0] + tris_[t].v[1] + tris_[t].v[2]) / 3.0;
  nodes_.reserve(2 * tris_.size() / kLeafSize + 2);
  build(0, static_cast<int>(tris_.size()), centroids);
}

int CollisionMesh::build(int start, int count, std::vector<Eigen::Vector3d>& centroids) {
  int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Eigen::AlignedBox3d box;
  Eigen::AlignedBox3d cbox;
  for (int t = start; t < start + count; ++t) {
    for (int k = 0; k < 3; ++k) box.extend(tris_[t].v[k]);
    cbox.extend(centroids[t]);
  }
  nodes_[index].box = box;
  if (count <= kLeafSize) {
    nodes_[index].start = start;
    nodes_[index].count = count;
    return index;
  }
  int axis;
  cbox.sizes().maxCoeff(&axis);
  int mid = start + count / 2;
  // Sort triangles and centroids together by centroid along the axis (partial: nth_element).
  std::vector<int> order(count);
  for (int i = 0; i < count; ++i) order[i] = start + i;
  std::nth_element(order.begin(), order.begin() + (mid - start), order.end(),
                   [&](int a, int b) { return centroids[a][axis] < centroids[b][axis]; });
  std::vector<Tri> tmp_t(count);
  std::vector<Eigen::Vector3d> tmp_c(count);
  for (int i = 0; i < count; ++i) {
    tmp_t[i] = tris_[order[i]];
    tmp_c[i] = centroids[order[i]];
  }
  for (int i = 0; i < count; ++i) {
    tris_[start + i] = tmp_t[i];
    centroids[start + i] = tmp_c[i];
  }
  int left = build(start, mid - start, centroids);
  int right = build(mid, start + count - mid, centroids);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

SurfacePoint CollisionMesh::closest_point(const Eigen::Vector3d& p, double max_distance) const {
  SurfacePoint best;
  double best_sq = max_distance * max_distance;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (box_sq_distance(node.box, p) > best_sq) continue;
    if (node.count > 0) {
      for (int t = node.start; t < node.start + node.count; ++t) {
        const Tri& tri = tris_[t];
        Eigen::Vector3d c = closest_point_on_triangle(p, tri.v[0], tri.v[1], tri.v[2]);
        double d2 = (c - p).squaredNorm();
        if (d2 <= best_sq) {
          best_sq = d2;
          best.found = true;
          best.point = c;
          best.normal = tri.normal;
          best.triangle = t;
        }
      }
    } else {
      // Visit the nearer child last (popped first).
      double dl = box_sq_distance(nodes_[node.left].box, p);
      double dr = box_sq_distance(nodes_[node.right].box, p);
      if (dl < dr) {
        stack[top++] = node.right;
        stack[top++] = node.left;
      } else {
        stack[top++] = node.left;
        stack[top++] = node.right;
      }
    }
  }
  if (best.found) {
    best.distance = std::sqrt(best_sq);
    best.on_shape = p;
  }
  return best;
}

SurfacePoint CollisionMesh::box_distance(const Eigen::Isometry3d& mesh_from_box, const Eigen::Vector3d& half,
                                         double max_distance) const {
  SurfacePoint best;
  const Eigen::Matrix3d R = mesh_from_box.linear();
  const Eigen::Vector3d c = mesh_from_box.translation();
  const Eigen::Matrix3d Rt = R.transpose();
  Eigen::Vector3d ext = R.cwiseAbs() * half;  // AABB half extents of the box in the mesh frame
  double best_d = max_distance;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    // Gap between the node box and the box's AABB (a lower bound on the distance).
    Eigen::Vector3d gap = (node.box.min() - (c + ext)).cwiseMax((c - ext) - node.box.max()).cwiseMax(0.0);
    if (gap.norm() > best_d) continue;
    if (node.count == 0) {
      stack[top++] = node.left;
      stack[top++] = node.right;
      continue;
    }
    for (int t = node.start; t < node.start + node.count; ++t) {
      const Tri& tri = tris_[t];
      Eigen::Vector3d a = Rt * (tri.v[0] - c), b = Rt * (tri.v[1] - c), d = Rt * (tri.v[2] - c);
      // Cheap lower bound along the box axes.
      double lb = 0.0;
      for (int k = 0; k < 3; ++k) {
        double lo = std::min({a[k], b[k], d[k]}), hi = std::max({a[k], b[k], d[k]});
        lb = std::max(lb, std::max(lo - half[k], -half[k] - hi));
      }
      if (lb > best_d) continue;
      Eigen::Vector3d on_tri, on_box;
      double dist;
      if (box_triangle_overlap(half, a, b, d)) {
        dist = 0.0;
        on_tri = closest_point_on_triangle(Eigen::Vector3d::Zero(), a, b, d);
        on_box = on_tri;
      } else {
        dist = box_triangle_distance(half, a, b, d, &on_tri, &on_box);
      }
      if (dist <= best_d) {
        best_d = dist;
        best.found = true;
        best.distance = dist;
        best.point = mesh_from_box * on_tri;
        best.on_shape = mesh_from_box * on_box;
        best.normal = tri.normal;
        best.triangle = t;
      }
    }
  }
  return best;
}

bool CollisionMesh::box_intersects_surface(const Eigen::Isometry3d& mesh_from_box, const Eigen::Vector3d& half) const {
  const Eigen::Matrix3d R = mesh_from_box.linear();
  const Eigen::Vector3d c = mesh_from_box.translation();
  const Eigen::Matrix3d Rt = R.transpose();
  Eigen::AlignedBox3d q(c - R.cwiseAbs() * half, c + R.cwiseAbs() * half);
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!node.box.intersects(q)) continue;
    if (node.count == 0) {
      stack[top++] = node.left;
      stack[top++] = node.right;
      continue;
    }
    for (int t = node.start; t < node.start + node.count; ++t) {
      const Tri& tri = tris_[t];
      if (box_triangle_overlap(half, Rt * (tri.v[0] - c), Rt * (tri.v[1] - c), Rt * (tri.v[2] - c))) return true;
    }
  }
  return false;
}

int CollisionMesh::ray_crossings(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
  Eigen::Vector3d inv_d = d.cwiseInverse();
  int hits = 0;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!ray_hits_box(node.box, o, inv_d)) continue;
    if (node.count == 0) {
      stack[top++] = node.left;
      stack[top++] = node.right;
      continue;
    }
    for (int t = node.start; t < node.start + node.count; ++t) {
      const Tri& tri = tris_[t];
      if (ray_triangle(o, d, tri.v[0], tri.v[1], tri.v[2]) > 0.0) ++hits;
    }
  }
  return hits;
}

bool CollisionMesh::contains(const Eigen::Vector3d& p) const {
  if (!bounds().contains(p)) return false;
  static const Eigen::Vector3d dirs[3] = {Eigen::Vector3d(0.5773, 0.5917, 0.5628).normalized(),
                                          Eigen::Vector3d(-0.6512, 0.2135, -0.7283).normalized(),
                                          Eigen::Vector3d(0.1375, -0.9121, 0.3862).normalized()};
  int inside = 0;
  for (const auto& d : dirs) inside += ray_crossings(p, d) % 2;
  return inside >= 2;
}

// ---- hand shapes ----

SurfacePoint shape_distance(const CollisionMesh& mesh, const HandShape& shape, const Eigen::Isometry3d& mesh_from_shape,
                            double max_distance) {
  if (shape.kind == HandShape::Kind::kSphere) {
    SurfacePoint sp = mesh.closest_point(mesh_from_shape.translation(), max_distance + shape.radius);
    if (!sp.found) return sp;
    Eigen::Vector3d dir = sp.point - mesh_from_shape.translation();
    double dn = dir.norm();
    sp.on_shape = dn > 1e-12 ? Eigen::Vector3d(mesh_from_shape.translation() + dir * (shape.radius / dn))
                             : mesh_from_shape.translation();
    sp.distance = std::max(0.0, sp.distance - shape.radius);
    return sp;
  }
  return mesh.box_distance(mesh_from_shape, shape.half_extents, max_distance);
}

bool shape_intersects_surface(const CollisionMesh& mesh, const HandShape& shape,
                              const Eigen::Isometry3d& mesh_from_shape) {
  if (shape.kind == HandShape::Kind::kSphere)
    return mesh.closest_point(mesh_from_shape.translation(), shape.radius).found;
  return mesh.box_intersects_surface(mesh_from_shape, shape.half_extents);
}

bool shape_penetrates(const CollisionMesh& mesh, const HandShape& shape, const Eigen::Isometry3d& mesh_from_shape,
                      double tolerance) {
  const Eigen::Vector3d centre = mesh_from_shape.translation();
  HandShape shrunk = shape;
  if (shape.kind == HandShape::Kind::kSphere) {
    shrunk.radius = shape.radius - tolerance;
    if (shrunk.radius > 0.0 && shape_intersects_surface(mesh, shrunk, mesh_from_shape)) return true;
  } else {
    shrunk.half_extents = (shape.half_extents.array() - tolerance).max(1e-6).matrix();
    if (shape_intersects_surface(mesh, shrunk, mesh_from_shape)) return true;
    // The whole mesh inside the box.
    Eigen::Vector3d v = mesh_from_shape.inverse() * mesh.any_vertex();
    if ((v.cwiseAbs().array() <= shrunk.half_extents.array()).all()) return true;
  }
  return mesh.contains(centre);
}

double shape_table_height(const HandShape& shape, const Eigen::Isometry3d& frame_from_shape, const TablePlane& table) {
  double h = table.height(frame_from_shape.translation());
  if (shape.kind == HandShape::Kind::kSphere) return h - shape.radius;
  Eigen::Vector3d n_local = frame_from_shape.linear().transpose() * table.normal;
  return h - n_local.cwiseAbs().dot(shape.half_extents);
}

HandCollision find_hand_collision(const HandModel& hand, const HandWorkspace& ws, const CollisionMesh& mesh,
                                  const TablePlane& table, double tolerance) {
  HandCollision result;
  const auto& shapes = hand.shapes();
  // Table first (cheap), then the object.
  for (size_t s = 0; s < shapes.size(); ++s) {
    if (shape_table_height(shapes[s], ws.shape_poses[s], table) < -tolerance) {
      result.link = shapes[s].link;
      result.with_table = true;
      return result;
    }
  }
  const Eigen::AlignedBox3d& bounds = mesh.bounds();
  for (size_t s = 0; s < shapes.size(); ++s) {
    const Eigen::Vector3d c = ws.shape_poses[s].translation();
    if (box_sq_distance(bounds, c) > shapes[s].bounding_radius * shapes[s].bounding_radius) continue;
    if (shape_penetrates(mesh, shapes[s], ws.shape_poses[s], tolerance)) {
      result.link = shapes[s].link;
      return result;
    }
  }
  return result;
}

}  // namespace voxgrasp
