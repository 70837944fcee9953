// Which objects a data file was made from. Each object is a mesh file (a scan, or a generated
// primitive, which the data jobs write as a mesh file before they start), identified by the
// SHA-256 of the file's bytes and the scale the job applied to it; the path is kept for people.
// grasps.h5 and reconstruction.h5 store them per object (object_sha256, object_scale) and the
// data jobs write them beside their output as <output>.objects.csv, so `benchmark` can refuse an
// object that a model's training data holds, wherever the file now lies.
#pragma once

#include <string>
#include <vector>

#include "core/hdf5_io.h"

namespace voxgrasp {

struct ObjectIdentity {
  std::string path;    // the mesh file as the job was given it
  std::string sha256;  // 64 lower-case hex digits of the file's bytes
  double scale = 1.0;  // the factor the job applied to the mesh's coordinates
  std::string source;  // the source it came from: "primitives", or a mesh folder's name ("ycb")
};

// One identity per path, in order (the object index). Throws naming the first file that cannot
// be read.
std::vector<ObjectIdentity> identify_objects(const std::vector<std::string>& mesh_paths,
                                             const std::vector<double>& scales,         // [M], one per path
                                             const std::vector<std::string>& sources);  // [M]

// The CSV beside a data file: "index,sha256,scale,source,path" and one row per object (paths with commas
// or quotes are quoted). Written to a temporary file and renamed, so a reader never sees half.
void write_object_identities(const std::string& csv_path, const std::vector<ObjectIdentity>& objects);
std::string object_identities_path(const std::string& data_path);  // "<data_path>.objects.csv"

// The digests, scales and sources of `objects`, in order, as a data file's meta holds them, and back.
void split_identities(const std::vector<ObjectIdentity>& objects, std::vector<std::string>* sha256,
                      std::vector<double>* scale, std::vector<std::string>* source);
std::vector<ObjectIdentity> join_identities(const std::vector<std::string>& paths,
                                            const std::vector<std::string>& sha256, const std::vector<double>& scale,
                                            const std::vector<std::string>& source);

// The datasets object_sha256 [M] strings, object_scale [M] float64 and object_source [M] strings
// of a data file of M objects. write: nothing when sha256 is empty; throws when the sizes are not
// M. read: leaves them empty when the file has none (written before 2026-12-21; object_source
// alone may be missing, as in the first files with identities); throws naming the file when they
// are not M.
void write_identity_datasets(h5::File& f, std::size_t objects, const std::vector<std::string>& sha256,
                             const std::vector<double>& scale, const std::vector<std::string>& source);
void read_identity_datasets(const h5::File& f, std::size_t objects, std::vector<std::string>* sha256,
                            std::vector<double>* scale, std::vector<std::string>* source);
// A resume: where both the file and the run record identities, object i must be the same
// (digest and scale); throws "PATH: object i (NAME) is not the one this file was written for ...FIX".
void check_same_identities(const std::string& path, const std::vector<std::string>& names,
                           const std::vector<std::string>& file_sha256, const std::vector<double>& file_scale,
                           const std::vector<std::string>& run_sha256, const std::vector<double>& run_scale,
                           const std::string& fix);

}  // namespace voxgrasp
