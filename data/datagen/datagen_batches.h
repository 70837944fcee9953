// The batch loop of the datagen jobs: items (views) [first, total) are computed in parallel,
// `batch` at a time, and handed on in item order on the calling thread, so the rows a job writes
// come in item order whatever the thread count. run_view_job is the whole loop of one job (thread
// and batch counts, progress, skipped views, max_items); run_item_batches is its parallel core.
#pragma once

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "data/datagen/scene_objects.h"
#include "data/datagen/shards.h"
#include "data/datagen/view_layout.h"
#include "data/datagen/view_pipeline.h"

namespace voxgrasp {

struct ItemBatches {
  const char* job = "";    // "datagen grasps": prefixes a fatal error
  std::int64_t first = 0;  // first item to compute
  std::int64_t total = 0;  // one past the last item
  std::int64_t batch = 1;  // items per parallel batch
  int threads = 1;         // OpenMP threads per batch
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
    ParallelErrors errors(items.size());
    int team = 1;
#pragma omp parallel for schedule(dynamic, 1) num_threads(b.threads)
    for (std::int64_t g = begin; g < end; ++g) {
      if (g == begin) team = omp_get_num_threads();
      const size_t k = static_cast<size_t>(g - begin);
      errors.run(k, [&] { items[k] = make(g); });
    }
    threads_used = std::max(threads_used, team);
    for (size_t k = 0; k < items.size(); ++k) {
      const std::int64_t g = begin + static_cast<std::int64_t>(k);
      VG_CHECK(!errors.failed(k), b.job << ": view " << g << ": " << errors.message(k));
      if (!take(g, items[k])) return threads_used;
    }
    after_batch(end);
    begin = end;
  }
  return threads_used;
}

// Each object's scale: mesh_scales when given (objects.sources), else mesh_scale for all.
template <typename JobOptions>
std::vector<double> object_scales(const JobOptions& o) {
  return o.mesh_scales.empty() ? std::vector<double>(o.mesh_paths.size(), o.mesh_scale) : o.mesh_scales;
}

// Each object's view count: object_views when given (objects.sources' views_per_object), else
// views_per_object for all.
template <typename JobOptions>
std::vector<std::int64_t> object_view_counts(const JobOptions& o) {
  return o.object_views.empty() ? std::vector<std::int64_t>(o.mesh_paths.size(), o.views_per_object) : o.object_views;
}

// Each object's source name: mesh_sources when given, else the name of the mesh's folder
// ("primitives" for the jobs' generated objects).
template <typename JobOptions>
std::vector<std::string> object_sources(const JobOptions& o) {
  if (!o.mesh_sources.empty()) return o.mesh_sources;
  std::vector<std::string> out;
  for (const std::string& p : o.mesh_paths) out.push_back(std::filesystem::path(p).parent_path().filename().string());
  return out;
}

// The first problem of the options both datagen jobs share ("" when there is none), in the order
// they are reported: out_path, mesh_paths, mesh_scale, views_per_object, object_views, max_items, batch_size,
// threads, shard, then the view pipeline's scene, noise, render and perception options.
template <typename JobOptions>
std::string view_job_options_problem(const JobOptions& o) {
  std::ostringstream os;
  std::string sub;
  if (o.out_path.empty()) os << "out_path is empty";
  else if (o.mesh_paths.empty()) os << "no meshes";
  else if (!(o.mesh_scale > 0.0)) os << "mesh_scale must be > 0 (got " << o.mesh_scale << ")";
  else if (!o.mesh_scales.empty() && o.mesh_scales.size() != o.mesh_paths.size())
    os << o.mesh_scales.size() << " mesh_scales for " << o.mesh_paths.size() << " meshes";
  else if (std::any_of(o.mesh_scales.begin(), o.mesh_scales.end(), [](double s) { return !(s > 0.0); }))
    os << "every mesh_scales entry must be > 0";
  else if (!o.mesh_sources.empty() && o.mesh_sources.size() != o.mesh_paths.size())
    os << o.mesh_sources.size() << " mesh_sources for " << o.mesh_paths.size() << " meshes";
  else if (o.views_per_object < 1) os << "views_per_object must be >= 1 (got " << o.views_per_object << ")";
  else if (!o.object_views.empty() && o.object_views.size() != o.mesh_paths.size())
    os << o.object_views.size() << " object_views for " << o.mesh_paths.size() << " meshes";
  else if (std::any_of(o.object_views.begin(), o.object_views.end(), [](std::int64_t v) { return v < 1; }))
    os << "every object_views entry must be >= 1";
  else if (o.max_items < -1) os << "max_items must be -1 (all) or >= 0 (got " << o.max_items << ")";
  else if (o.batch_size < 0) os << "batch_size must be >= 0 (got " << o.batch_size << ")";
  else if (o.threads < 0) os << "threads must be >= 0 (got " << o.threads << ")";
  else if (!o.shard.problem().empty()) os << o.shard.problem();
  else if (!view_options_valid(o.scene, o.noise, o.render, o.perception, &sub)) os << sub;
  return os.str();
}

// What differs between the loops of the two datagen jobs.
struct ViewJob {
  const char* name = "";     // "datagen grasps": the progress label and error prefix
  int batch_per_thread = 4;  // views per batch and thread when the options' batch_size is 0
  bool with_sim = false;     // load the simulator's collision meshes with the objects
};

// One job's loop over views [summary->start_item, summary->end_item), item g a view of object
// layout.object_of(g) (view_layout.h); the progress counts the job's (or its shard's) items
// [summary->first_item, summary->end_item). `JobOptions` has the fields both jobs' options share
// (mesh_paths, mesh_scale, render, scene, threads, batch_size, max_items, progress); `Summary` the counters both
// summaries share (first_item, start_item, end_item, attempted, written, skipped, first_skip_reason, threads_used);
// `Item` has `bool skipped` and `std::string reason`.
//   The objects of the views still to do are loaded first, in parallel (load_scene_objects);
//   make(object, m, g) → Item computes view g of object m on a batch's threads (an exception is fatal, see
//   run_item_batches); write(item) stores a view that was not skipped, on the calling thread, in
//   view order; status() is the progress line's text ("1200 grasps, 3 skipped"), drawn a last
//   time when the loop ends.
template <typename Item, typename JobOptions, typename Summary, typename Make, typename Write, typename Status>
void run_view_job(const ViewJob& job, const JobOptions& o, const ViewLayout& layout, Summary* summary, Make make,
                  Write write, Status status) {
  const int threads = o.threads > 0 ? o.threads : omp_get_max_threads();
  const int batch = o.batch_size > 0 ? o.batch_size : job.batch_per_thread * threads;
  std::unique_ptr<Progress> progress;
  const std::int64_t first = summary->first_item;
  if (o.progress) {
    progress = std::make_unique<Progress>(job.name, summary->end_item - first, o.progress);
    progress->resume_from(summary->start_item - first);
  }
  std::int64_t first_object = 0, end_object = 0;
  layout.objects_of(summary->start_item, summary->end_item, &first_object, &end_object);
  const std::vector<SceneObject> objects = load_scene_objects(
      o.mesh_paths, object_scales(o), o.render, o.scene, job.with_sim, first_object, threads, job.name, end_object);
  const auto limit = [&](std::int64_t begin) {
    return end_within_max_items(begin, o.max_items, summary->written, summary->end_item);
  };
  const auto take = [&](std::int64_t, const Item& item) {
    ++summary->attempted;
    if (item.skipped) {
      ++summary->skipped;
      if (summary->first_skip_reason.empty()) summary->first_skip_reason = item.reason;
    } else {
      write(item);
      ++summary->written;
    }
    return o.max_items < 0 || summary->written < o.max_items;
  };
  const auto after_batch = [&](std::int64_t end) {
    if (progress && end < summary->end_item) progress->update(end - first, status());  // finish() draws the last line
  };
  const auto make_view_item = [&](std::int64_t g) {
    const std::int64_t m = layout.object_of(g);
    return make(objects[static_cast<size_t>(m)], m, g);
  };
  const ItemBatches batches{job.name, summary->start_item, summary->end_item, batch, threads};
  summary->threads_used = run_item_batches<Item>(batches, make_view_item, limit, take, after_batch);
  if (progress) {
    progress->update(summary->start_item + summary->attempted - first, status());
    progress->finish();
  }
}

}  // namespace voxgrasp
