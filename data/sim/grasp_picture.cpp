// Orthographic grasp pictures with OpenCV: painter's algorithm over mesh triangles and hand faces.
#include "data/sim/grasp_picture.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>

#include "core/error.h"

namespace voxgrasp {
namespace {

struct Poly {
  std::vector<Eigen::Vector3d> pts;  // world
  cv::Scalar color;
  double shade = 1.0;
};

// View k: (horizontal axis, vertical axis, depth axis towards the viewer, depth sign).
struct View {
  int u, v, d;
  double dsign;
  const char* name;
};
const View kViews[3] = {{0, 2, 1, -1.0, "front (x-z)"}, {1, 2, 0, 1.0, "side (y-z)"}, {0, 1, 2, 1.0, "top (x-y)"}};

void hand_polys(const HandModel& hand, const Eigen::Isometry3d& world_from_palm, const Eigen::VectorXd& q,
                std::vector<Poly>* polys, std::vector<std::pair<Eigen::Vector3d, double>>* spheres) {
  HandWorkspace ws;
  hand.forward_kinematics(world_from_palm, q, &ws);
  static const int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (size_t s = 0; s < hand.shapes().size(); ++s) {
    const HandShape& sh = hand.shapes()[s];
    const Eigen::Isometry3d& T = ws.shape_poses[s];
    if (sh.kind == HandShape::Kind::kSphere) {
      spheres->push_back({T.translation(), sh.radius});
      continue;
    }
    std::array<Eigen::Vector3d, 8> c;
    for (int k = 0; k < 8; ++k) {
      Eigen::Vector3d l((k & 4 ? 1 : -1) * sh.half_extents.x(), (k & 2 ? 1 : -1) * sh.half_extents.y(),
                        (k & 1 ? 1 : -1) * sh.half_extents.z());
      c[k] = T * l;
    }
    bool palm = sh.link == hand.palm().link;
    for (const auto& f : faces) {
      Poly p;
      for (int k = 0; k < 4; ++k) p.pts.push_back(c[f[k]]);
      p.color = palm ? cv::Scalar(60, 120, 200) : cv::Scalar(70, 160, 230);  // BGR orange-ish
      polys->push_back(p);
    }
  }
}

cv::Mat draw_view(const View& view, const std::vector<Poly>& polys,
                  const std::vector<std::pair<Eigen::Vector3d, double>>& spheres,
                  const std::vector<Eigen::Vector3d>& contacts, const Eigen::AlignedBox3d& box, int size) {
  cv::Mat img(size, size, CV_8UC3, cv::Scalar(255, 255, 255));
  Eigen::Vector3d ext = box.sizes();
  double span = std::max(ext[view.u], ext[view.v]);
  double scale = (size - 20) / std::max(span, 1e-6);
  Eigen::Vector3d mid = box.center();
  auto px = [&](const Eigen::Vector3d& p) {
    return cv::Point(static_cast<int>(std::lround(size / 2 + (p[view.u] - mid[view.u]) * scale)),
                     static_cast<int>(std::lround(size / 2 - (p[view.v] - mid[view.v]) * scale)));
  };
  // Table (z = 0) in the side views.
  if (view.v == 2) {
    int y = px(Eigen::Vector3d(mid.x(), mid.y(), 0.0)).y;
    cv::rectangle(img, cv::Point(0, y), cv::Point(size, size), cv::Scalar(225, 225, 225), cv::FILLED);
    cv::line(img, cv::Point(0, y), cv::Point(size, y), cv::Scalar(120, 120, 120), 1);
  }
  struct Item {
    double depth;
    int poly;  // >= 0 polygon, else sphere -1 - index
  };
  std::vector<Item> items;
  for (size_t i = 0; i < polys.size(); ++i) {
    double d = 0;
    for (const auto& p : polys[i].pts) d += view.dsign * p[view.d];
    items.push_back({d / polys[i].pts.size(), static_cast<int>(i)});
  }
  for (size_t i = 0; i < spheres.size(); ++i)
    items.push_back({view.dsign * spheres[i].first[view.d], -1 - static_cast<int>(i)});
  std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.depth < b.depth; });
  for (const Item& it : items) {
    if (it.poly >= 0) {
      const Poly& p = polys[it.poly];
      std::vector<cv::Point> pts;
      for (const auto& q : p.pts) pts.push_back(px(q));
      cv::Scalar c = p.color * p.shade;
      cv::fillConvexPoly(img, pts, c, cv::LINE_AA);
      cv::polylines(img, pts, true, c * 0.7, 1, cv::LINE_AA);
    } else {
      const auto& s = spheres[-1 - it.poly];
      cv::circle(img, px(s.first), std::max(1, static_cast<int>(s.second * scale)), cv::Scalar(40, 110, 210),
                 cv::FILLED, cv::LINE_AA);
    }
  }
  for (const auto& c : contacts) cv::circle(img, px(c), 4, cv::Scalar(0, 0, 230), cv::FILLED, cv::LINE_AA);
  cv::putText(img, view.name, cv::Point(6, size - 8), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(60, 60, 60), 1,
              cv::LINE_AA);
  return img;
}

}  // namespace

void write_grasp_png(const std::string& path, const HandModel& hand, const TriangleMesh& mesh,
                     const Eigen::Isometry3d& world_from_mesh, const Eigen::Isometry3d& world_from_palm,
                     const Eigen::VectorXd& preshape_joints, const Eigen::VectorXd& final_joints,
                     const std::vector<GraspContact>& contacts, const GraspPictureOptions& options) {
  // Mesh polygons with a simple light.
  std::vector<Poly> mesh_polys;
  const Eigen::Vector3d light = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  Eigen::AlignedBox3d box;
  for (const auto& t : mesh.triangles) {
    Poly p;
    for (int k = 0; k < 3; ++k) {
      p.pts.push_back(world_from_mesh * mesh.vertices[t[k]]);
      box.extend(p.pts.back());
    }
    Eigen::Vector3d n = (p.pts[1] - p.pts[0]).cross(p.pts[2] - p.pts[0]);
    double len = n.norm();
    p.shade = len > 0 ? 0.55 + 0.45 * std::abs(n.dot(light) / len) : 0.8;
    p.color = cv::Scalar(170, 200, 160);
    mesh_polys.push_back(p);
  }
  std::vector<Eigen::Vector3d> contact_world;
  for (const auto& c : contacts) contact_world.push_back(world_from_mesh * c.position);
  const Eigen::VectorXd* qs[2] = {&preshape_joints, &final_joints};
  std::vector<Poly> polys[2];
  std::vector<std::pair<Eigen::Vector3d, double>> spheres[2];
  for (int r = 0; r < 2; ++r) {
    hand_polys(hand, world_from_palm, *qs[r], &polys[r], &spheres[r]);
    for (const auto& p : polys[r])
      for (const auto& q : p.pts) box.extend(q);
    for (const auto& s : spheres[r]) box.extend(s.first);
    polys[r].insert(polys[r].begin(), mesh_polys.begin(), mesh_polys.end());
  }
  box.extend(Eigen::Vector3d(box.center().x(), box.center().y(), 0.0));
  box.min().array() -= options.margin;
  box.max().array() += options.margin;
  const int S = options.view_size;
  cv::Mat canvas(2 * S + 30, 3 * S, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int r = 0; r < 2; ++r) {
    for (int v = 0; v < 3; ++v) {
      cv::Mat view =
          draw_view(kViews[v], polys[r], spheres[r], r == 1 ? contact_world : std::vector<Eigen::Vector3d>{}, box, S);
      view.copyTo(canvas(cv::Rect(v * S, 30 + r * S, S, S)));
    }
    cv::putText(canvas, r == 0 ? "preshape" : "closed", cv::Point(6, 30 + r * S + 18), cv::FONT_HERSHEY_SIMPLEX, 0.55,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  // The title at 0.55, smaller when it would not fit between 6-pixel margins.
  int base = 0;
  const int wide = cv::getTextSize(options.title, cv::FONT_HERSHEY_SIMPLEX, 0.55, 1, &base).width;
  const double scale = wide > canvas.cols - 12 ? 0.55 * (canvas.cols - 12) / wide : 0.55;
  cv::putText(canvas, options.title, cv::Point(6, 20), cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  bool ok = false;
  try {
    ok = cv::imwrite(path, canvas);
  } catch (const cv::Exception& e) {
    VG_FAIL("grasp picture " << path << ": cannot write: " << e.what());
  }
  VG_CHECK(ok, "grasp picture " << path << ": cannot write");
}

}  // namespace voxgrasp
