// SPM{t} for a whole comparison: 30 variables, 20 cycles per condition, 101 nodes (the issue's
// budget: < 20 ms for all 30). Reports variables/s; the time per iteration is the 30 tests.
// Run: build/bench/bench_spm
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "bench_main.hpp"
#include "gaitcmp/spm.hpp"

namespace {

using namespace gaitcmp;

constexpr int kVariables = 30, kCycles = 20, kNodes = 101;

// Gait-like curves: a smooth mean (two harmonics) plus smooth cycle-to-cycle variation, B shifted.
Eigen::MatrixXd curves(std::mt19937_64& rng, double shift) {
    std::normal_distribution<double> n01;
    Eigen::MatrixXd y(kCycles, kNodes);
    for (int c = 0; c < kCycles; ++c) {
        const double a1 = n01(rng), a2 = n01(rng), ph = n01(rng);
        for (int j = 0; j < kNodes; ++j) {
            const double x = 2.0 * std::numbers::pi * j / (kNodes - 1);
            y(c, j) = 30 * std::sin(x) + 10 * std::cos(2 * x) + 3 * a1 * std::sin(x + ph) + 2 * a2 * std::cos(3 * x) + shift * std::sin(x / 2);
        }
    }
    return y;
}

struct Data {
    std::vector<Eigen::MatrixXd> a, b;
    Data() {
        std::mt19937_64 rng(42);
        for (int v = 0; v < kVariables; ++v) {
            a.push_back(curves(rng, 0.0));
            b.push_back(curves(rng, v % 3 == 0 ? 4.0 : 0.0));
        }
    }
};

void BM_Spm30Variables20Cycles(benchmark::State& state) {
    static const Data data;
    std::size_t clusters = 0;
    for (auto _ : state) {
        for (int v = 0; v < kVariables; ++v) {
            const SpmResult r = spm_ttest2(data.a[v], data.b[v]);
            clusters += r.clusters.size();
            benchmark::DoNotOptimize(r.t_critical);
        }
    }
    state.counters["variables/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * kVariables, benchmark::Counter::kIsRate);
    state.counters["clusters/iter"] = static_cast<double>(clusters) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_Spm30Variables20Cycles)->Unit(benchmark::kMillisecond);

void BM_SpmPaired30Variables20Cycles(benchmark::State& state) {
    static const Data data;
    for (auto _ : state)
        for (int v = 0; v < kVariables; ++v) benchmark::DoNotOptimize(spm_ttest_paired(data.a[v], data.b[v]).t_critical);
    state.counters["variables/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * kVariables, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SpmPaired30Variables20Cycles)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
    return gaitcmp::bench::run_benchmarks(argc, argv, "SPM{t} (two-sample with ReML df, paired) of 30 variables x 20 cycles per condition x 101 nodes");
}
