// Generated household-sized primitive objects (watertight, outward normals, centred at the
// origin of their bounding box, metres): the built-in default data of every command.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/random.h"
#include "data/geometry/mesh.h"

namespace voxgrasp {

enum class PrimitiveKind { kBox, kCylinder, kSphere, kEllipsoid, kSuperquadric };
constexpr int kNumPrimitiveKinds = 5;

const char* primitive_kind_name(PrimitiveKind kind);                // "box", "cylinder", ...
PrimitiveKind primitive_kind_from_string(const std::string& name);  // throws listing the names

// Exact shapes. `size` is the full extent along x, y, z (metres). Resolutions are tessellation
// counts (segments around, rings along).
TriangleMesh make_box(const Eigen::Vector3d& size, int subdivisions = 8);
TriangleMesh make_cylinder(double radius, double height, int segments = 64, int rings = 8);  // axis z
TriangleMesh make_sphere(double radius, int segments = 64, int rings = 32);
TriangleMesh make_ellipsoid(const Eigen::Vector3d& radii, int segments = 64, int rings = 32);
// |x/a|^(2/e2) + |y/b|^(2/e2))^(e2/e1) + |z/c|^(2/e1) = 1; e1, e2 in (0, 2].
TriangleMesh make_superquadric(const Eigen::Vector3d& radii, double e1, double e2, int segments = 64, int rings = 32);

struct PrimitiveOptions {
  double min_extent = 0.04;  // metres, smallest extent along any axis
  double max_extent = 0.25;  // metres, largest extent along any axis
  int segments = 48;         // tessellation around (a few thousand triangles)
  int rings = 24;            // tessellation along
  bool IsValid(std::string* why) const;
};

// One random primitive of the kind (extents uniformly in [min, max] per axis, kind-specific
// constraints, e.g. a cylinder's two radial extents are equal).
TriangleMesh generate_primitive(PrimitiveKind kind, Rng& rng, const PrimitiveOptions& options = {});
// `count` primitives cycling through the kinds; item i uses Rng::stream(seed, i).
std::vector<TriangleMesh> generate_primitives(int count, std::uint64_t seed, const PrimitiveOptions& options = {});
// Writes generate_primitives() as OBJ files "<folder>/prim_<iii>_<kind>.obj" (creating the folder;
// each file renamed into place once written, so concurrent writers of one set are safe) and
// returns their paths in order.
std::vector<std::string> write_primitive_set(const std::string& folder, int count, std::uint64_t seed,
                                             const PrimitiveOptions& options = {});

}  // namespace voxgrasp
