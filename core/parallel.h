// The errors of a parallel loop: an exception may not leave an OpenMP region, so each item's
// std::exception is caught on its thread, kept as that item's message, and thrown again on the
// calling thread after the loop, first failed item first (the same error whatever the thread
// count). Item k's slot is written only by the thread that runs item k: no locking.
//
//   ParallelErrors errors(n);
//   #pragma omp parallel for
//   for (int k = 0; k < n; ++k) errors.run(k, [&] { work(k); });
//   errors.throw_first("benchmark: ");  // voxgrasp::Error "benchmark: <item's message>"
#pragma once

#include <cstddef>
#include <exception>
#include <string>
#include <vector>

#include "core/error.h"

namespace voxgrasp {

class ParallelErrors {
 public:
  explicit ParallelErrors(std::size_t items = 0) : messages_(items) {}

  // Runs work() for item k; a std::exception it throws becomes item k's message.
  template <typename Work>
  void run(std::size_t k, Work&& work) {
    run(k, work, [] { return std::string(); });
  }
  // The same, the message prefixed by context() (called only when work() threw), e.g.
  // "mdn planner, side grasp, object mug pose 0: ".
  template <typename Work, typename Context>
  void run(std::size_t k, Work&& work, Context&& context) {
    try {
      work();
    } catch (const std::exception& e) {
      messages_[k] = context() + e.what();
    }
  }

  // An item failed when it left a non-empty message.
  bool failed(std::size_t k) const { return !messages_[k].empty(); }
  const std::string& message(std::size_t k) const { return messages_[k]; }
  // Throws voxgrasp::Error "<prefix><message>" of the first failed item; nothing when none failed.
  void throw_first(const std::string& prefix) const {
    for (const std::string& m : messages_) VG_CHECK(m.empty(), prefix << m);
  }

 private:
  std::vector<std::string> messages_;  // [items], "" = no error
};

}  // namespace voxgrasp
