// Which objects a data file was made from. Each object is a mesh file (a scan, or a generated
// primitive, which the data jobs write as a mesh file before they start), identified by the
// SHA-256 of the file's bytes and the scale the job applied to it; the path is kept for people.
// grasps.h5 stores them per object (object_sha256, object_scale) and the data job writes them
// beside its output as <output>.objects.csv, so `benchmark` can refuse an object that a model's
// training data holds, wherever the file now lies.
#pragma once

#include <string>
#include <vector>

namespace voxgrasp {

struct ObjectIdentity {
  std::string path;    // the mesh file as the job was given it
  std::string sha256;  // 64 lower-case hex digits of the file's bytes
  double scale = 1.0;  // the factor the job applied to the mesh's coordinates
};

// One identity per path, in order (the object index). Throws naming the first file that cannot
// be read.
std::vector<ObjectIdentity> identify_objects(const std::vector<std::string>& mesh_paths, double scale);

// The CSV beside a data file: "index,sha256,scale,path" and one row per object (paths with commas
// or quotes are quoted). Written to a temporary file and renamed, so a reader never sees half.
void write_object_identities(const std::string& csv_path, const std::vector<ObjectIdentity>& objects);
std::string object_identities_path(const std::string& data_path);  // "<data_path>.objects.csv"

}  // namespace voxgrasp
