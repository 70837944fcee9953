// How many views (items) of each object a data file holds. A job gives every object its
// views_per_object unless an objects.sources entry sets its own; then the file also stores the
// dataset object_views [M] int64 (one count per object, object-index order). Files of jobs with
// one count for all (and every file before per-source counts) have no such dataset.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/hdf5_io.h"

namespace voxgrasp {

// The views of each of `objects` objects: `object_views` when it is not empty (it must then have
// `objects` entries), else views_per_object for each.
std::vector<std::int64_t> expand_object_views(const std::vector<std::int64_t>& object_views,
                                              std::int64_t views_per_object, std::size_t objects);

// Writes object_views [M] when some object's count differs from views_per_object; nothing else.
// Throws naming the file when object_views is neither empty nor M long, or has a count < 1.
void write_object_views(h5::File& f, std::size_t objects, const std::vector<std::int64_t>& object_views,
                        std::int64_t views_per_object);
// The object_views dataset, or empty when the file has none; throws naming the file when its
// length is not M.
std::vector<std::int64_t> read_object_views(const h5::File& f, std::size_t objects);

// A resume or a merge: the per-object counts of the file and of the run (each expanded from its
// views_per_object) must agree; throws "PATH: object i (NAME) has F views in the file, this run
// gives it R...FIX".
void check_same_object_views(const std::string& path, const std::vector<std::string>& names,
                             const std::vector<std::int64_t>& file_views, std::int64_t file_views_per_object,
                             const std::vector<std::int64_t>& run_views, std::int64_t run_views_per_object,
                             const std::string& fix);

}  // namespace voxgrasp
