// The items of a datagen job; see view_layout.h.
#include "data/datagen/view_layout.h"

#include <algorithm>

#include "core/error.h"

namespace voxgrasp {

ViewLayout::ViewLayout(const std::vector<std::int64_t>& views) {
  first_.reserve(views.size() + 1);
  first_.push_back(0);
  for (size_t m = 0; m < views.size(); ++m) {
    VG_CHECK(views[m] >= 1, "object " << m << " has " << views[m] << " views (must be >= 1)");
    first_.push_back(first_.back() + views[m]);
  }
}

std::int64_t ViewLayout::object_of(std::int64_t item) const {
  VG_CHECK(item >= 0 && item < total(), "item " << item << " outside the job's " << total() << " items");
  return static_cast<std::int64_t>(std::upper_bound(first_.begin(), first_.end(), item) - first_.begin()) - 1;
}

void ViewLayout::objects_of(std::int64_t first_item, std::int64_t end_item, std::int64_t* first,
                            std::int64_t* end) const {
  if (first_item >= end_item) {
    *first = *end = 0;
    return;
  }
  *first = object_of(first_item);
  *end = object_of(end_item - 1) + 1;
}

}  // namespace voxgrasp
