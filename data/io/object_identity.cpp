// Object identities: SHA-256 of each mesh file, and the CSV beside a data file.
#include "data/io/object_identity.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "core/error.h"
#include "core/sha256.h"

namespace voxgrasp {

std::vector<ObjectIdentity> identify_objects(const std::vector<std::string>& mesh_paths, double scale) {
  std::vector<ObjectIdentity> out;
  out.reserve(mesh_paths.size());
  for (const std::string& p : mesh_paths) out.push_back({p, sha256_file_hex(p), scale});
  return out;
}

namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

void write_object_identities(const std::string& csv_path, const std::vector<ObjectIdentity>& objects) {
  const std::string tmp = csv_path + ".writing";
  {
    std::ofstream out(tmp);
    VG_CHECK(out, "cannot write " << tmp << " (" << std::strerror(errno) << ")");
    out.precision(17);
    out << "index,sha256,scale,path\n";
    for (size_t i = 0; i < objects.size(); ++i)
      out << i << ',' << objects[i].sha256 << ',' << objects[i].scale << ',' << csv_field(objects[i].path) << '\n';
    out.flush();
    VG_CHECK(out, "cannot write " << tmp << " (" << std::strerror(errno) << ")");
  }
  VG_CHECK(std::rename(tmp.c_str(), csv_path.c_str()) == 0,
           "cannot move " << tmp << " to " << csv_path << " (" << std::strerror(errno) << ")");
}

std::string object_identities_path(const std::string& data_path) { return data_path + ".objects.csv"; }

}  // namespace voxgrasp
