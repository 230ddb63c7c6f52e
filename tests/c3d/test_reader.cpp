// The C3D reader against the shared reference values (agreed by two independent third-party readers)
// and against files built byte by byte from the C3D user guide.
#include <gtest/gtest.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include "gaitcmp/c3d.hpp"
#include "raw_c3d.hpp"
#include "test_support.hpp"

namespace gaitcmp {
namespace {

using testing::RawC3d;

nlohmann::json load_reference(const std::filesystem::path& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in);
}

bool close(double a, double b, double tol = 1e-3) { return std::fabs(a - b) <= tol + 1e-5 * std::fabs(a); }

std::vector<std::string> reference_names() {
    std::vector<std::string> names;
    auto root = testing::shared_data();
    if (!root) return {"none"};
    for (const auto& e : std::filesystem::directory_iterator(*root / "reference"))
        if (e.path().extension() == ".json") names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

class ReaderReference : public ::testing::TestWithParam<std::string> {};

// Every shared file against its reference: header fields, labels, point samples (valid ones to
// 1e-3, invalid ones must be invalid, never (0,0,0)), analog samples and events.
TEST_P(ReaderReference, MatchesReference) {
    auto root = testing::shared_data();
    if (!root) GTEST_SKIP() << "shared data not found (set GAITCMP_SHARED_DATA)";
    const auto ref = load_reference(*root / "reference" / GetParam());
    const auto path = *root / "c3d" / ref["file"].get<std::string>();
    if (!ref["readable_by_reference"].get<bool>()) {
        // Both reference readers reject it: we must either recover it with warnings or give a
        // clean gaitcmp::Error; anything else (a crash) fails the test.
        try {
            Trial t = read_c3d(path);
            EXPECT_FALSE(t.warnings.empty()) << "a file other readers reject was read without a warning";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos);
        }
        return;
    }
    const Trial t = read_c3d(path);
    if (ref.contains("header") && ref["header"].contains("first_frame")) { EXPECT_EQ(t.first_frame, ref["header"]["first_frame"].get<int>()); }
    if (ref.contains("header") && ref["header"].contains("point_rate")) { EXPECT_NEAR(t.point_rate_hz, ref["header"]["point_rate"].get<double>(), 1e-4); }
    if (ref.contains("frames")) { EXPECT_EQ(t.frame_count, ref["frames"].get<std::size_t>()); }
    std::vector<std::string> stored;
    for (std::size_t i = 0; i < t.point_count(); ++i)
        if (t.point_label_stored[i]) stored.push_back(t.point_labels[i]);
    if (ref.contains("point_labels")) {
        std::vector<std::string> want;
        for (auto& l : ref["point_labels"]) {
            std::string s = l.get<std::string>();
            while (!s.empty() && s.back() == ' ') s.pop_back();
            want.push_back(s);
        }
        EXPECT_EQ(stored, want);
    }
    // Samples are taken by point index (a repeated label, as in c3d.org sample06, names several
    // markers, each with its own trajectory).
    for (const auto& s : ref.value("point_samples", nlohmann::json::array())) {
        const std::size_t index = s["index"].get<std::size_t>();
        const auto f = s["frame_index"].get<std::size_t>();
        const std::string label = s["label"].get<std::string>();
        ASSERT_LT(index, t.point_count());
        ASSERT_LT(f, t.frame_count);
        const MarkerView m = t.marker(index);
        if (!s["valid"].get<bool>()) {
            EXPECT_FALSE(m.is_valid(f)) << label << "[" << f << "] should be invalid";
            EXPECT_TRUE(std::isnan(m.xyz(0, static_cast<Eigen::Index>(f)))) << "invalid samples never read as numbers";
        } else {
            ASSERT_TRUE(m.is_valid(f)) << label << "[" << f << "] should be valid";
            for (int a = 0; a < 3; ++a)
                EXPECT_TRUE(close(m.xyz(a, static_cast<Eigen::Index>(f)), s["xyz"][a].get<double>()))
                    << label << "[" << f << "] axis " << a << ": " << m.xyz(a, static_cast<Eigen::Index>(f)) << " vs " << s["xyz"][a];
        }
    }
    const std::size_t nfr = std::max<std::size_t>(1, t.frame_count);
    for (const auto& s : ref.value("analog_samples", nlohmann::json::array())) {
        const auto c = s["index"].get<std::size_t>();
        ASSERT_LT(c, t.analog_count());
        const auto ch = t.analog_channel(c);
        const std::size_t per = ch.size() / nfr;
        const std::size_t k = s["frame_index"].get<std::size_t>() * per + s.value("subframe", 0);
        ASSERT_LT(k, ch.size());
        EXPECT_TRUE(close(ch[k], s["value"].get<double>())) << s["label"] << " sample " << k << ": " << ch[k] << " vs " << s["value"];
    }
    for (const auto& e : ref.value("events", nlohmann::json::array())) {
        const bool found = std::any_of(t.events.begin(), t.events.end(), [&](const Event& x) {
            const std::string ctx = e["context"].get<std::string>();
            return x.label == e["label"].get<std::string>() && close(x.time_s, e["time"].get<double>()) &&
                   (ctx.find_first_not_of(' ') == std::string::npos || x.context == ctx);
        });
        EXPECT_TRUE(found) << "event " << e["context"] << " " << e["label"] << " at " << e["time"];
    }
    // Event frames follow frame = round(time * rate) + 1 (docs/c3d.md, "Conventions").
    for (const Event& e : t.events) { EXPECT_EQ(e.frame_number, static_cast<int>(std::lround(e.time_s * t.point_rate_hz)) + 1); }
}

INSTANTIATE_TEST_SUITE_P(SharedFiles, ReaderReference, ::testing::ValuesIn(reference_names()),
                         [](const auto& param_info) {
                             std::string n = param_info.param;
                             for (char& c : n)
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             return n;
                         });

// c3d.org sample06 has three markers labelled RTHI (a thigh cluster): each keeps its own trajectory.
TEST(C3dReader, DuplicateLabelsKeepTheirOwnTrajectories) {
    GAITCMP_REQUIRE_SHARED(path, "c3d.org/sample06/MACsample.c3d");
    const Trial t = read_c3d(path);
    std::vector<std::size_t> rthi;
    for (std::size_t i = 0; i < t.point_count(); ++i)
        if (t.point_labels[i] == "RTHI") rthi.push_back(i);
    ASSERT_EQ(rthi.size(), 3u);
    // Frame 60 is valid for all three in this file; the three markers sit centimetres apart.
    const auto a = t.marker(rthi[0]).xyz.col(60), b = t.marker(rthi[1]).xyz.col(60), c = t.marker(rthi[2]).xyz.col(60);
    EXPECT_GT((a - b).norm(), 10.0f);
    EXPECT_GT((a - c).norm(), 10.0f);
    EXPECT_LT((a - c).norm(), 400.0f);  // still on the same thigh
    // A lookup by label gives the first; the warning says so, naming the repeats and their counts.
    EXPECT_EQ(t.find_marker("RTHI"), rthi[0]);
    const std::string said = "8 point label(s) name more than one point ('RTHI' 3 times, 'RSHA' 3 times, 'LTHI' 3 times, "
                             "'LSHA' 3 times, 'RKNE' 2 times, 'RANK' 2 times and 2 more): every point is kept";
    EXPECT_TRUE(std::any_of(t.warnings.begin(), t.warnings.end(), [&](const std::string& w) { return w.rfind(said, 0) == 0; }))
        << ::testing::PrintToString(t.warnings);
    // A file whose labels differ says nothing of the kind.
    GAITCMP_REQUIRE_SHARED(full, "pig/PiG_Motion-FlatFoot-Full.c3d");
    const Trial f = read_c3d(full);
    EXPECT_TRUE(std::none_of(f.warnings.begin(), f.warnings.end(), [](const std::string& w) { return w.find("more than one point") != std::string::npos; }));
}

struct Encoding {
    const char* file;
    Processor processor;
    Storage storage;
    std::size_t events_missing = 0;  // events of the base file this encoding does not store
};

// Reads `base` and each encoding, and checks every one holds the same data: labels, validity, points
// within the integer file's scale, analogs, events.
void expect_encodings_agree(const std::string& folder, const char* base_file, const std::vector<Encoding>& encodings) {
    GAITCMP_REQUIRE_SHARED(pi, folder + base_file);
    const Trial base = read_c3d(pi);
    ASSERT_EQ(base.processor, Processor::Intel);
    ASSERT_EQ(base.storage, Storage::Integer);
    const float tol = std::fabs(base.point_scale) * 1.01f;
    for (const Encoding& e : encodings) {
        GAITCMP_REQUIRE_SHARED(path, folder + e.file);
        const Trial t = read_c3d(path);
        SCOPED_TRACE(e.file);
        EXPECT_EQ(t.processor, e.processor);
        EXPECT_EQ(t.storage, e.storage);
        ASSERT_EQ(t.frame_count, base.frame_count);
        ASSERT_EQ(t.point_labels, base.point_labels);
        ASSERT_EQ(t.analog_labels, base.analog_labels);
        EXPECT_EQ(t.valid, base.valid);
        float worst = 0;
        for (std::size_t k = 0; k < base.xyz.size(); ++k)
            if (base.valid[k / 3]) worst = std::max(worst, std::fabs(t.xyz[k] - base.xyz[k]));
        EXPECT_LE(worst, tol);
        ASSERT_EQ(t.analog.size(), base.analog.size());
        for (std::size_t c = 0; c < base.analog_count(); ++c) {
            const auto x = base.analog_channel(c), y = t.analog_channel(c);
            for (std::size_t s = 0; s < x.size(); ++s) { ASSERT_NEAR(x[s], y[s], 1e-3 + 1e-5 * std::fabs(x[s])) << base.analog_labels[c] << " " << s; }
        }
        ASSERT_EQ(t.events.size() + e.events_missing, base.events.size());
        for (std::size_t i = 0; i < t.events.size(); ++i) {
            EXPECT_EQ(t.events[i].label, base.events[i].label);
            EXPECT_NEAR(t.events[i].time_s, base.events[i].time_s, 1e-5);
        }
    }
}

// The six encodings of sample01 (PC, SGI/MIPS, DEC/VAX, each integer and float) hold the same data.
TEST(C3dReader, Sample01SixEncodingsAgreeWithinIntegerScale) {
    expect_encodings_agree("c3d.org/sample01/", "Eb015pi.c3d",
                           {{"Eb015pr.c3d", Processor::Intel, Storage::Float}, {"Eb015si.c3d", Processor::Mips, Storage::Integer},
                            {"Eb015sr.c3d", Processor::Mips, Storage::Float}, {"Eb015vi.c3d", Processor::Dec, Storage::Integer},
                            {"Eb015vr.c3d", Processor::Dec, Storage::Float}});
}

// DEC_INT.C3D's header holds 8 of the 9 events (no final "EOF"); the reference readers agree.
TEST(C3dReader, Sample02SixEncodingsAgreeWithinIntegerScale) {
    expect_encodings_agree("c3d.org/sample02/", "pc_int.c3d",
                           {{"pc_real.c3d", Processor::Intel, Storage::Float}, {"sgi_int.c3d", Processor::Mips, Storage::Integer},
                            {"sgi_real.c3d", Processor::Mips, Storage::Float}, {"DEC_INT.C3D", Processor::Dec, Storage::Integer, 1},
                            {"Dec_real.c3d", Processor::Dec, Storage::Float}});
}

// sample08: the parameter section and the data can be anywhere; B, C and D defeat readers that
// ignore the header pointers. All four hold identical data.
TEST(C3dReader, HeaderPointersLocateParametersAndData) {
    GAITCMP_REQUIRE_SHARED(a, "c3d.org/sample08/TESTAPI.c3d");
    const Trial ta = read_c3d(a);
    for (const char* f : {"TESTBPI.c3d", "TESTCPI.c3d", "TESTDPI.c3d"}) {
        GAITCMP_REQUIRE_SHARED(path, std::string("c3d.org/sample08/") + f);
        const Trial t = read_c3d(path);
        SCOPED_TRACE(f);
        EXPECT_EQ(t.point_labels, ta.point_labels);
        EXPECT_EQ(t.valid, ta.valid);
        ASSERT_EQ(t.xyz.size(), ta.xyz.size());
        for (std::size_t k = 0; k < t.xyz.size(); ++k)
            if (ta.valid[k / 3]) { ASSERT_EQ(t.xyz[k], ta.xyz[k]); }
        EXPECT_EQ(t.analog, ta.analog);
    }
}

// The data section is found through POINT:DATA_START; when that is absent, through the header.
TEST(C3dReader, DataStartFallsBackToHeader) {
    RawC3d r;
    r.points = 1;
    r.last_frame = 2;
    r.scale = -1.0f;
    r.data_block = 6;  // blocks 3..5 are junk
    r.int_param("POINT", "USED", {1});
    r.string_param("POINT", "LABELS", {"A"});
    for (int f = 0; f < 2; ++f)
        for (float v : {1.0f + static_cast<float>(f), 2.0f, 3.0f, 0.0f}) r.putf(r.data, v);
    const Trial t = read_c3d(r.bytes(), "raw");
    ASSERT_EQ(t.frame_count, 2u);
    EXPECT_EQ(t.marker("A").xyz(0, 1), 2.0f);

    r.int_param("POINT", "DATA_START", {7});  // wins over the header when valid
    r.data.insert(r.data.begin(), 512, 0xFF);  // 0xFFFF... words would be NaN/invalid if read
    const Trial t2 = read_c3d(r.bytes(), "raw");
    EXPECT_EQ(t2.marker("A").xyz(0, 0), 1.0f);
}

// A parameter repeated in its group (Nexus writes PROCESSING's measurements up to three times): the
// first value is kept, and one warning per group counts the repeats instead of one per copy.
TEST(C3dReader, RepeatedParametersKeepTheFirstWithOneWarningPerGroup) {
    RawC3d r;
    r.points = 1;
    r.int_param("POINT", "USED", {1});
    r.string_param("POINT", "LABELS", {"A"});
    for (float v : {70.0f, 80.0f, 90.0f}) r.float_param("PROCESSING", "Bodymass", {v});
    for (float v : {1800.0f, 1700.0f}) r.float_param("PROCESSING", "Height", {v});
    r.float_param("PROCESSING", "LLegLength", {900.0f});
    for (float v : {1.0f, 2.0f, 3.0f, 0.0f}) r.putf(r.data, v);
    const Trial t = read_c3d(r.bytes(), "raw");
    EXPECT_DOUBLE_EQ(*t.parameters.find("PROCESSING", "Bodymass")->number(), 70.0);
    EXPECT_DOUBLE_EQ(*t.parameters.find("PROCESSING", "Height")->number(), 1800.0);
    EXPECT_DOUBLE_EQ(*t.parameters.find("PROCESSING", "LLegLength")->number(), 900.0);
    std::vector<std::string> about;
    for (const auto& w : t.warnings)
        if (w.find("more than once") != std::string::npos) about.push_back(w);
    ASSERT_EQ(about.size(), 1u) << ::testing::PrintToString(t.warnings);
    EXPECT_EQ(about[0], "group PROCESSING (2): 2 parameter(s) appear more than once ('Bodymass' 3 times, 'Height' 2 times); "
                        "the first of each is kept");
}

// C3D guide, "The 3D point residual word": high byte = cameras, low byte = residual / |scale|,
// negative word = invalid.
TEST(C3dReader, ResidualWordDecodesCamerasResidualAndInvalid) {
    for (float scale : {0.5f, -0.5f}) {
        RawC3d r;
        r.points = 1;
        r.last_frame = 3;
        r.scale = scale;
        r.int_param("POINT", "USED", {1});
        r.float_param("POINT", "SCALE", {scale});
        r.string_param("POINT", "LABELS", {"M"});
        const int words[3] = {(0x05 << 8) | 7, -1, (0x7F << 8) | 255};
        for (int f = 0; f < 3; ++f) {
            if (scale > 0) {
                for (int v : {10, 20, 30}) r.put16(r.data, v);
                r.put16(r.data, words[f]);
            } else {
                for (float v : {5.0f, 10.0f, 15.0f}) r.putf(r.data, v);
                r.putf(r.data, static_cast<float>(words[f]));
            }
        }
        const Trial t = read_c3d(r.bytes(), "raw");
        SCOPED_TRACE(scale);
        const MarkerView m = t.marker("M");
        EXPECT_TRUE(m.is_valid(0));
        EXPECT_FLOAT_EQ(m.xyz(0, 0), 5.0f);
        EXPECT_FLOAT_EQ(m.xyz(2, 0), 15.0f);
        EXPECT_FLOAT_EQ(m.residual[0], 7 * 0.5f);
        EXPECT_EQ(m.camera_mask[0], 0x05);
        EXPECT_FALSE(m.is_valid(1));
        EXPECT_TRUE(std::isnan(m.xyz(0, 1)));
        EXPECT_LT(m.residual[1], 0.0f);
        EXPECT_FLOAT_EQ(m.residual[2], 255 * 0.5f);
        EXPECT_EQ(m.camera_mask[2], 0x7F);
    }
}

// Frame counts above 65535: the header's 16-bit last frame overflows. The true range comes from
// TRIAL:ACTUAL_START_FIELD/ACTUAL_END_FIELD, POINT:LONG_FRAMES or a float POINT:FRAMES.
TEST(C3dReader, FrameCountsAbove65535) {
    const int frames = 70001;
    enum Variant { ActualFields, LongFrames, FloatFrames };
    for (Variant v : {ActualFields, LongFrames, FloatFrames}) {
        RawC3d r;
        r.points = 1;
        r.first_frame = 1;
        r.last_frame = 65535;  // saturated
        r.int_param("POINT", "USED", {1});
        r.string_param("POINT", "LABELS", {"M"});
        if (v == ActualFields) {
            r.int_param("TRIAL", "ACTUAL_START_FIELD", {1, 0});
            r.int_param("TRIAL", "ACTUAL_END_FIELD", {frames & 0xFFFF, frames >> 16});
        } else if (v == LongFrames) {
            r.float_param("POINT", "LONG_FRAMES", {static_cast<float>(frames)});
        } else {
            r.float_param("POINT", "FRAMES", {static_cast<float>(frames)});
        }
        for (int f = 0; f < frames; ++f)
            for (float x : {static_cast<float>(f), 0.0f, 0.0f, 0.0f}) r.putf(r.data, x);
        const Trial t = read_c3d(r.bytes(), "raw");
        SCOPED_TRACE(static_cast<int>(v));
        ASSERT_EQ(t.frame_count, static_cast<std::size_t>(frames));
        EXPECT_EQ(t.first_frame, 1);
        EXPECT_EQ(t.last_frame(), frames);
        EXPECT_EQ(t.marker("M").xyz(0, frames - 1), static_cast<float>(frames - 1));
    }
}

// ANALOG:FORMAT UNSIGNED: data and OFFSET are 0..65535 (an offset of 32768 is stored as the int16
// word 0x8000). Several analog samples per frame are interleaved channel by channel.
TEST(C3dReader, UnsignedAnalogsAndSeveralSamplesPerFrame) {
    RawC3d r;
    r.points = 0;
    r.last_frame = 2;
    r.scale = 0.1f;  // integer storage
    r.analog_per_frame = 3;
    r.analog_total = 2 * 3;
    r.int_param("POINT", "USED", {0});
    r.int_param("ANALOG", "USED", {2});
    r.string_param("ANALOG", "LABELS", {"EMG1", "EMG2"});
    r.string_param("ANALOG", "FORMAT", {"UNSIGNED"});
    r.int_param("ANALOG", "OFFSET", {static_cast<std::int16_t>(0x8000), 100});
    r.float_param("ANALOG", "SCALE", {0.5f, 2.0f});
    r.float_param("ANALOG", "GEN_SCALE", {0.1f});
    r.float_param("ANALOG", "RATE", {300.0f});
    // frame f, sub-sample s: EMG1 raw = 40000 + 10*(3f+s), EMG2 raw = 200 + (3f+s)
    for (int f = 0; f < 2; ++f)
        for (int s = 0; s < 3; ++s) {
            r.put16(r.data, 40000 + 10 * (3 * f + s));
            r.put16(r.data, 200 + 3 * f + s);
        }
    const Trial t = read_c3d(r.bytes(), "raw");
    ASSERT_EQ(t.analog_count(), 2u);
    ASSERT_EQ(t.analog_samples_per_frame, 3u);
    EXPECT_DOUBLE_EQ(t.analog_rate_hz, 300.0);
    const auto a = t.analog_channel(0), b = t.analog_channel(1);
    ASSERT_EQ(a.size(), 6u);
    for (int k = 0; k < 6; ++k) {
        EXPECT_NEAR(a[k], (40000.0 + 10 * k - 32768.0) * 0.5 * 0.1, 1e-3) << k;
        EXPECT_NEAR(b[k], (200.0 + k - 100.0) * 2.0 * 0.1, 1e-4) << k;
    }
}

// 40 channels x 2000 samples per frame = 80 000 analog words per frame: header word 3 overflows to
// 80000 mod 65536; the channel count comes from ANALOG:USED.
// An integer file's coordinates are the stored words times the scale. A damaged header's scale of
// 3.4e38 overflows them to infinity: such a sample is invalid, as a non-finite float sample is (it
// was valid, with -inf in CSV and True in Python's valid while JSON wrote null). A word of 0 stays 0.
TEST(C3dReader, AnIntegerSampleTheScaleOverflowsIsInvalid) {
    RawC3d r;
    r.points = 2;
    r.last_frame = 1;
    r.scale = 3.4e38f;
    r.string_param("POINT", "LABELS", {"A", "B"});
    for (int w : {1, -2, 3, 0}) r.put16(r.data, w);  // A: overflows
    for (int w : {0, 0, 0, 0}) r.put16(r.data, w);   // B: at the origin, residual 0
    const Trial t = read_c3d(r.bytes(), "huge-scale.c3d");
    ASSERT_EQ(t.point_count(), 2u);
    ASSERT_EQ(t.frame_count, 1u);
    EXPECT_FALSE(t.marker(0).is_valid(0));
    EXPECT_TRUE(std::isnan(t.xyz[0]));
    EXPECT_TRUE(t.marker(1).is_valid(0));
    EXPECT_EQ(t.xyz[3], 0.0f);
    EXPECT_EQ(t.residual[1], 0.0f);
}

TEST(C3dReader, AnalogWordCountOverflowingTheHeader) {
    RawC3d r;
    r.last_frame = 2;
    r.scale = -1.0f;
    r.analog_per_frame = 2000;
    r.analog_total = (40 * 2000) & 0xFFFF;
    r.int_param("ANALOG", "USED", {40});
    r.float_param("ANALOG", "RATE", {200000.0f});
    r.rate = 100.0f;
    for (int f = 0; f < 2; ++f)
        for (int s = 0; s < 2000; ++s)
            for (int c = 0; c < 40; ++c) r.putf(r.data, static_cast<float>(c * 10000 + f * 2000 + s));
    const Trial t = read_c3d(r.bytes(), "raw");
    ASSERT_EQ(t.analog_count(), 40u);
    ASSERT_EQ(t.analog_samples_per_frame, 2000u);
    ASSERT_EQ(t.frame_count, 2u);
    EXPECT_EQ(t.analog_channel(39)[3999], 39 * 10000.0f + 3999.0f);
    EXPECT_EQ(t.analog_channel(7)[2000], 7 * 10000.0f + 2000.0f);
}

// A damaged analog layout with no frame complete: 32767 channels x 65535 samples per frame (8.6 GB a
// frame) from ANALOG:USED and the header, in a file of a few blocks. Nothing ties it to the file, and
// an export listing the channels' samples would have 2e9 header cells: an analog frame larger than
// the whole file is not kept, with a warning that gives the sizes. A layout the file could hold is kept.
TEST(C3dReader, AnalogLayoutLargerThanTheFileIsNotKept) {
    auto raw = [](int channels, int per_frame) {
        RawC3d r;
        r.last_frame = 10;
        r.scale = -1.0f;
        r.analog_per_frame = per_frame;
        r.analog_total = (channels * per_frame) & 0xFFFF;
        r.int_param("ANALOG", "USED", {channels});
        for (int w = 0; w < 600; ++w) r.putf(r.data, 1.0f);  // 2400 bytes: no frame of the damaged layout
        return r.bytes();
    };
    const Trial bomb = read_c3d(raw(32767, 65535), "bomb.c3d");
    EXPECT_EQ(bomb.frame_count, 0u);
    EXPECT_EQ(bomb.analog_count(), 0u);
    EXPECT_EQ(bomb.analog_samples_per_frame, 0u);
    EXPECT_TRUE(std::any_of(bomb.warnings.begin(), bomb.warnings.end(), [](const std::string& w) {
        return w.find("32767 analog channels x 65535 samples per frame take 8589541380 bytes a frame, more than the whole file's") !=
               std::string::npos;
    })) << fmt::format("{}", fmt::join(bomb.warnings, "\n"));
    const Trial fits = read_c3d(raw(30, 10), "fits.c3d");  // 1200 bytes a frame: 2 of 10 frames
    EXPECT_EQ(fits.frame_count, 2u);
    EXPECT_EQ(fits.analog_count(), 30u);
    EXPECT_EQ(fits.analog_samples_per_frame, 10u);
    const Trial cut = read_c3d(raw(80, 10), "cut.c3d");  // 3200 bytes a frame: none complete, the layout kept
    EXPECT_EQ(cut.frame_count, 0u);
    EXPECT_EQ(cut.analog_count(), 80u);
}

// Damaged rates: a point rate past 100 kHz is no motion-capture system's (it put every event in
// frame 1) and gives way to the header's; an ANALOG:RATE that is not the point rate times the
// samples per frame the data hold is not used. Each with a warning naming the parameter.
TEST(C3dReader, ImplausibleAndInconsistentRatesAreWarnedAboutAndNotUsed) {
    const auto has = [](const Trial& t, const std::string& text) {
        for (const auto& w : t.warnings)
            if (w.find(text) != std::string::npos) return true;
        return false;
    };
    RawC3d r;
    r.last_frame = 2;
    r.scale = -1.0f;
    r.rate = 120.0f;
    r.analog_per_frame = 4;
    r.analog_total = 4;
    r.int_param("ANALOG", "USED", {1});
    r.float_param("POINT", "RATE", {1e30f});
    r.float_param("ANALOG", "RATE", {1e30f});
    for (int k = 0; k < 8; ++k) r.putf(r.data, static_cast<float>(k));
    const Trial t = read_c3d(r.bytes(), "raw");
    EXPECT_DOUBLE_EQ(t.point_rate_hz, 120.0);
    EXPECT_DOUBLE_EQ(t.analog_rate_hz, 480.0);
    EXPECT_TRUE(has(t, "POINT:RATE 1.0000000150474662e+30 Hz is not a plausible rate (above 100000 Hz); the header's 120 Hz is used"));
    EXPECT_TRUE(has(t, "ANALOG:RATE is 1.0000000150474662e+30 Hz, but the data hold 4 samples per frame at 120 Hz, so 480 Hz"));

    // A file with no data but the header's rate and POINT:RATE.
    const auto with_rates = [](float header, float parameter) {
        RawC3d f;
        f.last_frame = 2;
        f.rate = header;
        f.float_param("POINT", "RATE", {parameter});
        return read_c3d(f.bytes(), "raw");
    };
    const Trial u = with_rates(1e30f, 1e30f);  // no plausible rate anywhere: no times, rather than wrong ones
    EXPECT_EQ(u.point_rate_hz, 0.0);
    EXPECT_TRUE(has(u, "no valid point rate"));
    const Trial v = with_rates(100.0f, 250.0f);  // two plausible rates: POINT:RATE, as before, and a warning
    EXPECT_DOUBLE_EQ(v.point_rate_hz, 250.0);
    EXPECT_TRUE(has(v, "POINT:RATE is 250 Hz but the header says 100 Hz; POINT:RATE is used"));
}

// Signed analog data (the default) keeps negative raw words negative.
TEST(C3dReader, SignedAnalogOffsetAndScale) {
    RawC3d r;
    r.last_frame = 1;
    r.scale = 0.1f;
    r.analog_per_frame = 1;
    r.analog_total = 1;
    r.int_param("ANALOG", "USED", {1});
    r.int_param("ANALOG", "OFFSET", {-10});
    r.float_param("ANALOG", "SCALE", {0.25f});
    r.put16(r.data, -1000);
    const Trial t = read_c3d(r.bytes(), "raw");
    EXPECT_NEAR(t.analog_channel(0)[0], (-1000.0 + 10.0) * 0.25, 1e-4);
}

// Header events (4-character labels) and EVENT-group events; one that is in both is reported once.
TEST(C3dReader, HeaderAndGroupEventsMergeWhenIdentical) {
    RawC3d r;
    r.last_frame = 300;
    r.rate = 100.0f;
    r.header_event_times = {1.0f, 2.5f};
    r.header_event_labels = {"RHS", "LTO"};
    r.int_param("EVENT", "USED", {2});
    r.string_param("EVENT", "CONTEXTS", {"Right", "Left"});
    r.string_param("EVENT", "LABELS", {"RHS", "Foot Strike"});
    r.string_param("EVENT", "DESCRIPTIONS", {"heel", "foot contact"});
    r.float_param("EVENT", "TIMES", {0.0f, 1.0f, 1.0f, 0.5f}, {2, 2});  // 1.0 s and 1 min 0.5 s
    const Trial t = read_c3d(r.bytes(), "raw");
    ASSERT_EQ(t.events.size(), 3u);
    EXPECT_EQ(t.events[0].label, "RHS");
    EXPECT_EQ(t.events[0].context, "Right");
    EXPECT_TRUE(t.events[0].in_header && t.events[0].in_group);
    EXPECT_EQ(t.events[0].frame_number, 101);  // round(1.0 * 100) + 1
    EXPECT_EQ(t.events[1].label, "LTO");
    EXPECT_TRUE(t.events[1].in_header && !t.events[1].in_group);
    EXPECT_EQ(t.events[1].frame_number, 251);
    EXPECT_EQ(t.events[2].label, "Foot Strike");
    EXPECT_NEAR(t.events[2].time_s, 60.5, 1e-6);
    EXPECT_EQ(t.events[2].frame_number, 6051);
    EXPECT_EQ(t.events[2].description, "foot contact");
}

// shd01: ANALOG:FORMAT UNSIGNED with OFFSET words above 0x7FFF (contested between the reference
// readers). Read unsigned, the vertical force is the standing subject's weight.
TEST(C3dReader, UnsignedOffsetsGivePhysicalForces) {
    GAITCMP_REQUIRE_SHARED(path, "others/shd01.c3d");
    const Trial t = read_c3d(path);
    const auto fz = t.find_analog("Fz");
    ASSERT_TRUE(fz);
    const Parameter* off = t.parameters.find("ANALOG", "OFFSET");
    ASSERT_NE(off, nullptr);
    ASSERT_GT(*off->unsigned16(*fz), 32767u) << "the test needs an offset word above 0x7FFF";
    const auto ch = t.analog_channel(*fz);
    double mean = 0;
    for (float v : ch) mean += v;
    mean /= static_cast<double>(ch.size());
    EXPECT_GT(mean, 300.0);   // a person's weight in newtons: between ~30 and ~150 kg
    EXPECT_LT(mean, 1500.0);
}

// The full parameter tree with typed access.
TEST(C3dReader, ParameterTreeTypedAccess) {
    GAITCMP_REQUIRE_SHARED(path, "pig/PiG_Motion-FlatFoot-Full.c3d");
    const Trial t = read_c3d(path);
    const Parameter* used = t.parameters.find("POINT:USED");
    ASSERT_NE(used, nullptr);
    EXPECT_EQ(used->type, ParameterType::Int16);
    EXPECT_EQ(used->integer(), static_cast<int>(t.point_count()));
    const Parameter* rate = t.parameters.find("point", "rate");  // case-insensitive
    ASSERT_NE(rate, nullptr);
    EXPECT_EQ(rate->type, ParameterType::Float);
    EXPECT_DOUBLE_EQ(*rate->number(), 100.0);
    const auto labels = t.parameters.strings_continued("POINT", "LABELS");
    ASSERT_GE(labels.size(), t.point_count());
    EXPECT_EQ(labels[0], t.point_labels[0]);
    EXPECT_EQ(t.point_units, "mm");
}

// sample18: a corrupt parameter section. What parses is kept (the point labels, scale and rate are
// before the damage), the damage is reported, and the data is read.
TEST(C3dReader, CorruptParameterSectionIsRecovered) {
    GAITCMP_REQUIRE_SHARED(path, "c3d.org/sample18/bad_parameter_section.c3d");
    const Trial t = read_c3d(path);
    EXPECT_FALSE(t.warnings.empty());
    const bool mentions = std::any_of(t.warnings.begin(), t.warnings.end(),
                                      [](const std::string& w) { return w.find("LABELS") != std::string::npos; });
    EXPECT_TRUE(mentions);
    EXPECT_EQ(t.point_count(), 45u);           // header word 2
    EXPECT_EQ(t.frame_count, 332u);            // header frames 1..332
    EXPECT_DOUBLE_EQ(t.point_rate_hz, 120.0);  // POINT:RATE survives
    EXPECT_EQ(t.analog_count(), 32u);
    ASSERT_NE(t.parameters.find("EVENT", "CONTEXTS"), nullptr);  // parsed before the damage
    std::size_t valid = 0;
    for (auto v : t.valid) valid += v;
    EXPECT_GT(valid, t.valid.size() / 4);
}

// sample20 (PhaseSpace): no parameters at all. Everything comes from the header: 40 points,
// frames 1..701 at 30 Hz, float data. The points have no labels, so they are named uname*N and
// flagged as not stored.
TEST(C3dReader, MissingParametersFallBackToHeader) {
    GAITCMP_REQUIRE_SHARED(path, "c3d.org/sample20/phasespace_sample.c3d");
    const Trial t = read_c3d(path);
    EXPECT_EQ(t.point_count(), 40u);
    EXPECT_EQ(t.frame_count, 701u);
    EXPECT_DOUBLE_EQ(t.point_rate_hz, 30.0);
    EXPECT_EQ(t.storage, Storage::Float);
    EXPECT_EQ(t.point_labels[0], "uname*1");
    EXPECT_EQ(t.point_label_stored[0], 0);
    EXPECT_FALSE(t.warnings.empty());
    // 40 * 16 bytes * 701 frames from block 3 = exactly the file's data.
    std::size_t valid = 0;
    for (auto v : t.valid) valid += v;
    EXPECT_GT(valid, 0u);
}

// A data section cut short: the complete frames are read, identical to the full file's, with a
// warning.
TEST(C3dReader, TruncatedDataKeepsCompleteFrames) {
    GAITCMP_REQUIRE_SHARED(path, "pig/PiG_Motion-FlatFoot-Full.c3d");
    const Trial full = read_c3d(path);
    std::ifstream in(path, std::ios::binary);
    std::vector<char> raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t frame_bytes = (full.point_count() * 4 + full.analog_count() * full.analog_samples_per_frame) * 4;
    const std::size_t data_at = (static_cast<std::size_t>(*full.parameters.find("POINT:DATA_START")->integer()) - 1) * 512;
    const std::size_t keep = 100;
    raw.resize(data_at + keep * frame_bytes + frame_bytes / 2);
    const Trial t = read_c3d(std::as_bytes(std::span(raw)), "cut.c3d");
    ASSERT_EQ(t.frame_count, keep);
    ASSERT_FALSE(t.warnings.empty());
    EXPECT_NE(t.warnings.back().find("truncated"), std::string::npos);
    for (std::size_t m = 0; m < t.point_count(); ++m)
        for (std::size_t f = 0; f < keep; ++f) {
            ASSERT_EQ(t.marker(m).is_valid(f), full.marker(m).is_valid(f));
            if (t.marker(m).is_valid(f)) { ASSERT_EQ(t.marker(m).xyz.col(static_cast<Eigen::Index>(f)), full.marker(m).xyz.col(static_cast<Eigen::Index>(f))); }
        }
}

// A stream that never ends (a device) is refused as soon as its header shows it is no C3D file,
// instead of being read until memory runs out. Run as a command under `timeout`, so a regression
// fails the test instead of exhausting the machine.
TEST(C3dReader, AnEndlessStreamThatIsNoC3dIsRefusedAtItsHeader) {
    if (!std::filesystem::exists("/dev/zero")) GTEST_SKIP() << "no /dev/zero on this system";
    const auto r = testing::run("timeout 20 " + testing::shell_quote(testing::cli_binary()) + " inspect /dev/zero");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(r.err, "gaitcmp: error: /dev/zero: not a C3D file: header byte 2 is 0x00, not the C3D key 0x50 (at byte 1)\n");
}

namespace {

// A C3D file of `frames` frames of `points` markers, written into `dir` (for the stream tests). It
// claims `claimed_frames` (TRIAL:ACTUAL_END_FIELD), or `long_frames` (POINT:LONG_FRAMES) when given.
std::filesystem::path write_raw(const testing::TempDir& dir, int points, int frames, int claimed_frames, float long_frames = 0) {
    RawC3d r;
    r.points = points;
    r.last_frame = std::min(claimed_frames, 65535);
    r.int_param("POINT", "USED", {points});
    std::vector<std::string> labels;
    for (int m = 0; m < points; ++m) labels.push_back(fmt::format("M{}", m + 1));
    r.string_param("POINT", "LABELS", labels);
    if (long_frames > 0) {
        r.float_param("POINT", "LONG_FRAMES", {long_frames});
    } else {
        r.int_param("TRIAL", "ACTUAL_START_FIELD", {1, 0});
        r.int_param("TRIAL", "ACTUAL_END_FIELD", {claimed_frames & 0xFFFF, claimed_frames >> 16});
    }
    for (int f = 0; f < frames; ++f)
        for (int m = 0; m < points; ++m)
            for (float x : {static_cast<float>(f), static_cast<float>(m), 1.0f, 0.0f}) r.putf(r.data, x);
    const std::vector<std::byte> bytes = r.bytes();
    const std::filesystem::path path = dir / "raw.c3d";
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                                static_cast<std::streamsize>(bytes.size()));
    return path;
}

// `gaitcmp ARGS /dev/stdin` fed the file and then endless zeros, under `timeout`.
testing::RunResult run_on_endless_stream(const std::filesystem::path& file, const std::string& args) {
    return testing::run("(cat " + testing::shell_quote(file.string()) + "; cat /dev/zero) | timeout 20 " +
                        testing::shell_quote(testing::cli_binary()) + " " + args + " /dev/stdin");
}

}  // namespace

// A stream (a pipe) has no size to check the file's against: it is read up to the end of the
// last frame its header and parameters give, and what follows (here endless zeros) is not read.
TEST(C3dReader, AStreamIsReadUpToItsLastFrameAndNoFurther) {
    if (!std::filesystem::exists("/dev/zero")) GTEST_SKIP() << "no /dev/zero on this system";
    testing::TempDir dir;
    const auto file = write_raw(dir, 3, 70, 70);
    const auto streamed = run_on_endless_stream(file, "export --format json");
    ASSERT_EQ(streamed.status, 0) << streamed.err;
    const auto direct = testing::run(testing::shell_quote(testing::cli_binary()) + " export --format json " +
                                     testing::shell_quote(file.string()));
    ASSERT_EQ(direct.status, 0) << direct.err;
    EXPECT_EQ(streamed.out, direct.out);
    const auto doc = nlohmann::json::parse(streamed.out);
    EXPECT_EQ(doc["frames"], 70);
}

// A stream whose file claims more data than the machine has memory (2^31 - 1 frames of 1000
// markers, 32 TiB) is refused before it is read, instead of being read until memory runs out.
TEST(C3dReader, AStreamClaimingMoreThanTheMachinesMemoryIsRefused) {
    if (!std::filesystem::exists("/dev/zero")) GTEST_SKIP() << "no /dev/zero on this system";
    testing::TempDir dir;
    const auto file = write_raw(dir, 1000, 0, std::numeric_limits<int>::max());
    const auto r = run_on_endless_stream(file, "inspect");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("gaitcmp: error: /dev/stdin: the file's header and parameters describe 32000.0 GiB of data, "
                         "more than this machine's memory"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    // 1e18 frames: the size passes 64 bits, and is refused the same way, not read to the end.
    testing::TempDir dir2;
    const auto huge = write_raw(dir2, 1000, 0, 65535, 1e18f);
    const auto h = run_on_endless_stream(huge, "inspect");
    EXPECT_EQ(h.status, 2) << h.err;
    EXPECT_NE(h.err.find("more than this machine's memory"), std::string::npos) << h.err;
}

TEST(C3dReader, UnrecoverableFilesGiveErrorsNamingTheFile) {
    EXPECT_THROW(read_c3d(std::span<const std::byte>(), "empty.c3d"), Error);
    std::vector<std::byte> junk(1024, std::byte{0x41});
    try {
        read_c3d(junk, "junk.c3d");
        FAIL() << "junk was read";
    } catch (const Error& e) {
        EXPECT_EQ(e.file(), "junk.c3d");
        EXPECT_NE(std::string(e.what()).find("not a C3D file"), std::string::npos);
    }
    EXPECT_THROW(read_c3d(std::filesystem::path("/nonexistent/x.c3d")), Error);
}

// BKIN Technologies writes its events in a group named EVENTS (with LABELS, CONTEXTS and TIMES as
// in EVENT, and no USED). They are read as if the group were EVENT.
TEST(C3dReaderVendor, EventsInAGroupNamedEvents) {
    RawC3d r;
    r.last_frame = 100;
    r.int_param("POINT", "USED", {0});
    r.float_param("POINT", "RATE", {100.0f});
    r.string_param("EVENTS", "LABELS", {"Foot Strike", "Foot Off"});
    r.string_param("EVENTS", "CONTEXTS", {"Left", "Right"});
    r.string_param("EVENTS", "DESCRIPTIONS", {"heel down", "toe up"});
    r.float_param("EVENTS", "TIMES", {0.0f, 0.25f, 0.0f, 0.5f}, {2, 2});
    r.header_event_key = false;
    const Trial t = read_c3d(r.bytes(), "bkin");
    ASSERT_EQ(t.events.size(), 2u);
    EXPECT_EQ(t.events[0].label, "Foot Strike");
    EXPECT_EQ(t.events[0].context, "Left");
    EXPECT_EQ(t.events[0].description, "heel down");
    EXPECT_NEAR(t.events[0].time_s, 0.25, 1e-6);
    EXPECT_EQ(t.events[0].frame_number, 26);  // round(0.25 s x 100 Hz) + 1
    EXPECT_EQ(t.events[1].context, "Right");
    EXPECT_EQ(t.events[1].frame_number, 51);
}

// A header whose first frame is 0: the stored frames are last - first + 1 = 5, numbered from 1 (as
// the other readers report), with a warning. TRIAL:ACTUAL_START_FIELD = 0 is read the same way.
TEST(C3dReaderVendor, FirstFrameZeroIsNumberedFromOne) {
    for (const bool actual_field : {false, true}) {
        RawC3d r;
        r.points = 1;
        r.first_frame = 0;
        r.last_frame = 4;
        r.int_param("POINT", "USED", {1});
        r.string_param("POINT", "LABELS", {"M"});
        if (actual_field) {
            r.int_param("TRIAL", "ACTUAL_START_FIELD", {0, 0});
            r.int_param("TRIAL", "ACTUAL_END_FIELD", {4, 0});
        }
        for (int f = 0; f < 5; ++f) {
            r.putf(r.data, static_cast<float>(f));
            r.putf(r.data, 0.0f);
            r.putf(r.data, 0.0f);
            r.putf(r.data, 0.0f);
        }
        const Trial t = read_c3d(r.bytes(), "zero");
        EXPECT_EQ(t.first_frame, 1) << actual_field;
        EXPECT_EQ(t.frame_count, 5u) << actual_field;
        EXPECT_EQ(t.last_frame(), 5) << actual_field;
        EXPECT_EQ(t.marker("M").xyz(0, 4), 4.0f);
        bool warned = false;
        for (const auto& w : t.warnings) warned |= w.find("first frame is 0") != std::string::npos;
        EXPECT_TRUE(warned);
    }
}

// BTK counts the parameter blocks by following the item pointers: it adds each item's pointer
// value, and for the last item (pointer 0) stops at the pointer itself (btkC3DFileIO.cpp). The count
// must equal the header's (byte 3 of the section), or BTK warns. 200 markers x 100000 frames was the
// reported case; a range of marker counts moves the last item across block boundaries.
TEST(C3dWriter, ParameterBlockCountIsTheOneAPointerWalkingReaderFinds) {
    for (std::size_t markers : {1u, 7u, 50u, 120u, 200u, 255u, 300u}) {
        Trial t;
        t.source = "blocks";
        t.point_rate_hz = 100;
        t.frame_count = markers == 200 ? 65546 : 3;  // more than 16 bits of frames: the long-trial parameters
        for (std::size_t m = 0; m < markers; ++m) t.point_labels.push_back(fmt::format("MARKER{}", m));
        t.allocate_points();
        // 255 events, as `gaitcmp synth --frames 100000` writes: the EVENT group, written last, then
        // holds items longer than a block.
        for (int e = 0; e < 255; ++e) {
            Event ev;
            ev.context = "Left";
            ev.label = "Foot Strike";
            ev.time_s = 0.01 * e;
            ev.frame_number = e + 1;
            t.events.push_back(ev);
        }
        const auto bytes = encode_c3d(t);
        const std::size_t start = (std::to_integer<std::size_t>(bytes[0]) - 1) * 512;
        const std::size_t stored_blocks = std::to_integer<std::size_t>(bytes[start + 2]);
        std::size_t pos = 4, counted = 4;
        for (;;) {
            const auto nchar = static_cast<std::int8_t>(std::to_integer<int>(bytes[start + pos]));
            if (nchar == 0) {
                counted += 1;
                break;
            }
            const std::size_t len = static_cast<std::size_t>(std::abs(nchar));
            const std::size_t ptr_at = pos + 2 + len;
            const auto next = static_cast<std::uint16_t>(std::to_integer<unsigned>(bytes[start + ptr_at]) |
                                                         (std::to_integer<unsigned>(bytes[start + ptr_at + 1]) << 8));
            counted = ptr_at + next;
            if (next == 0) break;
            pos = ptr_at + next;
        }
        EXPECT_EQ((counted + 511) / 512, stored_blocks) << markers << " markers";
        const Trial back = read_c3d(bytes, "blocks");
        EXPECT_EQ(back.point_labels.size(), markers);
        EXPECT_TRUE(back.warnings.empty()) << back.warnings.front();
    }
}

}  // namespace
}  // namespace gaitcmp
