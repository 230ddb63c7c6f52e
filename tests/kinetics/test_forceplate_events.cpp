// Events from force plates: a hand-built contact with known crossing times and feet, the reasons a
// contact is not clean, and the shared Plug-in Gait trials against the Nexus events stored in them.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "gaitcmp/c3d.hpp"
#include "gaitcmp/events.hpp"
#include "gaitcmp/forceplates.hpp"
#include "test_support.hpp"

namespace gaitcmp {
namespace {

Parameter with_dims(Parameter p, std::vector<int> dims) {
    p.dims = std::move(dims);
    return p;
}

constexpr std::size_t kFrames = 100, kSpf = 10;
constexpr double kRate = 100;

// One lab-aligned plate (x, y axes = lab x, -y; z down) over x 0..500, y 0..500 mm, and the four
// foot markers, still. The plate's vertical force ramps 0 -> 700 N over frames 20-30, holds, and
// ramps back to 0 over frames 70-80, applied at the centre of the left foot.
struct ContactTrial {
    Trial t;
    Eigen::Vector3d lheel{150, 250, 40}, ltoe{330, 250, 40}, rheel{150, 700, 40}, rtoe{330, 700, 40};
    std::vector<std::pair<std::size_t, std::size_t>> dropouts;  // analog samples [first, last) read as 0 N
    double shift = 0;  // the force profile starts this many frames in (the recording began later)

    static double fz(double frame) {
        if (frame <= 20 || frame >= 80) return 0.0;
        if (frame < 30) return 70.0 * (frame - 20);
        if (frame > 70) return 70.0 * (80 - frame);
        return 700.0;
    }

    void set_marker(const std::string& label, const Eigen::Vector3d& x) {
        const std::size_t m = *t.find_marker(label);
        for (std::size_t f = 0; f < kFrames; ++f) {
            for (int a = 0; a < 3; ++a) t.xyz[(m * kFrames + f) * 3 + static_cast<std::size_t>(a)] = static_cast<float>(x(a));
            t.valid[m * kFrames + f] = 1;
        }
    }

    Trial build() {
        t.source = "hand-built";
        t.point_rate_hz = kRate;
        t.analog_rate_hz = kRate * kSpf;
        t.analog_samples_per_frame = kSpf;
        t.frame_count = kFrames;
        t.first_frame = 1;
        t.point_units = "mm";
        t.point_labels = {"LHEE", "LTOE", "RHEE", "RTOE"};
        t.allocate_points();
        set_marker("LHEE", lheel);
        set_marker("LTOE", ltoe);
        set_marker("RHEE", rheel);
        set_marker("RTOE", rtoe);
        // Channels in the plate frame (z down, y = -lab y): the reaction (0, 0, -Fz) at the point
        // p (plate frame, from the centre) has the moment p x f about the surface centre (ORIGIN 0).
        const Eigen::Vector3d centre(250, 250, 0);
        const Eigen::Vector3d cop_lab = (lheel + ltoe) / 2;
        const Eigen::Vector3d p(cop_lab.x() - centre.x(), -(cop_lab.y() - centre.y()), 0);
        t.analog_labels = {"Fx", "Fy", "Fz", "Mx", "My", "Mz"};
        t.analog_units.assign(6, "");
        t.analog_descriptions.assign(6, "");
        const std::size_t n = kFrames * kSpf;
        t.analog.resize(6 * n);
        for (std::size_t s = 0; s < n; ++s) {
            const bool dropped = std::any_of(dropouts.begin(), dropouts.end(), [&](const auto& d) { return s >= d.first && s < d.second; });
            const Eigen::Vector3d f(0, 0, dropped ? 0.0 : -fz(static_cast<double>(s) / kSpf + shift));
            const Eigen::Vector3d m = p.cross(f);
            for (std::size_t c = 0; c < 3; ++c) {
                t.analog[c * n + s] = static_cast<float>(f(static_cast<Eigen::Index>(c)));
                t.analog[(c + 3) * n + s] = static_cast<float>(m(static_cast<Eigen::Index>(c)));
            }
        }
        t.parameters.set("FORCE_PLATFORM", Parameter::make_ints("USED", {1}));
        t.parameters.set("FORCE_PLATFORM", Parameter::make_ints("TYPE", {2}));
        t.parameters.set("FORCE_PLATFORM", with_dims(Parameter::make_ints("CHANNEL", {1, 2, 3, 4, 5, 6}), {6, 1}));
        t.parameters.set("FORCE_PLATFORM", with_dims(Parameter::make_floats("CORNERS", {500, 0, 0, 0, 0, 0, 0, 500, 0, 500, 500, 0}),
                                                     {3, 4, 1}));
        t.parameters.set("FORCE_PLATFORM", with_dims(Parameter::make_floats("ORIGIN", {0, 0, 0}), {3, 1}));
        return t;
    }
};

// Time (file time zero: frame 1 at 0 s) of a fractional frame index.
double file_time(double frame_index) { return frame_index / kRate; }

TEST(ForcePlateEvents, CleanContactGivesSubFrameCrossingsOfTheThreshold) {
    ContactTrial c;
    const ForcePlateEvents ev = force_plate_events(c.build());
    ASSERT_EQ(ev.events.events.size(), 2u);
    EXPECT_TRUE(ev.skipped.empty());
    const GaitEvent& strike = ev.events.events[0];
    const GaitEvent& off = ev.events.events[1];
    EXPECT_EQ(strike.side, Side::Left);
    EXPECT_EQ(strike.type, GaitEventType::FootStrike);
    EXPECT_EQ(off.type, GaitEventType::FootOff);
    // 20 N is reached 20/70 of a frame after frame index 20 and 20/70 before index 80.
    EXPECT_NEAR(strike.time_s, file_time(20 + 20.0 / 70), 1e-6);
    EXPECT_NEAR(off.time_s, file_time(80 - 20.0 / 70), 1e-6);
    EXPECT_EQ(strike.frame_number, 21);
    EXPECT_EQ(off.frame_number, 81);
    EXPECT_EQ(strike.source, EventOrigin::ForcePlate);
}

// A plate that reads 0 N for a sample or a few while loaded (PiG_Motion-FlatFoot-Full's plate 1
// does, at 20-30 N) has not been left: an unloading shorter than 0.02 s is bridged, so the contact
// keeps its strike and off and no fragment is reported. Longer gaps separate: 0.1 s off the plate
// makes two contacts, and a touch 60 ms before the contact is its own (skipped) fragment, not the
// contact's start.
TEST(ForcePlateEvents, ADropoutShorterThanAContactDoesNotSplitIt) {
    ContactTrial c;
    c.dropouts = {{250, 251}, {700, 705}};  // 350 N at frame 25; 700 N over frame 70-70.5
    const ForcePlateEvents ev = force_plate_events(c.build());
    EXPECT_TRUE(ev.skipped.empty()) << ev.skipped.size() << " skipped, the first: " << ev.skipped[0].reason;
    ASSERT_EQ(ev.events.events.size(), 2u);
    EXPECT_NEAR(ev.events.events[0].time_s, file_time(20 + 20.0 / 70), 1e-6);
    EXPECT_NEAR(ev.events.events[1].time_s, file_time(80 - 20.0 / 70), 1e-6);

    ContactTrial gap;
    gap.dropouts = {{500, 600}};  // frames 50-60: 0.1 s off the plate
    const ForcePlateEvents two = force_plate_events(gap.build());
    EXPECT_TRUE(two.skipped.empty());
    ASSERT_EQ(two.events.events.size(), 4u);
    // 700 N at sample 499 and 0 at 500, 0 at 599 and 700 N at 600: 20 N is crossed 680/700 and 20/700
    // of a sample after 499 and 599.
    EXPECT_NEAR(two.events.events[1].time_s, file_time((499 + 680.0 / 700) / kSpf), 1e-6);
    EXPECT_NEAR(two.events.events[2].time_s, file_time((599 + 20.0 / 700) / kSpf), 1e-6);

    ContactTrial touch;  // the ramp's first samples (7-28 N at 201-204) are a touch, then 57 ms at 0 N
    touch.dropouts = {{205, 262}};
    const ForcePlateEvents touched = force_plate_events(touch.build());
    ASSERT_EQ(touched.skipped.size(), 1u);
    EXPECT_NE(touched.skipped[0].reason.find("shorter than 0.08 s"), std::string::npos) << touched.skipped[0].reason;
    ASSERT_EQ(touched.events.events.size(), 2u);
    EXPECT_NEAR(touched.events.events[0].time_s, file_time((261 + 20.0 / 434.0) / kSpf), 1e-6);  // 0 N, then 434 N at 262
}

// A contact under way at the first sample is longer than what is seen: the 0.08 s minimum does not
// apply to it, and its foot off stands. The recording begins 5 frames before the foot leaves
// (0.05 s of contact seen), which used to skip it as "shorter than 0.08 s".
TEST(ForcePlateEvents, AContactCutByTheRecordingsStartKeepsItsFootOff) {
    ContactTrial c;
    c.shift = 75;
    const ForcePlateEvents ev = force_plate_events(c.build());
    EXPECT_TRUE(ev.skipped.empty()) << ev.skipped[0].reason;
    ASSERT_EQ(ev.events.events.size(), 1u);
    EXPECT_EQ(ev.events.events[0].type, GaitEventType::FootOff);
    EXPECT_NEAR(ev.events.events[0].time_s, file_time(5 - 20.0 / 70), 1e-6);
}

TEST(ForcePlateEvents, OtherFootStandingOnThePlateIsNotClean) {
    ContactTrial c;
    c.rheel = {150, 420, 40};
    c.rtoe = {330, 420, 40};
    const ForcePlateEvents ev = force_plate_events(c.build());
    EXPECT_TRUE(ev.events.events.empty());
    ASSERT_EQ(ev.skipped.size(), 1u);
    EXPECT_EQ(ev.skipped[0].reason, "both feet are on the plate");
    EXPECT_EQ(ev.skipped[0].plate, 1);
}

TEST(ForcePlateEvents, FootOverTheEdgeIsNotClean) {
    ContactTrial c;  // the toe tip (TOE + 0.37 HEE-TOE) reaches x = 510 mm, past the plate's 500
    c.lheel = {250, 250, 40};
    c.ltoe = {440, 250, 40};
    const ForcePlateEvents ev = force_plate_events(c.build());
    EXPECT_TRUE(ev.events.events.empty());
    ASSERT_EQ(ev.skipped.size(), 1u);
    EXPECT_EQ(ev.skipped[0].reason, "the left foot is on the plate's edge");
}

TEST(ForcePlateEvents, NoPlateIsAnError) {
    ContactTrial c;
    Trial t = c.build();
    t.parameters.erase("FORCE_PLATFORM", "USED");
    EXPECT_THROW(force_plate_events(t), Error);
}

// |frame difference| from the nearest file event of the same side and type; -1 when none.
int nearest_file_event(const GaitEvents& file, const GaitEvent& e) {
    int best = -1;
    for (const auto& f : file.events)
        if (f.side == e.side && f.type == e.type) {
            const int d = std::abs(f.frame_number - e.frame_number);
            if (best < 0 || d < best) best = d;
        }
    return best;
}

// The FlatFoot trials' Nexus events "agree with the plate where a foot is on a force plate"
// (../shared/data/README.md): every clean contact's events are within one frame of them. Motion3's
// are measured and printed: its right foot off on plate 2 is 2 frames after Nexus's (Fz is still
// 86 N at Nexus's frame 903, the 20 N crossing is at 905.5).
TEST(ForcePlateEvents, AgreeWithTheNexusEventsOnThePlugInGaitTrials) {
    struct Case {
        const char* file;
        int tolerance;
        std::size_t min_events;
    };
    for (const Case c : {Case{"pig/PiG_Motion-FlatFoot-Full.c3d", 1, 2}, Case{"pig/PiG_Motion-FlatFoot-One.c3d", 1, 2},
                         Case{"pig/PiG_Motion3_FF.c3d", 2, 6}}) {
        GAITCMP_REQUIRE_SHARED(path, c.file);
        const Trial t = read_c3d(path);
        const GaitEvents file = file_gait_events(t);
        const ForcePlateEvents ev = force_plate_events(t);
        EXPECT_GE(ev.events.events.size(), c.min_events) << c.file;
        for (const auto& e : ev.events.events) {
            const int d = nearest_file_event(file, e);
            EXPECT_GE(d, 0) << c.file;
            EXPECT_LE(d, c.tolerance) << c.file << " " << to_string(e.side) << " " << to_string(e.type) << " at " << e.frame_number;
            std::printf("%s: %s %s plate frame %d, Nexus within %d\n", c.file, std::string(to_string(e.side)).c_str(),
                        std::string(to_string(e.type)).c_str(), e.frame_number, d);
        }
        for (const auto& s : ev.skipped) std::printf("%s: skipped plate %d frames %d-%d: %s\n", c.file, s.plate, s.first_frame, s.last_frame, s.reason.c_str());
    }
}

// PiG_Motion-FlatFoot-Full, plate 1, frames 256-316: the right heel marker stands 41 mm past the
// plate's edge through the stance, so the contact is skipped for that reason.
TEST(ForcePlateEvents, SharedTrialFootOnTheEdgeIsReported) {
    GAITCMP_REQUIRE_SHARED(path, "pig/PiG_Motion-FlatFoot-Full.c3d");
    const ForcePlateEvents ev = force_plate_events(read_c3d(path));
    const bool found = std::any_of(ev.skipped.begin(), ev.skipped.end(), [](const SkippedContact& s) {
        return s.plate == 1 && s.reason == "the right foot is on the plate's edge" && s.first_frame <= 260 && s.last_frame >= 310;
    });
    EXPECT_TRUE(found);
}

// The same walk stored in metres (points, CORNERS and ORIGIN), its moment channels left in N.mm as
// ANALOG:UNITS says, as an exporter in metres writes it: the same plate events, frame for frame, and
// the same COP (in m). Before, the COP stood 150 m away and every contact was skipped.
TEST(ForcePlateEvents, AWalkInMetresWithMomentsInNmmGivesTheSameEvents) {
    GAITCMP_REQUIRE_SHARED(path, "pig/PiG_Motion-FlatFoot-Full.c3d");
    const Trial mm = read_c3d(path);
    Trial m = mm;
    m.point_units = "m";
    for (auto& v : m.xyz) v /= 1000.0f;
    for (const char* name : {"CORNERS", "ORIGIN"}) {
        Parameter p = *m.parameters.find("FORCE_PLATFORM", name);
        for (float& v : p.floats) v /= 1000.0f;
        m.parameters.set("FORCE_PLATFORM", p);
    }
    const ForcePlateEvents a = force_plate_events(mm), b = force_plate_events(m);
    ASSERT_EQ(a.events.events.size(), 2u);  // left strike 306, foot off 367 (docs/forceplates.md)
    ASSERT_EQ(b.events.events.size(), a.events.events.size());
    for (std::size_t k = 0; k < a.events.events.size(); ++k) {
        EXPECT_EQ(b.events.events[k].frame_number, a.events.events[k].frame_number);
        EXPECT_NEAR(b.events.events[k].time_s, a.events.events[k].time_s, 1e-6);
    }
    const ForcePlates pa = force_plates(mm), pb = force_plates(m);
    ASSERT_EQ(pb.plates.size(), pa.plates.size());
    double largest = 0;
    for (std::size_t p = 0; p < pa.plates.size(); ++p)
        for (Eigen::Index s = 0; s < pa.plates[p].cop.cols(); ++s)
            if (pa.plates[p].cop.col(s).allFinite()) largest = std::max(largest, (pb.plates[p].cop.col(s) * 1000.0 - pa.plates[p].cop.col(s)).norm());
    EXPECT_LT(largest, 0.01);  // mm
    EXPECT_NE(gaitcmp::testing::first_containing(pb.warnings, "its moment channels are in N.mm (ANALOG:UNITS), its corners in m"), "")
        << ::testing::PrintToString(pb.warnings);
}

}  // namespace
}  // namespace gaitcmp
