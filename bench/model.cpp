// Plug-in Gait dynamic model throughput: the shared PiG_Motion-FlatFoot-One trial (255 frames)
// repeated to about 100 000 frames, all ten angles and six joint centres per frame, one core.
// Reports frames per second; the target is >= 1 million.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "bench_main.hpp"
#include "gaitcmp/c3d.hpp"
#include "gaitcmp/model.hpp"

namespace {

std::filesystem::path shared_file(const char* relative) {
    const char* env = std::getenv("GAITCMP_SHARED_DATA");
    return std::filesystem::path(env ? env : GAITCMP_SHARED_DATA_DEFAULT) / "c3d" / relative;
}

// The trial's markers, repeated `copies` times end to end (the PROCESSING group kept).
gaitcmp::Trial repeated(const gaitcmp::Trial& t, std::size_t copies) {
    gaitcmp::Trial r;
    r.source = t.source;
    r.point_rate_hz = t.point_rate_hz;
    r.first_frame = 1;
    r.frame_count = t.frame_count * copies;
    r.parameters = t.parameters;
    static const char* const labels[] = {"LASI", "RASI", "LPSI", "RPSI", "LTHI", "LKNE", "LTIB", "LANK", "LHEE", "LTOE",
                                         "RTHI", "RKNE", "RTIB", "RANK", "RHEE", "RTOE"};
    for (const char* l : labels) r.point_labels.emplace_back(l);
    r.allocate_points();
    for (std::size_t m = 0; m < r.point_labels.size(); ++m) {
        const std::size_t src = *t.find_marker(r.point_labels[m]);
        for (std::size_t c = 0; c < copies; ++c)
            for (std::size_t f = 0; f < t.frame_count; ++f) {
                const std::size_t to = m * r.frame_count + c * t.frame_count + f, from = src * t.frame_count + f;
                for (int k = 0; k < 3; ++k) r.xyz[to * 3 + k] = t.xyz[from * 3 + k];
                r.valid[to] = t.valid[from];
            }
    }
    return r;
}

void BM_PigDynamic100kFrames(benchmark::State& state) {
    const auto path = shared_file("pig/PiG_Motion-FlatFoot-One.c3d");
    if (!std::filesystem::exists(path)) {
        state.SkipWithError("shared data not found (set GAITCMP_SHARED_DATA)");
        return;
    }
    const gaitcmp::Trial one = gaitcmp::read_c3d(path);
    const gaitcmp::Trial t = repeated(one, 100000 / one.frame_count + 1);
    gaitcmp::SubjectMeasurements s = gaitcmp::measurements_from_processing(t);
    s.set("MarkerDiameter", 16.0, "bench");
    gaitcmp::PigResult r;  // reused: the run measures the model, not the first touch of 40 MB of fresh pages
    for (auto _ : state) {
        gaitcmp::pig_dynamic(t, s, r);
        benchmark::DoNotOptimize(r.outputs.data());
    }
    state.counters["frames_per_s"] =
        benchmark::Counter(static_cast<double>(state.iterations() * t.frame_count), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PigDynamic100kFrames)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
    return gaitcmp::bench::run_benchmarks(argc, argv,
                                          "Plug-in Gait dynamic model (10 angles + 6 joint centres) on PiG_Motion-FlatFoot-One "
                                          "repeated to ~100 000 frames: frames/s on one core");
}
