// Per-object view counts of a data file; see object_views.h.
#include "data/io/object_views.h"

#include <algorithm>

#include "core/error.h"

namespace voxgrasp {

std::vector<std::int64_t> expand_object_views(const std::vector<std::int64_t>& object_views,
                                              std::int64_t views_per_object, std::size_t objects) {
  if (object_views.empty()) return std::vector<std::int64_t>(objects, views_per_object);
  VG_CHECK(object_views.size() == objects, object_views.size()
                                               << " per-object view counts for " << objects << " objects");
  return object_views;
}

void write_object_views(h5::File& f, std::size_t objects, const std::vector<std::int64_t>& object_views,
                        std::int64_t views_per_object) {
  if (object_views.empty()) return;
  VG_CHECK(object_views.size() == objects,
           f.path() << ": " << object_views.size() << " per-object view counts for " << objects << " objects");
  VG_CHECK(std::all_of(object_views.begin(), object_views.end(), [](std::int64_t v) { return v >= 1; }),
           f.path() << ": every per-object view count must be >= 1");
  if (std::all_of(object_views.begin(), object_views.end(), [&](std::int64_t v) { return v == views_per_object; }))
    return;
  h5::DatasetOptions small;
  small.chunk_rows = 1024;
  f.create_dataset("object_views", h5::DType::kInt64, {}, small).append(object_views);
}

std::vector<std::int64_t> read_object_views(const h5::File& f, std::size_t objects) {
  if (!f.has_dataset("object_views")) return {};
  std::vector<std::int64_t> v = f.dataset("object_views").read_all<std::int64_t>();
  VG_CHECK(v.size() == objects,
           f.path() << ": object_views has " << v.size() << " entries for " << objects << " objects");
  return v;
}

void check_same_object_views(const std::string& path, const std::vector<std::string>& names,
                             const std::vector<std::int64_t>& file_views, std::int64_t file_views_per_object,
                             const std::vector<std::int64_t>& run_views, std::int64_t run_views_per_object,
                             const std::string& fix) {
  const std::vector<std::int64_t> a = expand_object_views(file_views, file_views_per_object, names.size());
  const std::vector<std::int64_t> b = expand_object_views(run_views, run_views_per_object, names.size());
  for (size_t i = 0; i < names.size(); ++i)
    VG_CHECK(a[i] == b[i], path << ": object " << i << " (" << names[i] << ") has " << a[i]
                                << " views in the file, this run gives it " << b[i] << fix);
}

}  // namespace voxgrasp
