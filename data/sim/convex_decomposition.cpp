// Convex decomposition: the hull for convex-enough meshes, HACD for concave ones (HACD's headers
// stay in this file), vertex clustering before HACD for big scans, and the on-disk cache.
#include "data/sim/convex_decomposition.h"

#include <HACD/hacdHACD.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <thread>
#include <unordered_map>

#include "core/error.h"
#include "core/sha256.h"
#include "data/geometry/convex_hull.h"

namespace voxgrasp {

namespace fs = std::filesystem;

bool DecompositionOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "decomposition options: " + m;
    return false;
  };
  if (!(convex_ratio > 0.0 && convex_ratio <= 1.0))
    return fail("convex_ratio " + std::to_string(convex_ratio) + " must be in (0, 1]");
  if (max_parts < 1) return fail("max_parts " + std::to_string(max_parts) + " must be >= 1");
  if (!(concavity > 0.0 && std::isfinite(concavity)))
    return fail("concavity " + std::to_string(concavity) + " must be > 0 metres");
  if (max_vertices_per_part < 4)
    return fail("max_vertices_per_part " + std::to_string(max_vertices_per_part) + " must be >= 4");
  if (max_triangles < 100) return fail("max_triangles " + std::to_string(max_triangles) + " must be >= 100");
  return true;
}

std::string ConvexDecomposition::str() const {
  std::ostringstream os;
  os << method << ": " << parts.size() << " part" << (parts.size() == 1 ? "" : "s") << ", mesh volume "
     << mesh_volume * 1e6 << " cm^3, hull volume " << hull_volume * 1e6 << " cm^3";
  if (from_cache) os << " (cached)";
  if (!warning.empty()) os << " — " << warning;
  return os.str();
}

namespace {

// Parts below this fraction of the mesh's hull volume are dropped.
constexpr double kNegligiblePart = 1e-4;
// HACD's compacity weight (its demo's value): prefers round clusters among equal concavities.
constexpr double kHacdCompacity = 0.1;

std::string name_of(const TriangleMesh& mesh) { return mesh.name.empty() ? std::string("(unnamed)") : mesh.name; }

// Drops vertices no triangle uses, keeping the others in order; old_to_new[i] is the new index of
// vertex i or -1.
void remove_unused_vertices(TriangleMesh& m, std::vector<int>* old_to_new = nullptr) {
  std::vector<int> remap(m.vertices.size(), 0);
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) remap[t[k]] = 1;
  std::vector<Eigen::Vector3d> kept;
  for (size_t i = 0; i < remap.size(); ++i) {
    if (!remap[i]) {
      remap[i] = -1;
      continue;
    }
    remap[i] = static_cast<int>(kept.size());
    kept.push_back(m.vertices[i]);
  }
  for (auto& t : m.triangles) t = Eigen::Vector3i(remap[t[0]], remap[t[1]], remap[t[2]]);
  m.vertices.swap(kept);
  if (old_to_new) old_to_new->swap(remap);
}

// A triangle's vertex indices, sorted: the same key for both windings.
struct TriKey {
  int a, b, c;
  bool operator==(const TriKey& o) const { return a == o.a && b == o.b && c == o.c; }
};
struct TriKeyHash {
  size_t operator()(const TriKey& k) const {
    return std::hash<std::uint64_t>()((std::uint64_t(std::uint32_t(k.a)) * 0x9E3779B97F4A7C15ULL) ^
                                      (std::uint64_t(std::uint32_t(k.b)) << 21) ^ std::uint64_t(std::uint32_t(k.c)));
  }
};

// Vertex clustering on a grid of `cell` metres (origin at the box minimum): each occupied cell
// becomes one vertex at the mean of its vertices; triangles that collapse are dropped, and so are
// both of a pair of opposite triangles (two walls that met). cell_of[i] = new vertex of vertex i,
// or -1 if its cell lost all triangles.
TriangleMesh cluster_vertices(const TriangleMesh& m, double cell, std::vector<int>* cell_of) {
  struct Key {
    std::int64_t x, y, z;
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  struct Hash {
    size_t operator()(const Key& k) const { return size_t(k.x * 73856093LL ^ k.y * 19349663LL ^ k.z * 83492791LL); }
  };
  const Eigen::Vector3d origin = m.bounds().min();
  std::unordered_map<Key, int, Hash> index;
  std::vector<int> of(m.vertices.size());
  std::vector<Eigen::Vector3d> sum;
  std::vector<int> count;
  for (size_t i = 0; i < m.vertices.size(); ++i) {
    const Eigen::Vector3d q = (m.vertices[i] - origin) / cell;
    const Key key{std::int64_t(std::floor(q.x())), std::int64_t(std::floor(q.y())), std::int64_t(std::floor(q.z()))};
    auto [it, inserted] = index.emplace(key, static_cast<int>(sum.size()));
    if (inserted) sum.push_back(Eigen::Vector3d::Zero()), count.push_back(0);
    sum[it->second] += m.vertices[i];
    ++count[it->second];
    of[i] = it->second;
  }
  TriangleMesh out;
  out.name = m.name;
  for (size_t c = 0; c < sum.size(); ++c) out.vertices.push_back(sum[c] / count[c]);
  // Winding +1/-1 of each distinct vertex triple, in first-seen order.
  std::unordered_map<TriKey, int, TriKeyHash> seen;   // -> index into `tris`
  std::vector<std::pair<Eigen::Vector3i, int>> tris;  // (triangle, windings seen: bit 1 = +, bit 2 = -)
  for (const auto& t : m.triangles) {
    const int a = of[t[0]], b = of[t[1]], c = of[t[2]];
    if (a == b || b == c || a == c) continue;
    // Rotate the smallest index first; the winding is then whether the other two ascend.
    int r[3] = {a, b, c};
    const int s = static_cast<int>(std::min_element(r, r + 3) - r);
    const int x = r[(s + 1) % 3], y = r[(s + 2) % 3];
    const TriKey key{r[s], std::min(x, y), std::max(x, y)};
    const int bit = x < y ? 1 : 2;
    auto [it, inserted] = seen.emplace(key, static_cast<int>(tris.size()));
    if (inserted) tris.push_back({Eigen::Vector3i(a, b, c), 0});
    tris[it->second].second |= bit;
  }
  for (const auto& [t, windings] : tris)
    if (windings != 3) out.triangles.push_back(t);
  std::vector<int> compact;
  remove_unused_vertices(out, &compact);
  if (cell_of) {
    cell_of->resize(m.vertices.size());
    for (size_t i = 0; i < of.size(); ++i) (*cell_of)[i] = compact[of[i]];
  }
  return out;
}

// The mesh simplified to at most max_triangles by vertex clustering, the cell grown until it fits.
TriangleMesh simplify_mesh(const TriangleMesh& m, int max_triangles, std::vector<int>* cell_of) {
  double area = 0.0;
  for (int t = 0; t < m.num_triangles(); ++t) {
    const Eigen::Vector3i& tri = m.triangles[t];
    area += 0.5 * (m.vertices[tri[1]] - m.vertices[tri[0]]).cross(m.vertices[tri[2]] - m.vertices[tri[0]]).norm();
  }
  // A grid of cell h leaves about 2 A / h² triangles on a surface of area A.
  double cell = std::sqrt(2.0 * area / max_triangles);
  TriangleMesh out;
  for (int attempt = 0; attempt < 60; ++attempt, cell *= 1.15) {
    out = cluster_vertices(m, cell, cell_of);
    if (out.num_triangles() <= max_triangles) break;
  }
  return out;
}

struct HullPart {
  ConvexPart part;
  double volume = 0.0;
};

// Hull of the points as a part (empty vertices when they span no volume).
HullPart hull_part(const std::vector<Eigen::Vector3d>& points, int max_vertices) {
  HullPart p;
  const TriangleMesh hull = convex_hull(points, max_vertices);
  if (hull.triangles.empty()) return p;
  p.part.vertices = hull.vertices;
  p.volume = mesh_volume(hull);
  return p;
}

double hull_volume_of(const std::vector<Eigen::Vector3d>& points) {
  const TriangleMesh hull = convex_hull(points);
  return hull.triangles.empty() ? 0.0 : mesh_volume(hull);
}

std::vector<Eigen::Vector3d> positions(const TriangleMesh& m, const std::vector<int>& ids) {
  std::vector<Eigen::Vector3d> p;
  p.reserve(ids.size());
  for (int i : ids) p.push_back(m.vertices[i]);
  return p;
}

std::vector<int> sorted_union(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> u;
  u.reserve(a.size() + b.size());
  std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(u));
  return u;
}

// HACD on the working mesh: the vertex sets (sorted working indices) of its clusters. Throws
// voxgrasp::Error with HACD's failure.
std::vector<std::vector<int>> hacd_clusters(const TriangleMesh& w, const DecompositionOptions& options) {
  std::vector<HACD::Vec3<HACD::Real>> points(w.vertices.size());
  for (size_t i = 0; i < w.vertices.size(); ++i)
    points[i] = HACD::Vec3<HACD::Real>(w.vertices[i].x(), w.vertices[i].y(), w.vertices[i].z());
  std::vector<HACD::Vec3<long>> triangles(w.triangles.size());
  for (size_t t = 0; t < w.triangles.size(); ++t)
    triangles[t] = HACD::Vec3<long>(w.triangles[t][0], w.triangles[t][1], w.triangles[t][2]);
  // HACD writes the global gCancelRequest = false in Compute() and only reads it after: a benign
  // race between threads, all storing the same value. Everything else is per instance.
  HACD::HACD hacd;
  hacd.SetPoints(points.data());
  hacd.SetNPoints(points.size());
  hacd.SetTriangles(triangles.data());
  hacd.SetNTriangles(triangles.size());
  hacd.SetNClusters(1);  // the concavity decides; max_parts is enforced after
  // HACD rescales the points to a bounding-box diagonal of 2 × its scale factor.
  const double diag = w.bounds().diagonal().norm();
  hacd.SetConcavity(options.concavity * 2.0 * hacd.GetScaleFactor() / diag);
  hacd.SetCompacityWeight(kHacdCompacity);
  hacd.SetVolumeWeight(0.0);
  hacd.SetNVerticesPerCH(static_cast<size_t>(options.max_vertices_per_part));
  // Rays inward from each face add the opposite surface's points to its cluster's concavity:
  // without them the outside of a thin-walled cup merges into one solid hull over its cavity.
  hacd.SetAddExtraDistPoints(true);
  hacd.SetAddFacesPoints(true);
  hacd.SetAddNeighboursDistPoints(false);
  VG_CHECK(hacd.Compute(false, false), "HACD::Compute returned false");
  const size_t n = hacd.GetNClusters();
  const long* partition = hacd.GetPartition();
  VG_CHECK(n >= 1 && partition, "HACD gave no clusters");
  std::vector<std::vector<int>> clusters(n);
  for (size_t t = 0; t < w.triangles.size(); ++t) {
    const long c = partition[t];
    VG_CHECK(c >= 0 && static_cast<size_t>(c) < n, "HACD put triangle " << t << " in cluster " << c << " of " << n);
    for (int k = 0; k < 3; ++k) clusters[c].push_back(w.triangles[t][k]);
  }
  for (auto& c : clusters) {
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
  }
  return clusters;
}

// Merges clusters (sorted vertex sets) until at most max_parts remain: each time the pair whose
// joint hull adds the least volume over their own hulls, among pairs sharing a vertex (any pair
// when none do). Ties go to the lowest indices.
void merge_clusters(const TriangleMesh& w, std::vector<std::vector<int>>& clusters, int max_parts) {
  const int n = static_cast<int>(clusters.size());
  if (n <= max_parts) return;
  std::vector<double> volume(n);
  for (int i = 0; i < n; ++i) volume[i] = hull_volume_of(positions(w, clusters[i]));
  std::vector<std::set<int>> neighbours(n);
  {
    std::vector<std::vector<int>> of_vertex(w.vertices.size());
    for (int i = 0; i < n; ++i)
      for (int v : clusters[i]) of_vertex[v].push_back(i);
    for (const auto& cs : of_vertex)
      for (int a : cs)
        for (int b : cs)
          if (a != b) neighbours[a].insert(b);
  }
  std::vector<bool> alive(n, true);
  std::map<std::pair<int, int>, double> cost;  // (i < j) -> added volume
  auto pair_cost = [&](int i, int j) {
    return hull_volume_of(positions(w, sorted_union(clusters[i], clusters[j]))) - volume[i] - volume[j];
  };
  for (int i = 0; i < n; ++i)
    for (int j : neighbours[i])
      if (i < j) cost[{i, j}] = pair_cost(i, j);
  for (int remaining = n; remaining > max_parts; --remaining) {
    if (cost.empty())  // no alive pair touches: consider all
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
          if (alive[i] && alive[j]) cost[{i, j}] = pair_cost(i, j);
    auto best = cost.begin();
    for (auto it = cost.begin(); it != cost.end(); ++it)
      if (it->second < best->second) best = it;
    const auto [i, j] = best->first;
    clusters[i] = sorted_union(clusters[i], clusters[j]);
    std::vector<int>().swap(clusters[j]);
    alive[j] = false;
    volume[i] = hull_volume_of(positions(w, clusters[i]));
    for (auto it = cost.begin(); it != cost.end();)
      it = (it->first.first == i || it->first.second == i || it->first.first == j || it->first.second == j)
               ? cost.erase(it)
               : std::next(it);
    for (int k : neighbours[j])
      if (k != i) neighbours[i].insert(k), neighbours[k].erase(j), neighbours[k].insert(i);
    neighbours[i].erase(j);
    neighbours[j].clear();
    for (int k : neighbours[i]) cost[{std::min(i, k), std::max(i, k)}] = pair_cost(i, k);
  }
  std::vector<std::vector<int>> kept;
  for (int i = 0; i < n; ++i)
    if (alive[i]) kept.push_back(std::move(clusters[i]));
  clusters.swap(kept);
}

// The HACD branch: parts, or an Error saying why none came out.
std::vector<ConvexPart> hacd_parts(const TriangleMesh& mesh, const DecompositionOptions& options, double hull_volume) {
  // Working mesh: welded, no degenerate triangles, outward (HACD's concavity follows the normals).
  TriangleMesh w = mesh;
  weld_vertices(w, 0.0);
  remove_degenerate_triangles(w);
  if (mesh_volume(w) < 0)
    for (auto& t : w.triangles) std::swap(t[1], t[2]);
  remove_unused_vertices(w);
  // Big scans: cluster first; each working vertex then stands for the original vertices it took.
  TriangleMesh welded;                      // the full-resolution mesh when w is simplified
  std::vector<std::vector<int>> originals;  // [working vertex] -> its vertices in `welded`
  if (w.num_triangles() > options.max_triangles) {
    std::vector<int> cell_of;
    welded = std::move(w);
    w = simplify_mesh(welded, options.max_triangles, &cell_of);
    VG_CHECK(w.num_triangles() >= 4, "simplifying " << welded.num_triangles() << " triangles to at most "
                                                    << options.max_triangles << " left " << w.num_triangles());
    originals.resize(w.vertices.size());
    for (size_t i = 0; i < cell_of.size(); ++i)
      if (cell_of[i] >= 0) originals[cell_of[i]].push_back(static_cast<int>(i));
  }
  std::vector<std::vector<int>> clusters = hacd_clusters(w, options);
  merge_clusters(w, clusters, options.max_parts);
  std::vector<ConvexPart> parts;
  for (const auto& c : clusters) {
    std::vector<Eigen::Vector3d> points = positions(w, c);
    if (!originals.empty())
      for (int v : c)
        for (int o : originals[v]) points.push_back(welded.vertices[o]);
    HullPart p = hull_part(points, options.max_vertices_per_part);
    if (p.part.vertices.empty() || p.volume < kNegligiblePart * hull_volume) continue;
    parts.push_back(std::move(p.part));
  }
  VG_CHECK(!parts.empty(), "HACD's " << clusters.size() << " clusters all have negligible volume");
  return parts;
}

}  // namespace

ConvexDecomposition decompose_convex(const TriangleMesh& mesh, const DecompositionOptions& options) {
  std::string why;
  VG_CHECK(options.IsValid(&why), why);
  const std::string name = name_of(mesh);
  const int nv = mesh.num_vertices();
  for (const auto& t : mesh.triangles)
    VG_CHECK(t.minCoeff() >= 0 && t.maxCoeff() < nv, "decompose_convex: mesh '" << name << "' has triangle ("
                                                                                << t.transpose() << ") with only " << nv
                                                                                << " vertices");
  const Eigen::Vector3d extent = mesh.bounds().sizes();
  ConvexDecomposition d;
  VG_CHECK(nv >= 4 && !mesh.triangles.empty(),
           "mesh '" << name << "' has no volume (" << nv << " vertices, " << mesh.num_triangles() << " triangles)");
  d.hull_volume = hull_volume_of(mesh.vertices);
  VG_CHECK(d.hull_volume > 1e-9 * std::pow(extent.norm(), 3),
           "mesh '" << name << "' has no volume (its " << nv << " vertices lie on one plane or line: hull volume "
                    << d.hull_volume << " m^3, extent " << extent.x() << " x " << extent.y() << " x " << extent.z()
                    << " m)");
  const MeshReport report = inspect_mesh(mesh);
  d.mesh_volume = std::abs(report.volume);
  auto use_hull = [&](const std::string& method, const std::string& warning) {
    d.method = method;
    d.warning = warning;
    d.parts = {hull_part(mesh.vertices, options.max_vertices_per_part).part};
    return d;
  };
  if (report.boundary_edges > 0) {
    std::ostringstream w;
    w << "mesh '" << name << "' is not watertight (" << report.boundary_edges << " boundary edges, "
      << report.nonmanifold_edges << " non-manifold edges): using its convex hull";
    return use_hull("hull_fallback", w.str());
  }
  if (d.mesh_volume >= options.convex_ratio * d.hull_volume) return use_hull("hull", "");
  try {
    d.parts = hacd_parts(mesh, options, d.hull_volume);
    d.method = "hacd";
    return d;
  } catch (const std::exception& e) {
    return use_hull("hull_fallback", "mesh '" + name + "': HACD failed (" + e.what() + "): using its convex hull");
  }
}

// ---- the cache ----

namespace {

constexpr int kCacheVersion = 1;
constexpr const char* kCacheMagic = "voxgrasp_convex_decomposition";

std::string options_text(const DecompositionOptions& o) {
  std::ostringstream os;
  os.precision(17);
  os << "convex_ratio=" << o.convex_ratio << " max_parts=" << o.max_parts << " concavity=" << o.concavity
     << " max_vertices_per_part=" << o.max_vertices_per_part << " max_triangles=" << o.max_triangles;
  return os.str();
}

// Text: a header, one line per part ("V x y z x y z ..."), and a last line with the SHA-256 of
// everything before it, so a truncated or damaged file never parses.
std::string serialize(const ConvexDecomposition& d, const std::string& options) {
  std::ostringstream os;
  os.precision(17);
  std::string warning = d.warning;
  std::replace(warning.begin(), warning.end(), '\n', ' ');
  os << kCacheMagic << ' ' << kCacheVersion << '\n' << "options " << options << '\n';
  os << "method " << d.method << '\n' << "warning " << warning << '\n';
  os << "volumes " << d.mesh_volume << ' ' << d.hull_volume << '\n' << "parts " << d.parts.size() << '\n';
  for (const auto& p : d.parts) {
    os << p.vertices.size();
    for (const auto& v : p.vertices) os << ' ' << v.x() << ' ' << v.y() << ' ' << v.z();
    os << '\n';
  }
  std::string body = os.str();
  return body + "sha256 " + sha256_hex(body) + "\n";
}

bool deserialize(const std::string& text, const std::string& options, ConvexDecomposition* d) {
  // The checksum line: the last one, over everything before it.
  if (text.size() < 8 || text.back() != '\n') return false;
  const size_t last = text.rfind('\n', text.size() - 2);
  if (last == std::string::npos) return false;
  const std::string body = text.substr(0, last + 1);
  if (text.compare(last + 1, std::string::npos, "sha256 " + sha256_hex(body) + "\n") != 0) return false;
  std::istringstream is(body);
  std::string line, word;
  auto field = [&](const std::string& key, std::string* value) {
    if (!std::getline(is, line) || line.compare(0, key.size() + 1, key + " ") != 0) return false;
    *value = line.substr(key.size() + 1);
    return true;
  };
  std::string magic, opts, method, warning, volumes, parts;
  std::ostringstream expected_magic;
  expected_magic << kCacheVersion;
  if (!field(kCacheMagic, &magic) || magic != expected_magic.str()) return false;
  if (!field("options", &opts) || opts != options) return false;
  if (!field("method", &method) || !field("warning", &warning) || !field("volumes", &volumes) ||
      !field("parts", &parts))
    return false;
  ConvexDecomposition out;
  out.method = method;
  out.warning = warning;
  std::istringstream vs(volumes);
  if (!(vs >> out.mesh_volume >> out.hull_volume)) return false;
  long n = -1;
  std::istringstream ps(parts);
  if (!(ps >> n) || n < 0 || n > 100000) return false;
  for (long i = 0; i < n; ++i) {
    if (!std::getline(is, line)) return false;
    std::istringstream ls(line);
    long nv = -1;
    if (!(ls >> nv) || nv < 0 || nv > 1000000) return false;
    ConvexPart p;
    p.vertices.resize(nv);
    for (auto& v : p.vertices)
      if (!(ls >> v.x() >> v.y() >> v.z())) return false;
    if (ls >> word) return false;  // trailing junk
    out.parts.push_back(std::move(p));
  }
  if (std::getline(is, line)) return false;
  *d = std::move(out);
  return true;
}

std::string temp_suffix() {
  static std::atomic<std::uint64_t> counter{0};
  std::ostringstream os;
  os << ".tmp." << ::getpid() << '.' << std::hash<std::thread::id>()(std::this_thread::get_id()) << '.'
     << counter.fetch_add(1);
  return os.str();
}

}  // namespace

std::string decomposition_cache_path(const std::string& key, const DecompositionOptions& options,
                                     const std::string& cache_dir) {
  std::ostringstream id;
  id << kCacheMagic << ' ' << kCacheVersion << '\n' << options_text(options) << '\n' << key;
  return (fs::path(cache_dir) / ("convex_" + sha256_hex(id.str()) + ".txt")).string();
}

ConvexDecomposition decompose_convex_cached(const TriangleMesh& mesh, const std::string& key,
                                            const DecompositionOptions& options, const std::string& cache_dir) {
  std::string why;
  VG_CHECK(options.IsValid(&why), why);
  VG_CHECK(!cache_dir.empty(), "decompose_convex_cached: no cache folder given for mesh '" << name_of(mesh) << "'");
  const std::string path = decomposition_cache_path(key, options, cache_dir);
  const std::string opts = options_text(options);
  {
    std::ifstream is(path, std::ios::binary);
    if (is) {
      std::ostringstream buf;
      buf << is.rdbuf();
      ConvexDecomposition cached;
      if (deserialize(buf.str(), opts, &cached)) {
        cached.from_cache = true;
        return cached;
      }
    }
  }
  ConvexDecomposition d = decompose_convex(mesh, options);
  std::error_code ec;
  fs::create_directories(cache_dir, ec);
  VG_CHECK(!ec && fs::is_directory(cache_dir),
           "decompose_convex_cached: cannot create cache folder '" << cache_dir << "': " << ec.message());
  const std::string tmp = path + temp_suffix();
  {
    std::ofstream os(tmp, std::ios::binary | std::ios::trunc);
    VG_CHECK(os.good(), "decompose_convex_cached: cannot write '" << tmp << "'");
    os << serialize(d, opts);
    os.close();
    if (!os) {
      fs::remove(tmp, ec);
      VG_FAIL("decompose_convex_cached: error while writing '" << tmp << "'");
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    VG_FAIL("decompose_convex_cached: cannot rename '" << tmp << "' to '" << path << "': " << ec.message());
  }
  return d;
}

}  // namespace voxgrasp
