// `gaitcmp compare` on the two shared Plug-in Gait trials (two subjects), whole and stage by stage:
// read, angles, events (and cycles), alignment (and metrics), tables, plots, HTML; and the
// comparison of sets of trials (--vs, --model file: 30 variables, pooled cycles, SPM{t} of each,
// GPS). Each stage reports throughput (frames/s of the trials together, or MB/s for reading).
// Run: build/bench/bench_compare [--benchmark_filter=...]; GAITCMP_SHARED_DATA overrides the data folder.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <unistd.h>

#include "gaitcmp/c3d.hpp"
#include "gaitcmp/compare.hpp"
#include "gaitcmp/cycles.hpp"
#include "gaitcmp/gps.hpp"
#include "gaitcmp/markerset.hpp"
#include "gaitcmp/report.hpp"
#include "bench_main.hpp"

namespace {

namespace fs = std::filesystem;
using namespace gaitcmp;

std::optional<std::pair<fs::path, fs::path>> trials() {
    fs::path root = GAITCMP_SHARED_DATA_DEFAULT;
    if (const char* env = std::getenv("GAITCMP_SHARED_DATA"); env && *env) root = env;
    const fs::path a = root / "c3d/pig/PiG_Motion-FlatFoot-Full.c3d", b = root / "c3d/pig/PiG_Motion-FlatFoot-One.c3d";
    if (!fs::exists(a) || !fs::exists(b)) return std::nullopt;
    return std::pair{a, b};
}

struct Inputs {
    Trial ta, tb;
    MarkerSet ms;
    Recording a, b;
    Comparison cmp;
    ReportContext ctx;
    double frames = 0, bytes = 0;
};

const Inputs* inputs() {
    static std::optional<Inputs> in;
    static bool tried = false;
    if (!tried) {
        tried = true;
        const auto t = trials();
        if (!t) return nullptr;
        in.emplace();
        in->ta = read_c3d(t->first);
        in->tb = read_c3d(t->second);
        in->ms = load_markerset("paper");
        in->a = prepare_recording(in->ta, in->ms, {});
        in->b = prepare_recording(in->tb, in->ms, {});
        in->cmp = compare_recordings(in->a, in->b);
        in->ctx.command_line = "bench";
        in->ctx.markerset = "paper";
        in->frames = static_cast<double>(in->ta.frame_count + in->tb.frame_count);
        in->bytes = static_cast<double>(fs::file_size(t->first) + fs::file_size(t->second));
    }
    return in ? &*in : nullptr;
}

#define NEED_INPUTS(state)                                                              \
    const Inputs* in = inputs();                                                        \
    if (!in) {                                                                          \
        state.SkipWithError("shared data not found (set GAITCMP_SHARED_DATA)");         \
        return;                                                                         \
    }

void frames_per_s(benchmark::State& state, double frames) {
    state.counters["frames/s"] = benchmark::Counter(frames, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Read(benchmark::State& state) {
    NEED_INPUTS(state);
    const auto t = trials();
    for (auto _ : state) {
        Trial a = read_c3d(t->first), b = read_c3d(t->second);
        benchmark::DoNotOptimize(a.frame_count + b.frame_count);
    }
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * static_cast<std::int64_t>(in->bytes)));
    frames_per_s(state, in->frames);
}

void BM_Angles(benchmark::State& state) {
    NEED_INPUTS(state);
    for (auto _ : state) {
        auto a = compute_joint_angles(in->ta, in->ms), b = compute_joint_angles(in->tb, in->ms);
        benchmark::DoNotOptimize(a.values_deg.data());
        benchmark::DoNotOptimize(b.values_deg.data());
    }
    frames_per_s(state, in->frames);
}

void BM_EventsAndCycles(benchmark::State& state) {
    NEED_INPUTS(state);
    for (auto _ : state) {
        for (const Trial* t : {&in->ta, &in->tb}) {
            const GaitEvents e = gait_events(*t);
            const GaitCycles c = gait_cycles(*t, e);
            benchmark::DoNotOptimize(select_cycles(c, Side::Left, "middle", t->source).size());
        }
    }
    frames_per_s(state, in->frames);
}

void BM_Alignment(benchmark::State& state) {
    NEED_INPUTS(state);
    for (auto _ : state) benchmark::DoNotOptimize(compare_recordings(in->a, in->b).joints.size());
    frames_per_s(state, in->frames);
}

void BM_Tables(benchmark::State& state) {
    NEED_INPUTS(state);
    for (auto _ : state) {
        benchmark::DoNotOptimize(summary_json(in->a, in->b, in->cmp, in->ctx).dump(2).size());
        benchmark::DoNotOptimize(differences_csv(in->cmp).size());
        benchmark::DoNotOptimize(tables_markdown(in->a, in->b, in->cmp).size());
        benchmark::DoNotOptimize(tables_csv(in->cmp).size());
    }
    frames_per_s(state, in->frames);
}

struct Scratch {
    fs::path dir = fs::temp_directory_path() / ("gaitcmp-bench-" + std::to_string(::getpid()));
    Scratch() { fs::create_directories(dir); }
    ~Scratch() {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
};

void BM_Plots(benchmark::State& state) {
    NEED_INPUTS(state);
    Scratch s;
    std::size_t n = 0;
    for (auto _ : state) n = write_figures(s.dir, in->a, in->b, in->cmp).size();
    state.counters["figures"] = static_cast<double>(n);
    frames_per_s(state, in->frames);
}

void BM_Html(benchmark::State& state) {
    NEED_INPUTS(state);
    Scratch s;
    const auto figs = write_figures(s.dir, in->a, in->b, in->cmp);
    for (auto _ : state) benchmark::DoNotOptimize(report_html(in->a, in->b, in->cmp, in->ctx, figs).size());
    frames_per_s(state, in->frames);
}

// The whole command: read, angles, events, alignment, every output file, into a staged folder.
void BM_Compare(benchmark::State& state) {
    NEED_INPUTS(state);
    const bool plots = state.range(0) != 0;
    const auto t = trials();
    Scratch s;
    for (auto _ : state) {
        const Trial ta = read_c3d(t->first), tb = read_c3d(t->second);
        const MarkerSet ms = load_markerset("paper");
        const Recording a = prepare_recording(ta, ms, {}), b = prepare_recording(tb, ms, {});
        const Comparison cmp = compare_recordings(a, b);
        write_compare_outputs(s.dir / "out", a, b, cmp, in->ctx, plots);
    }
    state.SetLabel(plots ? "with plots" : "--no-plots");
    frames_per_s(state, in->frames);
}

// compare_conditions on the stored Plug-in Gait outputs: Full + Motion3_FF (4 left, 5 right
// cycles) against One (2 left, 1 right): 30 variables, 15 of them with SPM{t}, and the GPS.
void BM_CompareSets(benchmark::State& state) {
    NEED_INPUTS(state);
    fs::path root = GAITCMP_SHARED_DATA_DEFAULT;
    if (const char* env = std::getenv("GAITCMP_SHARED_DATA"); env && *env) root = env;
    const fs::path m3 = root / "c3d/pig/PiG_Motion3_FF.c3d", norm = root / "normative/schwartz2008.json";
    if (!fs::exists(m3) || !fs::exists(norm)) {
        state.SkipWithError("PiG_Motion3_FF.c3d or schwartz2008.json not found");
        return;
    }
    const Trial t3 = read_c3d(m3);
    RecordingOptions ro;
    ro.model = AngleModel::File;
    ro.cycle = CycleChoice(CycleChoice::Kind::All);
    const std::vector<Recording> a = {prepare_recording(in->ta, in->ms, ro), prepare_recording(t3, in->ms, ro)};
    const std::vector<Recording> b = {prepare_recording(in->tb, in->ms, ro)};
    CompareOptions co;
    co.normative = std::make_shared<NormativeData>(load_normative(norm.string()));
    std::size_t tested = 0;
    for (auto _ : state) {
        const Comparison cmp = compare_conditions(a, b, co);
        tested = 0;
        for (const auto& j : cmp.joints) tested += j.spm ? 1 : 0;
        benchmark::DoNotOptimize(cmp.gps);
    }
    state.counters["variables/s"] = benchmark::Counter(30.0, benchmark::Counter::kIsIterationInvariantRate);
    state.counters["spm_tests"] = static_cast<double>(tested);
    frames_per_s(state, in->frames + static_cast<double>(t3.frame_count));
}

BENCHMARK(BM_Read)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CompareSets)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Angles)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EventsAndCycles)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Alignment)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Tables)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Plots)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_Html)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Compare)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Compare)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace

int main(int argc, char** argv) {
    return gaitcmp::bench::run_benchmarks(argc, argv,
                                          "gaitcmp compare on the two shared PiG trials: whole (with and without plots) and per stage");
}
