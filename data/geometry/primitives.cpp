// Watertight primitive meshes built on index lattices (shared vertices, outward winding).
#include "data/geometry/primitives.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <map>
#include <random>
#include <sstream>
#include <tuple>

#include "core/enum_names.h"
#include "core/error.h"
#include "data/geometry/household_shapes.h"
#include "data/geometry/mesh_builders.h"

namespace voxgrasp {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Surface of revolution topology: north pole, (rings - 1) rings of `segments` vertices, south
// pole. f(theta, phi) with theta in [0, pi] from the north pole, phi in [0, 2 pi) counter-clockwise
// about z. Winding is outward for a surface enclosing the origin.
template <typename F>
TriangleMesh lat_long_mesh(int segments, int rings, F f, const std::string& name) {
  VG_CHECK(segments >= 3 && rings >= 2,
           name << ": tessellation segments " << segments << ", rings " << rings << " too small (need >= 3, >= 2)");
  TriangleMesh m;
  m.name = name;
  m.vertices.push_back(f(0.0, 0.0));
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) m.vertices.push_back(f(kPi * i / rings, 2 * kPi * j / segments));
  m.vertices.push_back(f(kPi, 0.0));
  const int north = 0, south = static_cast<int>(m.vertices.size()) - 1;
  auto ring = [&](int i, int j) { return 1 + (i - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) m.triangles.emplace_back(north, ring(1, j), ring(1, j + 1));
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const int a = ring(i, j), b = ring(i, j + 1), c = ring(i + 1, j), d = ring(i + 1, j + 1);
      m.triangles.emplace_back(a, c, b);
      m.triangles.emplace_back(b, c, d);
    }
  for (int j = 0; j < segments; ++j) m.triangles.emplace_back(ring(rings - 1, j), south, ring(rings - 1, j + 1));
  return m;
}

double signed_pow(double x, double e) { return (x < 0 ? -1.0 : 1.0) * std::pow(std::abs(x), e); }

constexpr EnumName<PrimitiveKind> kPrimitiveKindNames[] = {{PrimitiveKind::kBox, "box"},
                                                           {PrimitiveKind::kCylinder, "cylinder"},
                                                           {PrimitiveKind::kSphere, "sphere"},
                                                           {PrimitiveKind::kEllipsoid, "ellipsoid"},
                                                           {PrimitiveKind::kSuperquadric, "superquadric"},
                                                           {PrimitiveKind::kMug, "mug"},
                                                           {PrimitiveKind::kCup, "cup"},
                                                           {PrimitiveKind::kBottle, "bottle"},
                                                           {PrimitiveKind::kBowl, "bowl"},
                                                           {PrimitiveKind::kBanana, "banana"},
                                                           {PrimitiveKind::kPlank, "plank"},
                                                           {PrimitiveKind::kHammer, "hammer"},
                                                           {PrimitiveKind::kBoxCylinder, "box_cylinder"}};
static_assert(std::size(kPrimitiveKindNames) == kNumPrimitiveKinds, "a name for every primitive kind");

// The household kinds' own range of the largest extent (metres).
struct ExtentRange {
  double lo, hi;
};
ExtentRange household_range(PrimitiveKind kind) {
  switch (kind) {
    case PrimitiveKind::kMug: return {0.08, 0.25};  // mugs to pitchers
    case PrimitiveKind::kCup: return {0.06, 0.16};
    case PrimitiveKind::kBottle: return {0.12, 0.25};
    case PrimitiveKind::kBowl: return {0.08, 0.25};
    case PrimitiveKind::kBanana: return {0.14, 0.25};
    case PrimitiveKind::kPlank: return {0.15, 0.25};
    case PrimitiveKind::kHammer: return {0.15, 0.25};
    default: return {0.06, 0.25};
  }
}

}  // namespace

const char* primitive_kind_name(PrimitiveKind kind) { return enum_name(kind, kPrimitiveKindNames); }

PrimitiveKind primitive_kind_from_string(const std::string& name) {
  return enum_from_name(name, kPrimitiveKindNames, "unknown primitive kind");
}

std::string primitive_kind_names() { return enum_names_list(kPrimitiveKindNames); }

std::vector<PrimitiveKind> default_primitive_kinds() {
  std::vector<PrimitiveKind> k;
  for (int i = 0; i < kNumBasicPrimitiveKinds; ++i) k.push_back(PrimitiveKind(i));
  return k;
}

std::vector<PrimitiveKind> all_primitive_kinds() {
  std::vector<PrimitiveKind> k;
  for (int i = 0; i < kNumPrimitiveKinds; ++i) k.push_back(PrimitiveKind(i));
  return k;
}

std::vector<PrimitiveKind> primitive_kinds_from_names(const std::vector<std::string>& names, const std::string& where) {
  VG_CHECK(!names.empty(), where << ": kinds is empty (name kinds, or all; valid kinds: "
                                 << enum_names_list(kPrimitiveKindNames) << ")");
  if (names.size() == 1 && names[0] == "all") return all_primitive_kinds();
  std::vector<PrimitiveKind> kinds;
  for (const std::string& n : names) {
    PrimitiveKind k{};
    try {
      k = primitive_kind_from_string(n);
    } catch (const Error& e) {
      VG_FAIL(where << ": " << e.what() << (n == "all" ? "; 'all' stands alone" : ""));
    }
    VG_CHECK(std::find(kinds.begin(), kinds.end(), k) == kinds.end(), where << ": kind '" << n << "' is named twice");
    kinds.push_back(k);
  }
  return kinds;
}

TriangleMesh make_box(const Eigen::Vector3d& size, int n) {
  VG_CHECK((size.array() > 0).all() && size.allFinite(),
           "make_box: size (" << size.transpose() << ") must be positive");
  VG_CHECK(n >= 1, "make_box: subdivisions " << n << " must be >= 1");
  TriangleMesh m;
  m.name = "box";
  std::map<std::tuple<int, int, int>, int> index;  // lattice point -> vertex
  auto vertex = [&](int i, int j, int k) {
    auto key = std::make_tuple(i, j, k);
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    const int id = static_cast<int>(m.vertices.size());
    Eigen::Vector3d p;
    const int l[3] = {i, j, k};
    for (int d = 0; d < 3; ++d) p[d] = -0.5 * size[d] + size[d] * l[d] / n;
    m.vertices.push_back(p);
    index.emplace(key, id);
    return id;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {-1, 1}) {
      int ua = (axis + 1) % 3, wa = (axis + 2) % 3;  // ua x wa = +axis
      if (sign < 0) std::swap(ua, wa);
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          auto lattice = [&](int du, int dw) {
            int l[3];
            l[axis] = sign > 0 ? n : 0;
            l[ua] = a + du;
            l[wa] = b + dw;
            return vertex(l[0], l[1], l[2]);
          };
          const int p0 = lattice(0, 0), p1 = lattice(1, 0), p2 = lattice(1, 1), p3 = lattice(0, 1);
          m.triangles.emplace_back(p0, p1, p2);
          m.triangles.emplace_back(p0, p2, p3);
        }
    }
  return m;
}

TriangleMesh make_cylinder(double radius, double height, int segments, int rings) {
  VG_CHECK(radius > 0 && height > 0, "make_cylinder: radius " << radius << ", height " << height << " must be > 0");
  VG_CHECK(segments >= 3 && rings >= 1, "make_cylinder: segments " << segments << ", rings " << rings << " too small");
  TriangleMesh m;
  m.name = "cylinder";
  auto side = [&](int k, int j) { return k * segments + (j % segments); };
  for (int k = 0; k <= rings; ++k)
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * kPi * j / segments;
      m.vertices.emplace_back(radius * std::cos(phi), radius * std::sin(phi), -0.5 * height + height * k / rings);
    }
  for (int k = 0; k < rings; ++k)
    for (int j = 0; j < segments; ++j) {
      const int a = side(k, j), b = side(k, j + 1), c = side(k + 1, j + 1), d = side(k + 1, j);
      m.triangles.emplace_back(a, b, c);
      m.triangles.emplace_back(a, c, d);
    }
  const int bottom = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0, 0, -0.5 * height);
  const int top = bottom + 1;
  m.vertices.emplace_back(0, 0, 0.5 * height);
  for (int j = 0; j < segments; ++j) {
    m.triangles.emplace_back(top, side(rings, j), side(rings, j + 1));
    m.triangles.emplace_back(bottom, side(0, j + 1), side(0, j));
  }
  return m;
}

TriangleMesh make_ellipsoid(const Eigen::Vector3d& r, int segments, int rings) {
  VG_CHECK((r.array() > 0).all(), "make_ellipsoid: radii (" << r.transpose() << ") must be > 0");
  return lat_long_mesh(
      segments, rings,
      [&](double th, double ph) {
        return Eigen::Vector3d(r.x() * std::sin(th) * std::cos(ph), r.y() * std::sin(th) * std::sin(ph),
                               r.z() * std::cos(th));
      },
      "ellipsoid");
}

TriangleMesh make_sphere(double radius, int segments, int rings) {
  VG_CHECK(radius > 0, "make_sphere: radius " << radius << " must be > 0");
  TriangleMesh m = make_ellipsoid(Eigen::Vector3d::Constant(radius), segments, rings);
  m.name = "sphere";
  return m;
}

TriangleMesh make_superquadric(const Eigen::Vector3d& r, double e1, double e2, int segments, int rings) {
  VG_CHECK((r.array() > 0).all(), "make_superquadric: radii (" << r.transpose() << ") must be > 0");
  VG_CHECK(e1 > 0 && e1 <= 2 && e2 > 0 && e2 <= 2,
           "make_superquadric: exponents e1 " << e1 << ", e2 " << e2 << " must be in (0, 2]");
  return lat_long_mesh(
      segments, rings,
      [&](double th, double ph) {
        const double eta = 0.5 * kPi - th;  // latitude
        const double ce = signed_pow(std::cos(eta), e1), se = signed_pow(std::sin(eta), e1);
        return Eigen::Vector3d(r.x() * ce * signed_pow(std::cos(ph), e2), r.y() * ce * signed_pow(std::sin(ph), e2),
                               r.z() * se);
      },
      "superquadric");
}

bool PrimitiveOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (!(min_extent > 0 && max_extent >= min_extent))
    os << "primitives: extents [" << min_extent << ", " << max_extent << "] must satisfy 0 < min <= max";
  else if (segments < 8 || rings < 4)
    os << "primitives: segments " << segments << ", rings " << rings << " too small (>= 8, >= 4)";
  else if (kinds.empty()) os << "primitives: kinds is empty";
  if (os.str().empty()) return true;
  if (why) *why = os.str();
  return false;
}

TriangleMesh generate_primitive(PrimitiveKind kind, Rng& rng, const PrimitiveOptions& o) {
  std::string why;
  VG_CHECK(o.IsValid(&why), why);
  auto extent = [&] { return rng.uniform(o.min_extent, o.max_extent); };
  // A few thousand triangles for every kind.
  const int box_sub = std::max(2, o.segments / 4);
  TriangleMesh m;
  switch (kind) {
    case PrimitiveKind::kBox: m = make_box(Eigen::Vector3d(extent(), extent(), extent()), box_sub); break;
    case PrimitiveKind::kCylinder: {
      const double d = extent(), h = extent();
      m = make_cylinder(0.5 * d, h, o.segments, std::max(1, o.rings / 2));
      break;
    }
    case PrimitiveKind::kSphere: m = make_sphere(0.5 * extent(), o.segments, o.rings); break;
    case PrimitiveKind::kEllipsoid:
      m = make_ellipsoid(0.5 * Eigen::Vector3d(extent(), extent(), extent()), o.segments, o.rings);
      break;
    case PrimitiveKind::kSuperquadric: {
      const Eigen::Vector3d r = 0.5 * Eigen::Vector3d(extent(), extent(), extent());
      const double e1 = rng.uniform(0.25, 1.2), e2 = rng.uniform(0.25, 1.2);
      m = make_superquadric(r, e1, e2, o.segments, o.rings);
      break;
    }
    default: {
      // Household kinds: the largest extent in the kind's range where it overlaps [min, max].
      const ExtentRange r = household_range(kind);
      double lo = std::max(o.min_extent, r.lo), hi = std::min(o.max_extent, r.hi);
      if (lo > hi) lo = o.min_extent, hi = o.max_extent;
      const double L = rng.uniform(lo, hi);
      switch (kind) {
        case PrimitiveKind::kMug: m = make_mug(random_mug(rng, L), o.segments); break;
        case PrimitiveKind::kCup: m = make_cup(random_cup(rng, L), o.segments); break;
        case PrimitiveKind::kBottle: m = make_bottle(random_bottle(rng, L), o.segments); break;
        case PrimitiveKind::kBowl: m = make_bowl(random_bowl(rng, L), o.segments); break;
        case PrimitiveKind::kBanana: m = make_banana(random_banana(rng, L), o.segments, o.rings); break;
        case PrimitiveKind::kPlank: m = make_box(random_plank(rng, L), box_sub); break;
        case PrimitiveKind::kHammer: m = make_hammer(random_hammer(rng, L), o.segments); break;
        case PrimitiveKind::kBoxCylinder: m = make_box_cylinder(random_box_cylinder(rng, L), o.segments); break;
        default: VG_FAIL("generate_primitive: kind " << int(kind) << " unknown");
      }
      center_and_scale(m, L);
      m.name = primitive_kind_name(kind);
    }
  }
  return m;
}

std::vector<TriangleMesh> generate_primitives(int count, std::uint64_t seed, const PrimitiveOptions& options) {
  VG_CHECK(count >= 0, "generate_primitives: count " << count << " must be >= 0");
  std::string why;
  VG_CHECK(options.IsValid(&why), why);
  std::vector<TriangleMesh> out;
  out.reserve(count);
  for (int i = 0; i < count; ++i) {
    Rng rng = Rng::stream(seed, std::uint64_t(i));
    const PrimitiveKind kind = options.kinds[i % options.kinds.size()];
    TriangleMesh m = generate_primitive(kind, rng, options);
    char name[64];
    std::snprintf(name, sizeof(name), "prim_%03d_%s", i, primitive_kind_name(kind));
    m.name = name;
    out.push_back(std::move(m));
  }
  return out;
}

std::vector<std::string> write_primitive_set(const std::string& folder, int count, std::uint64_t seed,
                                             const PrimitiveOptions& options) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  VG_CHECK(!ec && std::filesystem::is_directory(folder),
           "write_primitive_set: cannot create folder '" << folder << "': " << ec.message());
  std::vector<std::string> paths;
  // Each file is written under a name of its own and renamed into place, so processes that write
  // the same set at once (the shards of a job) never read a half-written file.
  std::random_device unique;
  const std::string tmp_suffix = ".tmp-" + std::to_string(unique()) + std::to_string(unique());
  for (TriangleMesh& m : generate_primitives(count, seed, options)) {
    const std::string path = (std::filesystem::path(folder) / (m.name + ".obj")).string();
    save_obj(m, path + tmp_suffix);
    std::filesystem::rename(path + tmp_suffix, path);
    paths.push_back(path);
  }
  return paths;
}

}  // namespace voxgrasp
