// MPI for `datagen --mpi` and `train --mpi`: the one place the command line talks to MPI (its headers stay inside
// mpi_world.cpp). Built in when CMake finds MPI (find_package(MPI COMPONENTS CXX), Debian's
// libopenmpi-dev); otherwise mpi_built_in() is false and MpiSession throws "MPI is not built in".
#pragma once

#include <string>
#include <vector>

#include "core/replicas.h"

namespace voxgrasp::tools {

// True when this binary was built with MPI.
bool mpi_built_in();
// "Open MPI v4.1.4, ..." (MPI_Get_library_version) or "not built in".
std::string mpi_library_version();

// The number of processes an MPI launcher started beside this one, read from its environment
// (OMPI_COMM_WORLD_SIZE of Open MPI's mpirun, PMI_SIZE of Slurm's srun and MPICH's launchers):
// 1 when none is found. `source` gets the variable's name.
int launcher_world_size(std::string* source = nullptr);
// The processes the launcher started on this machine (OMPI_COMM_WORLD_LOCAL_SIZE,
// MPI_LOCALNRANKS, SLURM_NTASKS_PER_NODE): 1 when none is found.
int launcher_local_size();

// MPI_Init on construction, MPI_Finalize on destruction; one per process.
class MpiSession {
 public:
  MpiSession();  // throws "--mpi: MPI is not built in ..." without MPI
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  // Every rank's `ok`, indexed by rank (a collective: every rank must call it; also a barrier).
  std::vector<bool> all_ok(bool ok) const;
  // Ends every rank of the job now (MPI_Abort) with `code`: for a failure on one rank while the
  // others may wait in a collective.
  [[noreturn]] void abort(int code) const;

 private:
  int rank_ = 0;
  int size_ = 1;
};

// The ranks of MPI_COMM_WORLD as data-parallel replicas (core/replicas.h): sums are a reduce to
// rank 0 and a broadcast, so every rank gets the same bits.
class MpiReplicas : public Replicas {
 public:
  explicit MpiReplicas(const MpiSession& session) : rank_(session.rank()), size_(session.size()) {}
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void sum(float* values, std::size_t n) const override;
  void sum(double* values, std::size_t n) const override;
  void agree(const std::string& error) const override;

 private:
  int rank_, size_;
};

}  // namespace voxgrasp::tools
