// The data-parallel replicas of one training computation: processes that hold the same model and
// each compute one slice of every batch (MPI ranks under `train --mpi`). What they share goes
// through sums: the parameter gradients after each batch, and batch norm's statistics, so that
// batch norm normalises over the whole batch as one process would (a synchronised batch norm).
// One process alone needs no Replicas object: code takes a nullable `const Replicas*`.
#pragma once

#include <cstddef>
#include <exception>
#include <string>
#include <utility>

namespace voxgrasp {

class Replicas {
 public:
  virtual ~Replicas() = default;
  virtual int rank() const = 0;  // 0 .. size()-1; rank 0 writes the files
  virtual int size() const = 0;
  // Element-wise sum over every replica's values[0, n), in place; a collective (every replica
  // calls it with the same n). Every replica gets the same bits.
  virtual void sum(float* values, std::size_t n) const = 0;
  virtual void sum(double* values, std::size_t n) const = 0;
  // A collective that makes one replica's failure everyone's: with an empty `error` on every
  // replica it returns; otherwise it throws on every replica, ReplicaFailure there (with
  // `error`, prefixed by the rank) on the replicas that failed, a quiet ReplicaFailure on the
  // others (the failing replicas print the reason).
  virtual void agree(const std::string& error) const = 0;
};

// Thrown by Replicas::agree. quiet(): another replica failed and reports it; this one exits
// with a non-zero status without a message of its own.
class ReplicaFailure : public std::exception {
 public:
  ReplicaFailure(std::string message, bool quiet) : message_(std::move(message)), quiet_(quiet) {}
  const char* what() const noexcept override { return message_.c_str(); }
  bool quiet() const { return quiet_; }

 private:
  std::string message_;
  bool quiet_;
};

// Runs `work` on the replicas where `here` is true, then Replicas::agree: a failure in `work`
// ends every replica (ReplicaFailure) instead of leaving the others waiting in their next
// collective. Without replicas (null) it just runs `work`.
template <typename Work>
void run_then_agree(const Replicas* replicas, bool here, Work&& work) {
  if (!replicas) {
    work();
    return;
  }
  std::string error;
  if (here) {
    try {
      work();
    } catch (const std::exception& e) {
      error = e.what();
      if (error.empty()) error = "failed";
    }
  }
  replicas->agree(error);
}

}  // namespace voxgrasp
