// C3D read throughput: MB/s and frames/s for a real Plug-in Gait trial and for a large
// generated file (200 markers x 100 000 frames + 16 analog channels x 10 samples per frame), each
// next to a plain read of the same bytes (the floor). bench/run.sh prints the ratios.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>

#include "gaitcmp/c3d.hpp"
#include "bench_main.hpp"

namespace {

std::filesystem::path shared_pig() {
    const char* env = std::getenv("GAITCMP_SHARED_DATA");
    const std::filesystem::path root = env && *env ? env : GAITCMP_SHARED_DATA_DEFAULT;
    return root / "c3d" / "pig" / "PiG_Motion-FlatFoot-Full.c3d";
}

// The large file, written once by gaitcmp's own writer into the temp folder.
std::filesystem::path large_file() {
    static const std::filesystem::path path = [] {
        const auto p = std::filesystem::temp_directory_path() / "gaitcmp-bench-200x100000.c3d";
        if (std::filesystem::exists(p)) return p;
        gaitcmp::Trial t;
        t.source = "bench";
        t.point_rate_hz = 100;
        t.frame_count = 100000;
        for (int m = 0; m < 200; ++m) t.point_labels.push_back(fmt::format("M{:03}", m));
        t.allocate_points();
        for (std::size_t k = 0; k < t.valid.size(); ++k) {
            t.valid[k] = (k % 97) != 0;  // ~1% gaps
            t.residual[k] = 0.5f;
            t.camera_mask[k] = 0x1F;
            for (int a = 0; a < 3; ++a) t.xyz[3 * k + a] = static_cast<float>((k * 7 + static_cast<std::size_t>(a) * 13) % 2000) * 0.5f;
        }
        t.analog_samples_per_frame = 10;
        t.analog_rate_hz = 1000;
        for (int c = 0; c < 16; ++c) t.analog_labels.push_back(fmt::format("A{}", c));
        t.analog.resize(16 * t.analog_sample_count());
        for (std::size_t k = 0; k < t.analog.size(); ++k) t.analog[k] = static_cast<float>(k % 1000) * 0.01f;
        gaitcmp::write_c3d(t, p);
        return p;
    }();
    return path;
}

std::vector<std::byte> slurp(const std::filesystem::path& p) {
    std::vector<std::byte> b(std::filesystem::file_size(p));
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(p.c_str(), "rb"), &std::fclose);
    if (!f || std::fread(b.data(), 1, b.size(), f.get()) != b.size()) throw std::runtime_error("cannot read " + p.string());
    return b;
}

void report(benchmark::State& state, std::size_t bytes, std::size_t frames) {
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
    state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations() * frames), benchmark::Counter::kIsRate);
    state.counters["file_MB"] = static_cast<double>(bytes) / 1e6;
}

// Whole read_c3d(path): open, one read, decode. Warm: memory freed by the previous iteration is
// reused, as when a program reads a series of trials. Cold: the allocator's cache of freed blocks is
// emptied between iterations, so every read gets fresh memory: what the first read in a new process
// pays in page faults.
void read_whole(benchmark::State& state, const std::filesystem::path& p, bool cold) {
    if (!std::filesystem::exists(p)) {
        state.SkipWithError(("missing " + p.string()).c_str());
        return;
    }
    std::size_t frames = 0;
    for (auto _ : state) {
        if (cold) {
            state.PauseTiming();
            gaitcmp::release_sample_memory();
            state.ResumeTiming();
        }
        gaitcmp::Trial t = gaitcmp::read_c3d(p);
        frames = t.frame_count;
        benchmark::DoNotOptimize(t.xyz.data());
    }
    report(state, std::filesystem::file_size(p), frames);
}
void read_file(benchmark::State& state, const std::filesystem::path& p) { read_whole(state, p, false); }
void read_file_cold(benchmark::State& state, const std::filesystem::path& p) { read_whole(state, p, true); }

// The floor: the same bytes copied from the page cache into one buffer (allocated and touched once,
// so no page faults are counted), nothing decoded.
void plain_read(benchmark::State& state, const std::filesystem::path& p) {
    if (!std::filesystem::exists(p)) {
        state.SkipWithError(("missing " + p.string()).c_str());
        return;
    }
    const std::size_t frames = gaitcmp::read_c3d(p).frame_count;
    auto buffer = slurp(p);
    for (auto _ : state) {
        std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(p.c_str(), "rb"), &std::fclose);
        if (!f || std::fread(buffer.data(), 1, buffer.size(), f.get()) != buffer.size()) state.SkipWithError("read failed");
        benchmark::DoNotOptimize(buffer.data());
    }
    report(state, std::filesystem::file_size(p), frames);
}

// Decoding only, from bytes already in memory.
void decode_only(benchmark::State& state, const std::filesystem::path& p) {
    if (!std::filesystem::exists(p)) {
        state.SkipWithError(("missing " + p.string()).c_str());
        return;
    }
    const auto bytes = slurp(p);
    std::size_t frames = 0;
    for (auto _ : state) {
        gaitcmp::Trial t = gaitcmp::read_c3d(bytes, p.string());
        frames = t.frame_count;
        benchmark::DoNotOptimize(t.xyz.data());
    }
    report(state, bytes.size(), frames);
}

}  // namespace

BENCHMARK_CAPTURE(read_file, pig_full, shared_pig())->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(read_file_cold, pig_full, shared_pig())->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(decode_only, pig_full, shared_pig())->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(plain_read, pig_full, shared_pig())->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(read_file, large_200x100000, large_file())->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(read_file_cold, large_200x100000, large_file())->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(decode_only, large_200x100000, large_file())->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(plain_read, large_200x100000, large_file())->Unit(benchmark::kMillisecond)->MinTime(2.0);

int main(int argc, char** argv) {
    return gaitcmp::bench::run_benchmarks(argc, argv,
                                          "gaitcmp::read_c3d throughput vs a plain fread of the same bytes");
}
