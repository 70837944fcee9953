// The batch loop of the datagen jobs: items (views) [first, total) are computed in parallel,
// `batch` at a time, and handed on in item order on the calling thread, so the rows a job writes
// come in item order whatever the thread count.
#pragma once

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

#include "core/error.h"

namespace voxgrasp {

struct ItemBatches {
  const char* job = "";     // "datagen grasps": prefixes a fatal error
  std::int64_t first = 0;   // first item to compute
  std::int64_t total = 0;   // one past the last item
  std::int64_t batch = 1;   // items per parallel batch
  int threads = 1;          // OpenMP threads per batch
};

// A `limit` for run_item_batches: the end of the batch starting at `begin` when no more items than
// max_items (−1: no limit) may be written and `written` already are (more would be computed and
// thrown away).
inline std::int64_t end_within_max_items(std::int64_t begin, std::int64_t max_items, std::int64_t written,
                                         std::int64_t total) {
  return max_items < 0 ? total : begin + std::max<std::int64_t>(0, max_items - written);
}

// make(g) → Item runs on the batch's threads. A std::exception it throws is fatal: rethrown after
// its batch as "<job>: view <g>: <message>", before any later item is taken. limit(begin) caps the
// end of the batch starting at `begin` (items past it would be thrown away; a batch capped to
// nothing ends the loop). take(g, item) runs on the calling thread in item order and returns false
// to stop the loop after item g. after_batch(end) runs after each batch that did not stop.
// Returns the most threads a batch used (0 when none ran).
template <typename Item, typename Make, typename Limit, typename Take, typename AfterBatch>
int run_item_batches(const ItemBatches& b, Make make, Limit limit, Take take, AfterBatch after_batch) {
  int threads_used = 0;
  for (std::int64_t begin = b.first; begin < b.total;) {
    const std::int64_t end = std::min({b.total, begin + b.batch, limit(begin)});
    if (end <= begin) break;
    std::vector<Item> items(static_cast<size_t>(end - begin));
    std::vector<std::string> errors(items.size());
    int team = 1;
#pragma omp parallel for schedule(dynamic, 1) num_threads(b.threads)
    for (std::int64_t g = begin; g < end; ++g) {
      if (g == begin) team = omp_get_num_threads();
      const size_t k = static_cast<size_t>(g - begin);
      try {
        items[k] = make(g);
      } catch (const std::exception& e) {
        errors[k] = e.what();
      }
    }
    threads_used = std::max(threads_used, team);
    for (size_t k = 0; k < items.size(); ++k) {
      const std::int64_t g = begin + static_cast<std::int64_t>(k);
      VG_CHECK(errors[k].empty(), b.job << ": view " << g << ": " << errors[k]);
      if (!take(g, items[k])) return threads_used;
    }
    after_batch(end);
    begin = end;
  }
  return threads_used;
}

}  // namespace voxgrasp
