// Angle throughput: the six joints of the paper preset on a 100 000-frame synthetic trial.
// Reports angle-frames per second (frames x angles); the target is > 10 million on one core.
#include <benchmark/benchmark.h>

#include "gaitcmp/angles.hpp"
#include "gaitcmp/markerset.hpp"
#include "gaitcmp/synth.hpp"
#include "bench_main.hpp"

static void BM_JointAngles100kFrames(benchmark::State& state) {
    gaitcmp::SynthOptions o;
    o.frames = 100000;
    const gaitcmp::SynthResult r = gaitcmp::synthesize_gait(o);
    const gaitcmp::MarkerSet ms = gaitcmp::load_markerset("paper");
    std::size_t angles = 0;
    for (auto _ : state) {
        const gaitcmp::JointAngles a = gaitcmp::compute_joint_angles(r.trial, ms);
        benchmark::DoNotOptimize(a.values_deg.data());
        angles = a.names.size();
    }
    state.counters["angle_frames_per_s"] =
        benchmark::Counter(static_cast<double>(state.iterations() * o.frames * angles), benchmark::Counter::kIsRate);
    state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations() * o.frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_JointAngles100kFrames)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
    return gaitcmp::bench::run_benchmarks(argc, argv,
                                          "six paper-preset joint angles on a 100 000-frame synthetic trial: angle-frames/s and frames/s");
}
