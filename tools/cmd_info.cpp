// `voxgrasp info`: version, build settings (MPI included) and the thread count the numeric code will use.
#include <omp.h>
#include <CLI/CLI.hpp>

#include <cstdio>

#include "core/version.h"
#include "tools/commands.h"
#include "tools/mpi_world.h"

namespace voxgrasp::tools {

void setup_info(CLI::App& app) {
  auto* cmd = app.add_subcommand("info", "Print the version, build settings and thread count");
  cmd->callback([] {
    std::printf("voxgrasp %s\n", voxgrasp::version());
    std::printf("threads (OpenMP, honours OMP_NUM_THREADS): %d\n", omp_get_max_threads());
#ifdef __AVX2__
    std::printf("simd: AVX2%s\n",
#ifdef __FMA__
                " + FMA"
#else
                ""
#endif
    );
#else
    std::printf("simd: baseline (configure with VOXGRASP_NATIVE=ON for -march=native)\n");
#endif
#ifdef NDEBUG
    std::printf("build: release\n");
#else
    std::printf("build: debug\n");
#endif
    std::printf("mpi: %s\n", mpi_built_in()
                                 ? (mpi_library_version() + " (datagen --mpi, train --mpi)").c_str()
                                 : "not built in (datagen --shard works; datagen --mpi and train --mpi do not)");
  });
}

}  // namespace voxgrasp::tools
