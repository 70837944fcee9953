// Generated household-sized objects (watertight, outward normals, centred at the origin of their
// bounding box, metres): the built-in default data of every command. The five basic kinds (box,
// cylinder, sphere, ellipsoid, superquadric) are the default set; the household kinds
// (household_shapes.h: mug, cup, bottle, bowl, banana, plank, hammer, box_cylinder) are opt-in.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/random.h"
#include "data/geometry/mesh.h"

namespace voxgrasp {

// The basic kinds kBox .. kSuperquadric are the default set; kMug .. kBoxCylinder are the
// household kinds (household_shapes.h), opt-in. Values are indices: new kinds go at the end.
enum class PrimitiveKind {
  kBox,
  kCylinder,
  kSphere,
  kEllipsoid,
  kSuperquadric,
  kMug,
  kCup,
  kBottle,
  kBowl,
  kBanana,
  kPlank,
  kHammer,
  kBoxCylinder,
};
constexpr int kNumBasicPrimitiveKinds = 5;  // kBox .. kSuperquadric
constexpr int kNumPrimitiveKinds = 13;

const char* primitive_kind_name(PrimitiveKind kind);                // "box", "cylinder", ..., "box_cylinder"
PrimitiveKind primitive_kind_from_string(const std::string& name);  // throws listing the names
std::string primitive_kind_names();                                 // "box, cylinder, ... or box_cylinder" (help texts)
// The default set: the five basic kinds in enum order.
std::vector<PrimitiveKind> default_primitive_kinds();
// Every kind in enum order.
std::vector<PrimitiveKind> all_primitive_kinds();
// Kinds named in a config: kind names, or the single name "all" for every kind. Throws naming
// `where` for an empty list, an unknown name (listing the valid ones) or a repeated name.
std::vector<PrimitiveKind> primitive_kinds_from_names(const std::vector<std::string>& names, const std::string& where);

// Exact shapes. `size` is the full extent along x, y, z (metres). Resolutions are tessellation
// counts (segments around, rings along).
TriangleMesh make_box(const Eigen::Vector3d& size, int subdivisions = 8);
TriangleMesh make_cylinder(double radius, double height, int segments = 64, int rings = 8);  // axis z
TriangleMesh make_sphere(double radius, int segments = 64, int rings = 32);
TriangleMesh make_ellipsoid(const Eigen::Vector3d& radii, int segments = 64, int rings = 32);
// |x/a|^(2/e2) + |y/b|^(2/e2))^(e2/e1) + |z/c|^(2/e1) = 1; e1, e2 in (0, 2].
TriangleMesh make_superquadric(const Eigen::Vector3d& radii, double e1, double e2, int segments = 64, int rings = 32);

struct PrimitiveOptions {
  // Basic kinds: every extent in [min_extent, max_extent]. Household kinds: the largest extent in
  // [min_extent, max_extent] (and in the kind's own range where the two overlap, e.g. 15-25 cm for
  // a plank); their thin parts (walls, a plank's 1-3 cm) may be smaller than min_extent.
  double min_extent = 0.04;                                      // metres
  double max_extent = 0.25;                                      // metres
  int segments = 48;                                             // tessellation around (a few thousand triangles)
  int rings = 24;                                                // tessellation along
  std::vector<PrimitiveKind> kinds = default_primitive_kinds();  // generate_primitives cycles these
  bool IsValid(std::string* why) const;
};

// One random primitive of the kind (basic kinds: extents uniformly in [min, max] per axis,
// kind-specific constraints, e.g. a cylinder's two radial extents are equal; household kinds:
// household_shapes.h's random shape, centred and scaled to a largest extent drawn uniformly).
TriangleMesh generate_primitive(PrimitiveKind kind, Rng& rng, const PrimitiveOptions& options = {});
// `count` primitives cycling through options.kinds; item i uses Rng::stream(seed, i).
std::vector<TriangleMesh> generate_primitives(int count, std::uint64_t seed, const PrimitiveOptions& options = {});
// Writes generate_primitives() as OBJ files "<folder>/prim_<iii>_<kind>.obj" (creating the folder;
// each file renamed into place once written, so concurrent writers of one set are safe) and
// returns their paths in order.
std::vector<std::string> write_primitive_set(const std::string& folder, int count, std::uint64_t seed,
                                             const PrimitiveOptions& options = {});

}  // namespace voxgrasp
