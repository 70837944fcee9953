// Data-parallel replicas as threads of one process (core/replicas.h), for tests that need no MPI:
// ThreadReplicaGroup holds the shared state, replica(r) is rank r's view; run(n, f) runs f(r) on
// n threads. Sums accumulate in double in rank order, so every replica gets the same bits.
#pragma once

#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/replicas.h"

namespace voxgrasp::test {

class ThreadReplicaGroup {
 public:
  explicit ThreadReplicaGroup(int size) : size_(size) {
    for (int r = 0; r < size; ++r) replicas_.emplace_back(this, r);
  }

  const Replicas& replica(int rank) const { return replicas_[static_cast<size_t>(rank)]; }

  // Runs work(rank) on `size` threads and waits for them; the first exception is rethrown.
  void run(const std::function<void(int rank)>& work) {
    std::vector<std::thread> threads;
    std::vector<std::exception_ptr> errors(static_cast<size_t>(size_));
    for (int r = 0; r < size_; ++r)
      threads.emplace_back([&, r] {
        try {
          work(r);
        } catch (...) {
          errors[static_cast<size_t>(r)] = std::current_exception();
        }
      });
    for (auto& t : threads) t.join();
    for (auto& e : errors)
      if (e) std::rethrow_exception(e);
  }

 private:
  class Replica : public Replicas {
   public:
    Replica(ThreadReplicaGroup* group, int rank) : group_(group), rank_(rank) {}
    int rank() const override { return rank_; }
    int size() const override { return group_->size_; }
    void sum(float* values, std::size_t n) const override { group_->sum(rank_, values, n); }
    void sum(double* values, std::size_t n) const override { group_->sum(rank_, values, n); }
    void agree(const std::string& error) const override {
      double failed = error.empty() ? group_->size_ : rank_;  // the lowest failed rank wins
      std::vector<double> all(static_cast<size_t>(group_->size_), 0.0);
      all[static_cast<size_t>(rank_)] = failed;
      group_->sum(rank_, all.data(), all.size());
      int first = group_->size_;
      for (double v : all) first = std::min(first, static_cast<int>(v));
      if (first == group_->size_) return;
      if (first == rank_) throw ReplicaFailure("rank " + std::to_string(rank_) + ": " + error, false);
      throw ReplicaFailure("rank " + std::to_string(first) + " failed", true);
    }

   private:
    ThreadReplicaGroup* group_;
    int rank_;
  };

  // Every replica waits until all have arrived.
  void barrier() {
    std::unique_lock<std::mutex> lock(mutex_);
    const long gen = generation_;
    if (++arrived_ == size_) {
      arrived_ = 0;
      ++generation_;
      cv_.notify_all();
    } else {
      cv_.wait(lock, [&] { return generation_ != gen; });
    }
  }

  template <typename T>
  void sum(int rank, T* values, std::size_t n) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      parts_.resize(static_cast<size_t>(size_));
      parts_[static_cast<size_t>(rank)].assign(values, values + n);
    }
    barrier();
    for (std::size_t i = 0; i < n; ++i) {
      double s = 0;
      for (int r = 0; r < size_; ++r) s += parts_[static_cast<size_t>(r)][i];
      values[i] = static_cast<T>(s);
    }
    barrier();  // parts_ stays until everyone has read it
  }

  int size_;
  std::vector<Replica> replicas_;
  std::mutex mutex_;
  std::condition_variable cv_;
  int arrived_ = 0;
  long generation_ = 0;
  std::vector<std::vector<double>> parts_;
};

}  // namespace voxgrasp::test
