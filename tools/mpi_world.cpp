// MPI for `datagen --mpi`; see mpi_world.h. VOXGRASP_WITH_MPI is defined for this file alone
// when CMake found MPI (tools/CMakeLists.txt).
#include "tools/mpi_world.h"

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

#endif

}  // namespace voxgrasp::tools
