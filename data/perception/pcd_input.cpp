// Organized PCD clouds in and out, and intrinsics fitted to their points; see pcd_input.h. Our
// own reader of the PCD v0.7 format (ascii and binary data): PCL 1.13's PCDReader dereferenced a
// null pointer inside PCDReader::read on a malformed file, and on a valid one when called from
// the test executable, where bad input must give one error.
#include "data/perception/pcd_input.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/error.h"

namespace voxgrasp {

CameraIntrinsics fit_intrinsics(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& pixels, int width,
                                int height, double* rms_px) {
  VG_CHECK(points.size() == pixels.size(),
           "fit_intrinsics: " << points.size() << " points, " << pixels.size() << " pixels");
  // Two independent 2-parameter least squares: [x/z 1] [fx cx]' = u, [y/z 1] [fy cy]' = v.
  int u_lo = width, u_hi = -1, v_lo = height, v_hi = -1;
  for (int p : pixels) {
    u_lo = std::min(u_lo, p % width), u_hi = std::max(u_hi, p % width);
    v_lo = std::min(v_lo, p / width), v_hi = std::max(v_hi, p / width);
  }
  VG_CHECK(u_hi > u_lo && v_hi > v_lo,
           "fit_intrinsics: " << points.size() << " points do not span enough columns and rows to fit fx and fy");
  Eigen::Matrix2d au = Eigen::Matrix2d::Zero(), av = Eigen::Matrix2d::Zero();
  Eigen::Vector2d bu = Eigen::Vector2d::Zero(), bv = Eigen::Vector2d::Zero();
  for (size_t n = 0; n < points.size(); ++n) {
    const double a = points[n].x() / points[n].z(), b = points[n].y() / points[n].z();
    const double u = pixels[n] % width, v = pixels[n] / width;
    au += Eigen::Vector2d(a, 1.0) * Eigen::RowVector2d(a, 1.0);
    bu += Eigen::Vector2d(a, 1.0) * u;
    av += Eigen::Vector2d(b, 1.0) * Eigen::RowVector2d(b, 1.0);
    bv += Eigen::Vector2d(b, 1.0) * v;
  }
  VG_CHECK(std::abs(au.determinant()) > 1e-12 && std::abs(av.determinant()) > 1e-12,
           "fit_intrinsics: " << points.size() << " points do not span enough columns and rows to fit fx and fy");
  const Eigen::Vector2d xu = au.ldlt().solve(bu), xv = av.ldlt().solve(bv);
  CameraIntrinsics k;
  k.width = width, k.height = height;
  k.fx = xu[0], k.cx = xu[1], k.fy = xv[0], k.cy = xv[1];
  if (rms_px) {
    double sq = 0.0;
    for (size_t n = 0; n < points.size(); ++n) {
      const Eigen::Vector2d uv(pixels[n] % width, pixels[n] / width);
      sq += (project(k, points[n]) - uv).squaredNorm();
    }
    *rms_px = points.empty() ? 0.0 : std::sqrt(sq / points.size());
  }
  std::string why;
  VG_CHECK(k.IsValid(&why), "fit_intrinsics: the fitted intrinsics are not valid (" << why << ")");
  return k;
}

namespace {

// The PCD header fields this reader needs (PCD v0.7: FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT,
// POINTS, DATA; VERSION and VIEWPOINT are skipped).
struct PcdHeader {
  std::vector<std::string> fields;
  std::vector<int> size, count;
  std::vector<char> type;
  long width = -1, height = -1;
  std::string data;
};

[[noreturn]] void bad_pcd(const std::string& path, const std::string& why) {
  VG_FAIL("read_organized_pcd: '" << path << "' is not a readable PCD file (" << why << ")");
}

}  // namespace

OrganizedCloud read_organized_pcd(const std::string& path) {
  std::error_code ec;
  VG_CHECK(std::filesystem::is_regular_file(path, ec), "read_organized_pcd: file '" << path << "' does not exist");
  std::ifstream in(path, std::ios::binary);
  VG_CHECK(in.good(), "read_organized_pcd: cannot open '" << path << "'");
  PcdHeader hd;
  std::string line;
  while (hd.data.empty() && std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "FIELDS") {
      for (std::string f; ls >> f;) hd.fields.push_back(f);
    } else if (key == "SIZE") {
      for (int v; ls >> v;) hd.size.push_back(v);
    } else if (key == "TYPE") {
      for (char c; ls >> c;) hd.type.push_back(c);
    } else if (key == "COUNT") {
      for (int v; ls >> v;) hd.count.push_back(v);
    } else if (key == "WIDTH") {
      ls >> hd.width;
    } else if (key == "HEIGHT") {
      ls >> hd.height;
    } else if (key == "DATA") {
      ls >> hd.data;
      if (hd.data.empty()) bad_pcd(path, "DATA without a kind");
    } else if (key != "VERSION" && key != "VIEWPOINT" && key != "POINTS") {
      bad_pcd(path, "unknown header line '" + line.substr(0, 40) + "'");
    }
  }
  const size_t nf = hd.fields.size();
  if (hd.data.empty()) bad_pcd(path, "no DATA line");
  if (nf == 0 || hd.size.size() != nf || hd.type.size() != nf) bad_pcd(path, "FIELDS, SIZE and TYPE disagree");
  if (hd.count.empty()) hd.count.assign(nf, 1);
  if (hd.count.size() != nf) bad_pcd(path, "COUNT and FIELDS disagree");
  if (hd.width <= 0 || hd.height <= 0) bad_pcd(path, "WIDTH and HEIGHT must be > 0");
  VG_CHECK(hd.height > 1, "read_organized_pcd: '" << path << "' is not organized (width " << hd.width << ", height "
                                                  << hd.height << "): planning needs the sensor's pixel grid");
  VG_CHECK(hd.width <= 20000 && hd.height <= 20000,
           "read_organized_pcd: '" << path << "' is " << hd.width << "x" << hd.height << ", larger than 20000x20000");
  // Byte offset of x, y, z in a point (binary) and their column (ascii); they must be 4-byte floats.
  int offset[3] = {-1, -1, -1}, column[3] = {-1, -1, -1};
  int point_bytes = 0, columns = 0;
  for (size_t f = 0; f < nf; ++f) {
    const int axis = hd.fields[f] == "x" ? 0 : hd.fields[f] == "y" ? 1 : hd.fields[f] == "z" ? 2 : -1;
    if (axis >= 0) {
      if (hd.type[f] != 'F' || hd.size[f] != 4 || hd.count[f] != 1) bad_pcd(path, "x, y, z must be 4-byte floats");
      offset[axis] = point_bytes, column[axis] = columns;
    }
    if (hd.size[f] <= 0 || hd.count[f] <= 0) bad_pcd(path, "SIZE and COUNT must be > 0");
    point_bytes += hd.size[f] * hd.count[f];
    columns += hd.count[f];
  }
  if (offset[0] < 0 || offset[1] < 0 || offset[2] < 0) bad_pcd(path, "no x, y and z fields");
  const long n = hd.width * hd.height;
  std::vector<Eigen::Vector3f> raw(static_cast<size_t>(n));
  if (hd.data == "binary") {
    std::vector<char> buf(static_cast<size_t>(point_bytes));
    for (long i = 0; i < n; ++i) {
      if (!in.read(buf.data(), point_bytes)) bad_pcd(path, "binary data ends after " + std::to_string(i) + " points");
      for (int a = 0; a < 3; ++a) std::memcpy(&raw[static_cast<size_t>(i)][a], buf.data() + offset[a], 4);
    }
  } else if (hd.data == "ascii") {
    std::vector<double> values(static_cast<size_t>(columns));
    for (long i = 0; i < n; ++i) {
      for (int c = 0; c < columns; ++c) {
        std::string tok;
        if (!(in >> tok)) bad_pcd(path, "ascii data ends after " + std::to_string(i) + " points");
        values[static_cast<size_t>(c)] = (tok == "nan" || tok == "NaN") ? std::nan("") : std::atof(tok.c_str());
      }
      for (int a = 0; a < 3; ++a)
        raw[static_cast<size_t>(i)][a] = static_cast<float>(values[static_cast<size_t>(column[a])]);
    }
  } else {
    bad_pcd(path, "DATA " + hd.data + " is not supported; save it as binary or ascii (pcl_convert_pcd_ascii_binary)");
  }
  OrganizedCloud out;
  const int w = static_cast<int>(hd.width), h = static_cast<int>(hd.height);
  out.depth = DepthImage(w, h);
  std::vector<Eigen::Vector3d> pts;
  std::vector<int> pixels;
  for (int i = 0; i < w * h; ++i) {
    const Eigen::Vector3f& p = raw[static_cast<size_t>(i)];
    if (!p.allFinite() || !(p.z() > 0.0f)) continue;
    out.depth.depth[static_cast<size_t>(i)] = p.z();
    pts.push_back(p.cast<double>());
    pixels.push_back(i);
  }
  out.points = static_cast<int>(pts.size());
  VG_CHECK(out.points >= 100,
           "read_organized_pcd: '" << path << "' has " << out.points << " finite points with z > 0, need at least 100");
  out.intrinsics = fit_intrinsics(pts, pixels, w, h, &out.rms_px);
  return out;
}

void write_organized_pcd(const DepthImage& depth, const CameraIntrinsics& k, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
         "COUNT 1 1 1\nWIDTH "
      << depth.width << "\nHEIGHT " << depth.height << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
      << static_cast<long>(depth.width) * depth.height << "\nDATA binary\n";
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < depth.height; ++v)
    for (int u = 0; u < depth.width; ++u) {
      const float z = depth.at(u, v);
      float p[3] = {nan, nan, nan};
      if (z > 0.0f) {
        const Eigen::Vector3d q = backproject(k, u, v, z);
        p[0] = static_cast<float>(q.x()), p[1] = static_cast<float>(q.y()), p[2] = static_cast<float>(q.z());
      }
      out.write(reinterpret_cast<const char*>(p), sizeof p);
    }
  VG_CHECK(out.good(), "write_organized_pcd: cannot write '" << path << "'");
}

}  // namespace voxgrasp
