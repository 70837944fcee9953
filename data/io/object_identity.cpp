// Object identities: SHA-256 of each mesh file, and the CSV beside a data file.
#include "data/io/object_identity.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "core/error.h"
#include "core/sha256.h"

namespace voxgrasp {

std::vector<ObjectIdentity> identify_objects(const std::vector<std::string>& mesh_paths,
                                             const std::vector<double>& scales,
                                             const std::vector<std::string>& sources) {
  VG_CHECK(scales.size() == mesh_paths.size() && sources.size() == mesh_paths.size(),
           scales.size() << " scales and " << sources.size() << " sources for " << mesh_paths.size() << " meshes");
  std::vector<ObjectIdentity> out;
  out.reserve(mesh_paths.size());
  for (size_t i = 0; i < mesh_paths.size(); ++i)
    out.push_back({mesh_paths[i], sha256_file_hex(mesh_paths[i]), scales[i], sources[i]});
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
    out << "index,sha256,scale,source,path\n";
    for (size_t i = 0; i < objects.size(); ++i)
      out << i << ',' << objects[i].sha256 << ',' << objects[i].scale << ',' << csv_field(objects[i].source) << ','
          << csv_field(objects[i].path) << '\n';
    out.flush();
    VG_CHECK(out, "cannot write " << tmp << " (" << std::strerror(errno) << ")");
  }
  VG_CHECK(std::rename(tmp.c_str(), csv_path.c_str()) == 0,
           "cannot move " << tmp << " to " << csv_path << " (" << std::strerror(errno) << ")");
}

std::string object_identities_path(const std::string& data_path) { return data_path + ".objects.csv"; }

void split_identities(const std::vector<ObjectIdentity>& objects, std::vector<std::string>* sha256,
                      std::vector<double>* scale, std::vector<std::string>* source) {
  sha256->clear();
  scale->clear();
  source->clear();
  for (const ObjectIdentity& o : objects) {
    sha256->push_back(o.sha256);
    scale->push_back(o.scale);
    source->push_back(o.source);
  }
}

std::vector<ObjectIdentity> join_identities(const std::vector<std::string>& paths,
                                            const std::vector<std::string>& sha256, const std::vector<double>& scale,
                                            const std::vector<std::string>& source) {
  VG_CHECK(sha256.size() == paths.size() && scale.size() == paths.size() &&
               (source.empty() || source.size() == paths.size()),
           sha256.size() << " object digests, " << scale.size() << " scales and " << source.size() << " sources for "
                         << paths.size() << " objects");
  std::vector<ObjectIdentity> out;
  for (size_t i = 0; i < paths.size(); ++i)
    out.push_back({paths[i], sha256[i], scale[i], source.empty() ? std::string() : source[i]});
  return out;
}

void write_identity_datasets(h5::File& f, std::size_t objects, const std::vector<std::string>& sha256,
                             const std::vector<double>& scale, const std::vector<std::string>& source) {
  if (sha256.empty()) return;
  VG_CHECK(sha256.size() == objects && scale.size() == objects && (source.empty() || source.size() == objects),
           f.path() << ": " << sha256.size() << " object digests, " << scale.size() << " scales and " << source.size()
                    << " sources for " << objects << " objects");
  f.write_strings("object_sha256", sha256);
  if (!source.empty()) f.write_strings("object_source", source);
  h5::DatasetOptions small;
  small.chunk_rows = 1024;
  f.create_dataset("object_scale", h5::DType::kFloat64, {}, small).append(scale);
}

void read_identity_datasets(const h5::File& f, std::size_t objects, std::vector<std::string>* sha256,
                            std::vector<double>* scale, std::vector<std::string>* source) {
  sha256->clear();
  scale->clear();
  source->clear();
  if (!f.has_dataset("object_sha256") || !f.has_dataset("object_scale")) return;
  *sha256 = f.read_strings("object_sha256");
  *scale = f.dataset("object_scale").read_all<double>();
  if (f.has_dataset("object_source")) *source = f.read_strings("object_source");
  VG_CHECK(sha256->size() == objects && scale->size() == objects && (source->empty() || source->size() == objects),
           f.path() << ": object_sha256 has " << sha256->size() << ", object_scale " << scale->size()
                    << " and object_source " << source->size() << " entries for " << objects << " objects");
}

void check_same_identities(const std::string& path, const std::vector<std::string>& names,
                           const std::vector<std::string>& file_sha256, const std::vector<double>& file_scale,
                           const std::vector<std::string>& run_sha256, const std::vector<double>& run_scale,
                           const std::string& fix) {
  if (file_sha256.empty() || run_sha256.empty()) return;
  for (size_t i = 0; i < file_sha256.size() && i < run_sha256.size(); ++i)
    VG_CHECK(file_sha256[i] == run_sha256[i] && file_scale[i] == run_scale[i],
             path << ": object " << i << " (" << names[i]
                  << ") is not the one this file was written for (its bytes or scale differ)" << fix);
}

}  // namespace voxgrasp
