// The items of a datagen job: object m owns the views [first_item(m), first_item(m) + views(m)),
// objects in index order, so item g is view g - first_item(m) of the object m whose range holds
// it. With one count V for every object this is g = m · V + view, the layout of before
// per-source counts (objects.sources' views_per_object). Each item keeps its own random stream
// Rng::stream(seed, g), and shards are contiguous item ranges (shards.h) whatever the counts.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace voxgrasp {

class ViewLayout {
 public:
  // views[m] >= 1 views of object m; throws naming the first object with fewer.
  explicit ViewLayout(const std::vector<std::int64_t>& views);

  std::int64_t objects() const { return static_cast<std::int64_t>(first_.size()) - 1; }
  std::int64_t total() const { return first_.back(); }  // items of the job
  std::int64_t first_item(std::int64_t object) const { return first_[static_cast<std::size_t>(object)]; }
  std::int64_t views(std::int64_t object) const { return first_item(object + 1) - first_item(object); }
  // The object item g (0 <= g < total()) belongs to.
  std::int64_t object_of(std::int64_t item) const;
  // The objects [first, end) that items [first_item, end_item) belong to (both 0 when empty).
  void objects_of(std::int64_t first_item, std::int64_t end_item, std::int64_t* first, std::int64_t* end) const;

 private:
  std::vector<std::int64_t> first_;  // [M + 1] first item of each object, then total()
};

}  // namespace voxgrasp
