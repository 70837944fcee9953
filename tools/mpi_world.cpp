// MPI for `datagen --mpi` and `train --mpi`; see mpi_world.h. VOXGRASP_WITH_MPI is defined for this file alone
// when CMake found MPI (tools/CMakeLists.txt).
#include "tools/mpi_world.h"

#include <algorithm>
#include <cstdlib>

#include "core/error.h"

#if VOXGRASP_WITH_MPI
#include <mpi.h>
#endif

namespace voxgrasp::tools {

int launcher_world_size(std::string* source) {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    const char* v = std::getenv(name);
    if (v && std::atoi(v) >= 1) {
      if (source) *source = name;
      return std::atoi(v);
    }
  }
  if (source) source->clear();
  return 1;
}

int launcher_local_size() {
  for (const char* name : {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS", "SLURM_NTASKS_PER_NODE"}) {
    const char* v = std::getenv(name);
    if (v && std::atoi(v) >= 1) return std::atoi(v);
  }
  return 1;
}

#if VOXGRASP_WITH_MPI

bool mpi_built_in() { return true; }

std::string mpi_library_version() {
  char text[MPI_MAX_LIBRARY_VERSION_STRING];
  int length = 0;
  MPI_Get_library_version(text, &length);
  std::string s(text, static_cast<size_t>(length));
  const size_t cut = s.find_first_of(",\n");
  return cut == std::string::npos ? s : s.substr(0, cut);
}

MpiSession::MpiSession() {
  int initialized = 0;
  MPI_Initialized(&initialized);
  VG_CHECK(!initialized, "MpiSession: MPI is already initialized (one session per process)");
  MPI_Init(nullptr, nullptr);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

std::vector<bool> MpiSession::all_ok(bool ok) const {
  const int mine = ok ? 1 : 0;
  std::vector<int> flags(static_cast<size_t>(size_), 0);
  MPI_Allgather(&mine, 1, MPI_INT, flags.data(), 1, MPI_INT, MPI_COMM_WORLD);
  return std::vector<bool>(flags.begin(), flags.end());
}

void MpiSession::abort(int code) const {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);  // MPI_Abort does not return; this keeps [[noreturn]] true
}

namespace {

// values[0, n) summed onto rank 0, then broadcast: every rank the same bits. MPI counts are
// ints, so long arrays go in chunks.
template <typename T>
void reduce_then_broadcast(T* values, std::size_t n, MPI_Datatype type, int rank) {
  constexpr std::size_t kChunk = std::size_t{1} << 28;
  std::vector<T> total;
  for (std::size_t at = 0; at < n; at += kChunk) {
    const int count = static_cast<int>(std::min(kChunk, n - at));
    if (rank == 0) {
      total.resize(static_cast<std::size_t>(count));
      MPI_Reduce(values + at, total.data(), count, type, MPI_SUM, 0, MPI_COMM_WORLD);
      std::copy(total.begin(), total.end(), values + at);
    } else {
      MPI_Reduce(values + at, nullptr, count, type, MPI_SUM, 0, MPI_COMM_WORLD);
    }
    MPI_Bcast(values + at, count, type, 0, MPI_COMM_WORLD);
  }
}

}  // namespace

void MpiReplicas::sum(float* values, std::size_t n) const { reduce_then_broadcast(values, n, MPI_FLOAT, rank_); }
void MpiReplicas::sum(double* values, std::size_t n) const { reduce_then_broadcast(values, n, MPI_DOUBLE, rank_); }

void MpiReplicas::agree(const std::string& error) const {
  const int mine = error.empty() ? size_ : rank_;
  int first = size_;  // the lowest failed rank, size_ when none failed
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (first == size_) return;
  if (first == rank_)
    throw ReplicaFailure("rank " + std::to_string(rank_) + " of " + std::to_string(size_) + ": " + error, false);
  throw ReplicaFailure("rank " + std::to_string(first) + " failed", true);
}

#else

bool mpi_built_in() { return false; }

std::string mpi_library_version() { return "not built in"; }

MpiSession::MpiSession() {
  VG_FAIL(
      "--mpi: MPI is not built in (configure with Debian's libopenmpi-dev installed, as scripts/setup.sh does); "
      "without it run one process per shard with --shard I/N and join them with `voxgrasp datagen merge`");
}

MpiSession::~MpiSession() = default;

std::vector<bool> MpiSession::all_ok(bool ok) const { return {ok}; }

void MpiSession::abort(int code) const { std::_Exit(code); }

// Never constructed without MPI (MpiSession throws first).
void MpiReplicas::sum(float*, std::size_t) const {}
void MpiReplicas::sum(double*, std::size_t) const {}
void MpiReplicas::agree(const std::string& error) const {
  if (!error.empty()) throw ReplicaFailure(error, false);
}

#endif

}  // namespace voxgrasp::tools
