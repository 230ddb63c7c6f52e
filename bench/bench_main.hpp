#pragma once
// The main() every benchmark program shares: Google Benchmark with a "measures" line in its
// context, so each run prints what it measured beside the machine it ran on.
#include <benchmark/benchmark.h>

namespace gaitcmp::bench {

inline int run_benchmarks(int argc, char** argv, const char* measures) {
    benchmark::Initialize(&argc, argv);
    benchmark::AddCustomContext("measures", measures);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}

}  // namespace gaitcmp::bench
