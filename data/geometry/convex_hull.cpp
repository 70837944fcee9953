// Quickhull (Barber, Dobkin & Huhdanpaa 1996) on triangles with face adjacency: each face keeps
// the points more than the tolerance above it (its outside set); the point furthest above any
// face joins next, and the faces it sees are replaced by a cone from it to their horizon. A point
// whose visible region is not a disc (possible with near-coplanar faces) is dropped rather than
// allowed to break the mesh, so the result is always closed and consistently wound.
#include "data/geometry/convex_hull.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <queue>
#include <utility>

namespace voxgrasp {

namespace {

struct Face {
  int v[3] = {0, 0, 0};                              // point indices, counter-clockwise from outside
  int n[3] = {-1, -1, -1};                           // neighbour across edge v[i] -> v[(i + 1) % 3]
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // outward unit normal (zero if degenerate)
  double offset = 0.0;                               // normal · x on the plane
  std::vector<int> outside;                          // points more than the tolerance above
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // centroid
  int furthest = -1;                                 // the highest of them (see higher())
  double furthest_distance = 0.0;
  double furthest_spread = 0.0;  // its squared distance from the centre
  bool alive = true;
};

class QuickHull {
 public:
  QuickHull(const std::vector<Eigen::Vector3d>& points, double tolerance) : points_(points) {
    Eigen::AlignedBox3d box;
    for (const auto& p : points) box.extend(p);
    const Eigen::Vector3d center =
        points.empty() ? Eigen::Vector3d(Eigen::Vector3d::Zero()) : Eigen::Vector3d(box.center());
    p_.reserve(points.size());
    for (const auto& p : points) p_.push_back(p - center);  // centred: less cancellation
    double max_abs = 0.0;
    for (const auto& p : p_) max_abs = std::max(max_abs, p.cwiseAbs().sum());
    const double diag = points.empty() ? 0.0 : box.diagonal().norm();
    eps_ = tolerance >= 0 ? tolerance : 1e-9 * diag;
    eps_ = std::max(eps_, 3.0 * DBL_EPSILON * max_abs);  // no finer than the arithmetic
  }

  TriangleMesh run(int max_vertices) {
    TriangleMesh out;
    out.name = "convex_hull";
    if (!initial_simplex()) return out;
    while (!queue_.empty() && (max_vertices <= 0 || joined_ < max_vertices)) {
      const auto [d, f] = queue_.top();
      queue_.pop();
      const Face& face = faces_[f];
      if (!face.alive || face.outside.empty() || face.furthest_distance != d) continue;  // stale entry
      add_point(f);
    }
    std::vector<int> remap(p_.size(), -1);
    for (const Face& f : faces_) {
      if (!f.alive) continue;
      Eigen::Vector3i t;
      for (int k = 0; k < 3; ++k) {
        if (remap[f.v[k]] < 0) {
          remap[f.v[k]] = out.num_vertices();
          out.vertices.push_back(points_[f.v[k]]);
        }
        t[k] = remap[f.v[k]];
      }
      out.triangles.push_back(t);
    }
    return out;
  }

 private:
  struct Edge {
    int a, b, outside_face;  // a -> b as wound in a visible face; outside_face holds b -> a
  };
  // Highest distance first, then the lowest face index.
  struct Lower {
    bool operator()(const std::pair<double, int>& x, const std::pair<double, int>& y) const {
      return x.first < y.first || (x.first == y.first && x.second > y.second);
    }
  };

  double distance(const Face& f, int p) const { return f.normal.dot(p_[p]) - f.offset; }

  // Whether a candidate with score d (and tie-break t) beats the best so far: scores within the
  // tolerance tie, and ties go to the larger t, a squared distance from a centre. That keeps, say,
  // a point in the middle of a box face (as high as its corners) from becoming a hull vertex: a
  // strictly convex tie-break is largest only at vertices.
  bool higher(double d, double t, double best_d, double best_t) const {
    return d > best_d + eps_ || (d >= best_d - eps_ && t > best_t);
  }

  void offer(Face& face, int p, double d) {
    const double t = (p_[p] - face.centre).squaredNorm();
    if (face.furthest < 0 || higher(d, t, face.furthest_distance, face.furthest_spread))
      face.furthest = p, face.furthest_distance = d, face.furthest_spread = t;
  }

  int add_face(int a, int b, int c) {
    Face f;
    f.v[0] = a, f.v[1] = b, f.v[2] = c;
    // Cross the two edges at the corner opposite the longest edge: the best-conditioned pair.
    const Eigen::Vector3d &pa = p_[a], &pb = p_[b], &pc = p_[c];
    const double ab = (pb - pa).squaredNorm(), bc = (pc - pb).squaredNorm(), ca = (pa - pc).squaredNorm();
    Eigen::Vector3d n;
    if (ab >= bc && ab >= ca) {
      n = (pa - pc).cross(pb - pc);
    } else if (bc >= ca) {
      n = (pb - pa).cross(pc - pa);
    } else {
      n = (pc - pb).cross(pa - pb);
    }
    const double len = n.norm();
    f.centre = (pa + pb + pc) / 3.0;
    if (len > 0) {
      f.normal = n / len;
      f.offset = f.normal.dot(f.centre);
    }
    faces_.push_back(std::move(f));
    visit_.push_back(0);
    return static_cast<int>(faces_.size()) - 1;
  }

  // Puts each candidate in the outside set of the face in [first_face, end) it is highest above.
  void assign(const std::vector<int>& candidates, int first_face) {
    const int end = static_cast<int>(faces_.size());
    for (int p : candidates) {
      int best = -1;
      double best_d = eps_;
      for (int f = first_face; f < end; ++f) {
        const double d = distance(faces_[f], p);
        if (d > best_d) best = f, best_d = d;
      }
      if (best < 0) continue;  // inside the hull so far: never needed again
      faces_[best].outside.push_back(p);
      offer(faces_[best], p, best_d);
    }
    for (int f = first_face; f < end; ++f)
      if (!faces_[f].outside.empty()) queue_.push({faces_[f].furthest_distance, f});
  }

  bool initial_simplex() {
    const int n = static_cast<int>(p_.size());
    if (n < 4) return false;
    // argmax over the points of score(i) (ties within the tolerance to the larger spread(i)),
    // or -1 when no score exceeds `floor`.
    auto pick = [&](auto score, auto spread, double floor) {
      int best = -1;
      double best_d = floor, best_t = 0.0;
      for (int i = 0; i < n; ++i) {
        const double d = score(i);
        const double t = d >= best_d - eps_ ? spread(i) : 0.0;
        if (best < 0 ? d > floor : higher(d, t, best_d, best_t)) best = i, best_d = d, best_t = t;
      }
      return best;
    };
    auto from = [&](const Eigen::Vector3d& c) { return [&, c](int i) { return (p_[i] - c).squaredNorm(); }; };
    // The two furthest apart of the six axis extremes (ties to the point furthest from the centre).
    int ext[6];
    for (int d = 0; d < 3; ++d) {
      ext[2 * d] = pick([&](int i) { return -p_[i][d]; }, from(Eigen::Vector3d::Zero()), -1e300);
      ext[2 * d + 1] = pick([&](int i) { return p_[i][d]; }, from(Eigen::Vector3d::Zero()), -1e300);
    }
    int i0 = ext[0], i1 = ext[1];
    double best = -1.0;
    for (int a = 0; a < 6; ++a)
      for (int b = a + 1; b < 6; ++b) {
        const double d = (p_[ext[a]] - p_[ext[b]]).squaredNorm();
        if (d > best) best = d, i0 = ext[a], i1 = ext[b];
      }
    if (std::sqrt(best) <= eps_) return false;
    // The point furthest from their line, then the one furthest from the plane of the three.
    const Eigen::Vector3d dir = (p_[i1] - p_[i0]).normalized();
    int i2 = pick([&](int i) { return (p_[i] - p_[i0]).cross(dir).norm(); }, from((p_[i0] + p_[i1]) / 2), eps_);
    if (i2 < 0) return false;
    const Eigen::Vector3d normal = (p_[i1] - p_[i0]).cross(p_[i2] - p_[i0]).normalized();
    const int i3 =
        pick([&](int i) { return std::abs(normal.dot(p_[i] - p_[i0])); }, from((p_[i0] + p_[i1] + p_[i2]) / 3), eps_);
    if (i3 < 0) return false;
    const double side = normal.dot(p_[i3] - p_[i0]);
    if (side > 0) std::swap(i1, i2);  // i3 below face (i0, i1, i2)
    add_face(i0, i1, i2);
    add_face(i0, i3, i1);
    add_face(i1, i3, i2);
    add_face(i2, i3, i0);
    for (int f = 0; f < 4; ++f)
      for (int e = 0; e < 3; ++e)
        for (int g = 0; g < 4; ++g)
          for (int k = 0; k < 3; ++k)
            if (faces_[g].v[k] == faces_[f].v[(e + 1) % 3] && faces_[g].v[(k + 1) % 3] == faces_[f].v[e])
              faces_[f].n[e] = g;
    std::vector<int> rest;
    rest.reserve(n);
    for (int i = 0; i < n; ++i)
      if (i != i0 && i != i1 && i != i2 && i != i3) rest.push_back(i);
    joined_ = 4;
    assign(rest, 0);
    return true;
  }

  // Drops the furthest point of face f (it cannot join cleanly) and requeues the face.
  void drop_furthest(int f) {
    Face& face = faces_[f];
    face.outside.erase(std::find(face.outside.begin(), face.outside.end(), face.furthest));
    face.furthest = -1;
    for (int p : face.outside) offer(face, p, distance(face, p));
    if (!face.outside.empty()) queue_.push({face.furthest_distance, f});
  }

  void add_point(int f) {
    const int eye = faces_[f].furthest;
    ++stamp_;
    // Faces the eye sees (connected to f), and the horizon: edges from them to faces it does not.
    std::vector<int> visible = {f};
    visit_[f] = stamp_;
    std::vector<Edge> horizon;
    for (size_t i = 0; i < visible.size(); ++i) {
      const int g = visible[i];
      for (int e = 0; e < 3; ++e) {
        const int h = faces_[g].n[e];
        if (visit_[h] == stamp_) continue;
        if (visit_[h] != -stamp_ && distance(faces_[h], eye) > eps_) {
          visit_[h] = stamp_;
          visible.push_back(h);
        } else {
          visit_[h] = -stamp_;
          horizon.push_back({faces_[g].v[e], faces_[g].v[(e + 1) % 3], h});
        }
      }
    }
    // The horizon must be one simple loop; chain it by start vertex.
    const int m = static_cast<int>(horizon.size());
    std::vector<std::pair<int, int>> by_start(m);  // (start vertex, edge)
    for (int k = 0; k < m; ++k) by_start[k] = {horizon[k].a, k};
    std::sort(by_start.begin(), by_start.end());
    bool simple = m >= 3;
    for (int k = 1; k < m && simple; ++k) simple = by_start[k].first != by_start[k - 1].first;
    std::vector<int> loop;
    loop.reserve(m);
    for (int cur = 0; simple && static_cast<int>(loop.size()) < m;) {
      loop.push_back(cur);
      auto it = std::lower_bound(by_start.begin(), by_start.end(), std::make_pair(horizon[cur].b, -1));
      if (it == by_start.end() || it->first != horizon[cur].b) simple = false;
      else cur = it->second;
      if (cur == 0 && static_cast<int>(loop.size()) < m) simple = false;  // closed too early
    }
    if (simple) simple = horizon[loop.back()].b == horizon[0].a;
    if (!simple) {
      drop_furthest(f);
      return;
    }
    // Cone from the eye over the horizon: new face k = (a_k, b_k, eye).
    const int first = static_cast<int>(faces_.size());
    for (int k = 0; k < m; ++k) add_face(horizon[loop[k]].a, horizon[loop[k]].b, eye);
    for (int k = 0; k < m; ++k) {
      const Edge& e = horizon[loop[k]];
      Face& face = faces_[first + k];
      face.n[0] = e.outside_face;
      face.n[1] = first + (k + 1) % m;
      face.n[2] = first + (k + m - 1) % m;
      Face& out = faces_[e.outside_face];
      for (int j = 0; j < 3; ++j)
        if (out.v[j] == e.b && out.v[(j + 1) % 3] == e.a) out.n[j] = first + k;
    }
    std::vector<int> orphans;
    for (int g : visible) {
      Face& face = faces_[g];
      face.alive = false;
      for (int p : face.outside)
        if (p != eye) orphans.push_back(p);
      std::vector<int>().swap(face.outside);
    }
    ++joined_;
    assign(orphans, first);
  }

  const std::vector<Eigen::Vector3d>& points_;  // as given
  std::vector<Eigen::Vector3d> p_;              // centred on their box
  double eps_ = 0.0;
  std::vector<Face> faces_;
  std::vector<int> visit_;  // per face: stamp_ if seen visible this step, -stamp_ if not
  int stamp_ = 0;
  int joined_ = 0;  // points that joined the hull (some may have become interior since)
  std::priority_queue<std::pair<double, int>, std::vector<std::pair<double, int>>, Lower> queue_;
};

}  // namespace

TriangleMesh convex_hull(const std::vector<Eigen::Vector3d>& points, int max_vertices, double tolerance) {
  QuickHull hull(points, tolerance);
  return hull.run(max_vertices > 0 ? std::max(max_vertices, 4) : 0);
}

std::vector<Eigen::Vector2d> convex_hull_2d(std::vector<Eigen::Vector2d> pts) {
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (pts.size() < 3) return pts;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> h(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  return h;
}

}  // namespace voxgrasp
