// write_c3d: reading a written file gives back the same trial, for every shared file, in float and
// integer storage.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "gaitcmp/c3d.hpp"
#include "test_support.hpp"

namespace gaitcmp {
namespace {

std::vector<std::filesystem::path> shared_c3d_files() {
    std::vector<std::filesystem::path> out;
    auto root = testing::shared_data();
    if (!root) return out;
    for (const auto& e : std::filesystem::recursive_directory_iterator(*root / "c3d")) {
        std::string ext = e.path().extension().string();
        for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        if (e.is_regular_file() && ext == ".c3d") out.push_back(e.path());
    }
    std::sort(out.begin(), out.end());
    return out;
}

// Compares two trials; `point_tol` and analog tolerance per channel for integer storage.
void expect_same_trial(const Trial& a, const Trial& b, float point_tol, bool exact_analogs) {
    ASSERT_EQ(b.point_labels, a.point_labels);
    ASSERT_EQ(b.frame_count, a.frame_count);
    EXPECT_EQ(b.first_frame, a.first_frame);
    EXPECT_NEAR(b.point_rate_hz, a.point_rate_hz, 1e-4);
    EXPECT_EQ(b.point_units, a.point_units.empty() ? "mm" : a.point_units);
    ASSERT_EQ(b.valid, a.valid);
    for (std::size_t k = 0; k < a.xyz.size(); ++k)
        if (a.valid[k / 3]) { ASSERT_NEAR(b.xyz[k], a.xyz[k], point_tol) << "sample " << k; }
    for (std::size_t k = 0; k < a.valid.size(); ++k)
        if (a.valid[k]) {
            ASSERT_EQ(b.camera_mask[k], a.camera_mask[k]);
            // The residual byte counts units of |POINT:SCALE| up to 255 (C3D guide): the writer's
            // scale leaves room for the largest residual, so none is capped (FunctionalStatic's
            // 25.5 mm ones were written as 8.3 in integer storage before).
            const float unit = std::fabs(b.point_scale);
            ASSERT_NEAR(b.residual[k], a.residual[k], unit * 0.51f + 1e-6f);
        }
    ASSERT_EQ(b.analog_labels, a.analog_labels);
    ASSERT_EQ(b.analog_samples_per_frame, a.analog_samples_per_frame);
    ASSERT_EQ(b.analog.size(), a.analog.size());
    for (std::size_t c = 0; c < a.analog_count(); ++c) {
        const auto x = a.analog_channel(c), y = b.analog_channel(c);
        float max_abs = 0;
        for (float v : x) max_abs = std::max(max_abs, std::fabs(v));
        const float tol = exact_analogs ? 0.0f : max_abs / 32000.0f * 0.51f;
        for (std::size_t s = 0; s < x.size(); ++s) { ASSERT_NEAR(y[s], x[s], tol) << a.analog_labels[c] << " sample " << s; }
    }
    ASSERT_EQ(b.events.size(), a.events.size());
    for (std::size_t i = 0; i < a.events.size(); ++i) {
        EXPECT_EQ(b.events[i].label, a.events[i].label);
        EXPECT_EQ(b.events[i].context, a.events[i].context);
        EXPECT_NEAR(b.events[i].time_s, a.events[i].time_s, 1e-5);
        EXPECT_EQ(b.events[i].frame_number, a.events[i].frame_number);
    }
}

TEST(C3dWriter, EverySharedFileRoundTripsInFloatAndInteger) {
    const auto files = shared_c3d_files();
    if (files.empty()) GTEST_SKIP() << "shared data not found (set GAITCMP_SHARED_DATA)";
    testing::TempDir dir;
    int written = 0;
    for (const auto& f : files) {
        Trial a;
        try {
            a = read_c3d(f);
        } catch (const Error&) {
            continue;  // the unreadable ones (Empty.c3d) are tested elsewhere
        }
        SCOPED_TRACE(f.string());
        const auto out = dir / "rt.c3d";
        write_c3d(a, out);
        const Trial b = read_c3d(out);
        // A rewritten file has nothing to repair; what it still says is that labels repeat, as the
        // original did.
        for (const auto& w : b.warnings) {
            EXPECT_NE(w.find("name more than one point"), std::string::npos) << w;
            EXPECT_NE(std::find(a.warnings.begin(), a.warnings.end(), w), a.warnings.end()) << w;
        }
        EXPECT_EQ(b.storage, Storage::Float);
        expect_same_trial(a, b, 0.0f, true);

        write_c3d(a, out, WriteOptions{Storage::Integer});
        const Trial c = read_c3d(out);
        EXPECT_EQ(c.storage, Storage::Integer);
        expect_same_trial(a, c, std::fabs(c.point_scale) * 0.51f, false);
        ++written;
    }
    EXPECT_GT(written, 40);
}

// Parameters that do not describe the data survive a round trip untouched.
TEST(C3dWriter, KeepsOtherParameters) {
    Trial t;
    t.source = "synthetic";
    t.point_rate_hz = 100;
    t.frame_count = 3;
    t.point_labels = {"A"};
    t.allocate_points();
    t.parameters.set("SUBJECTS", Parameter::make_strings("NAMES", {"Daphnee"}));
    t.parameters.set("PROCESSING", Parameter::make_floats("Bodymass", {71.5f}));
    const auto bytes = encode_c3d(t);
    const Trial r = read_c3d(bytes, "mem");
    EXPECT_EQ(r.parameters.strings("SUBJECTS", "NAMES"), std::vector<std::string>{"Daphnee"});
    EXPECT_FLOAT_EQ(static_cast<float>(*r.parameters.number("PROCESSING", "Bodymass")), 71.5f);
    EXPECT_EQ(r.frame_count, 3u);
    EXPECT_EQ(r.valid, SampleArray<std::uint8_t>(3, 0));  // all invalid, as written
}

// More than 65535 frames and more than 255 labels: TRIAL fields, float POINT:FRAMES, LABELS2.
TEST(C3dWriter, LongTrialsAndManyMarkers) {
    Trial t;
    t.source = "synthetic";
    t.point_rate_hz = 1000;
    t.first_frame = 5;
    t.frame_count = 70000;
    for (int m = 0; m < 300; ++m) t.point_labels.push_back("M" + std::to_string(m));
    t.allocate_points();
    for (std::size_t m = 0; m < 300; m += 299)
        for (std::size_t f = 0; f < t.frame_count; ++f) {
            const std::size_t k = m * t.frame_count + f;
            t.valid[k] = 1;
            t.residual[k] = 0;
            t.xyz[3 * k] = static_cast<float>(f);
        }
    const Trial r = read_c3d(encode_c3d(t), "mem");
    ASSERT_EQ(r.frame_count, 70000u);
    EXPECT_EQ(r.first_frame, 5);
    ASSERT_EQ(r.point_labels, t.point_labels);
    EXPECT_EQ(r.marker("M299").xyz(0, 69999), 69999.0f);
    EXPECT_FALSE(r.marker("M1").is_valid(0));
}

TEST(C3dWriter, UnwritableDestinationThrowsAndLeavesNothing) {
    Trial t;
    t.point_rate_hz = 100;
    t.frame_count = 1;
    EXPECT_THROW(write_c3d(t, "/nonexistent-dir/x.c3d"), Error);
    testing::TempDir dir;
    t.point_labels = {"A"};  // storage not allocated: inconsistent trial
    EXPECT_THROW(write_c3d(t, dir / "x.c3d"), Error);
    EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

// A FIFO (or device) is written into, with the same bytes as a file, and stays a FIFO: a temporary
// file renamed over it would replace the node and leave its reader with nothing.
TEST(C3dWriter, AFifoIsWrittenIntoInPlace) {
    Trial t;
    t.point_rate_hz = 100;
    t.frame_count = 3;
    t.point_labels = {"A", "B"};
    t.allocate_points();
    for (std::size_t k = 0; k < 6; ++k) t.set_point(k / 3, k % 3, static_cast<float>(k), 2.0f, 3.0f, 0.5f);
    testing::TempDir dir;
    const auto fifo = dir / "out.c3d";
    testing::FifoReader reader(fifo);
    write_c3d(t, fifo);
    const std::string got = reader.finish();
    EXPECT_TRUE(std::filesystem::is_fifo(fifo));
    const std::vector<std::byte> expected = encode_c3d(t);
    ASSERT_EQ(got.size(), expected.size());
    EXPECT_EQ(std::memcmp(got.data(), expected.data(), got.size()), 0);
    if (std::filesystem::exists("/dev/full")) {  // a device: written into, and its error reported
        EXPECT_THROW(write_c3d(t, "/dev/full"), Error);
        EXPECT_TRUE(std::filesystem::is_character_file("/dev/full"));
    }
}

}  // namespace
}  // namespace gaitcmp
