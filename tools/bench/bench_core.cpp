// Benchmarks of core/: filled in with the autodiff core.
#include <benchmark/benchmark.h>
