// Household-like generated objects beyond the primitives: open cups and bowls, mugs with a handle,
// bottles, bananas, planks and two-part unions (a hammer-like T, a box with a cylinder on top).
// Each is one closed manifold triangle mesh (watertight, outward normals), metres. The make_*
// functions build a shape standing on z = 0 with its axis along z (a banana lies in the x-y
// plane); the random_* functions draw a shape whose largest extent is about `largest` metres
// (primitives.h centres and scales the mesh to exactly that).
#pragma once

#include <Eigen/Core>

#include "core/random.h"
#include "data/geometry/mesh.h"

namespace voxgrasp {

// Open-top cup: outer radius bottom_radius at z = 0 to top_radius at z = height (a frustum), a
// wall `wall` metres thick (horizontally) and a bottom `bottom` metres thick; the cavity is open.
struct CupShape {
  double height = 0.1, bottom_radius = 0.035, top_radius = 0.04, wall = 0.004, bottom = 0.006;
};
TriangleMesh make_cup(const CupShape& shape, int segments = 48);
CupShape random_cup(Rng& rng, double largest);

// Mug or pitcher: a straight cup (top_radius = bottom_radius) with a D-shaped handle on +x. The
// handle is a tube of elliptic section, handle_thickness metres in the handle's plane (x-z) and
// handle_width across (y), leaving the wall radially at the heights handle_top and handle_bottom
// (centres, metres above z = 0) and reaching handle_reach metres beyond the wall (centreline).
// The tube opens into the wall, so mug and handle are one surface (genus 1).
struct MugShape {
  CupShape cup{0.1, 0.04, 0.04, 0.005, 0.006};
  double handle_top = 0.08, handle_bottom = 0.03, handle_reach = 0.035;
  double handle_width = 0.015, handle_thickness = 0.008;
};
TriangleMesh make_mug(const MugShape& shape, int segments = 48);
MugShape random_mug(Rng& rng, double largest);

// Bottle: body cylinder (body_radius, body_height) from z = 0, a shoulder of shoulder_height up to
// the neck (a quarter ellipse when rounded, else a frustum), the neck (neck_radius, neck_height),
// and a cap (cap_radius > neck_radius, cap_height) on top when cap_height > 0.
struct BottleShape {
  double body_radius = 0.035, body_height = 0.12, shoulder_height = 0.03, neck_radius = 0.012, neck_height = 0.04;
  bool rounded_shoulder = true;
  double cap_radius = 0.015, cap_height = 0.012;
};
TriangleMesh make_bottle(const BottleShape& shape, int segments = 48);
BottleShape random_bottle(Rng& rng, double largest);

// Bowl: an open shell of outer rim radius `radius` and `height`, wall `wall` metres thick, standing
// on a flat foot of foot_radius. Hemispherical: the wall is a quarter ellipse from the foot's edge
// to the rim; else a frustum from foot to rim.
struct BowlShape {
  double radius = 0.08, height = 0.05, wall = 0.005, foot_radius = 0.03;
  bool hemispherical = true;
};
TriangleMesh make_bowl(const BowlShape& shape, int segments = 48);
BowlShape random_bowl(Rng& rng, double largest);

// Banana: a circle of radius max_radius·(4u(1-u))^0.4 swept along an arc (u in [0, 1] along it) of
// arc_radius and arc_angle (radians) in the x-y plane about the origin, closed by pointed tips.
struct BananaShape {
  double arc_radius = 0.12, arc_angle = 1.4, max_radius = 0.018;
};
TriangleMesh make_banana(const BananaShape& shape, int segments = 48, int rings = 24);
BananaShape random_banana(Rng& rng, double largest);

// Plank (a tool's long thin block): the full extents of a box, metres, length along x.
Eigen::Vector3d random_plank(Rng& rng, double largest);

// Hammer-like T: a handle box (handle = extents x, y, z; along z from z = 0) under a head box
// (head = extents, centred on the handle's axis, longer than the handle is wide in x and y).
struct HammerShape {
  Eigen::Vector3d handle{0.025, 0.018, 0.2}, head{0.1, 0.03, 0.03};
};
TriangleMesh make_hammer(const HammerShape& shape, int segments = 48);
HammerShape random_hammer(Rng& rng, double largest);

// A box (extents, from z = 0) with a cylinder (radius < half the box's smaller side, height) on
// the middle of its top.
struct BoxCylinderShape {
  Eigen::Vector3d box{0.08, 0.06, 0.05};
  double cylinder_radius = 0.02, cylinder_height = 0.04;
};
TriangleMesh make_box_cylinder(const BoxCylinderShape& shape, int segments = 48);
BoxCylinderShape random_box_cylinder(Rng& rng, double largest);

}  // namespace voxgrasp
