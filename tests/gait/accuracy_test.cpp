// Kinematic event detection against the events Vicon Nexus users placed in the shared walking
// trials (docs/events.md, "Accuracy"). The reference is the file's own EVENT group.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>

#include "gaitcmp/c3d.hpp"
#include "gaitcmp/cycles.hpp"
#include "gaitcmp/error.hpp"
#include "gaitcmp/events.hpp"
#include "test_support.hpp"

namespace {
using namespace gaitcmp;

// Every shared walking trial that has foot strike / foot off events and heel, toe and pelvis
// markers (data/README.md; the c3d.org sample01/02/18 files have events but no heel/toe labels,
// others/Analysis.c3d holds normalised curves, not markers).
const std::vector<std::string> kWalkingTrials = {
    "pig/PiG_Motion-FlatFoot-Full.c3d", "pig/PiG_Motion-FlatFoot-One.c3d", "pig/PiG_Motion3_FF.c3d",
    "pig/PiG_Motion3_FF_N18.c3d",       "pig/PiG_Motion3_noFF.c3d",        "c3d.org/sample09/PlugInC3D.c3d",
};
// c3d.org/sample04/sub_labels.c3d has events and Matt:LHEE/RHEE/SACR labels, but no frame in which the
// pelvis and a heel are valid together, so nothing can be detected there.

constexpr int kToleranceFrames = 3;

struct Comparison {
    std::vector<int> strike_err, off_err;  // detected - file, frames, matched events only
    std::vector<std::string> missed;
    std::vector<std::string> extra;       // unmatched detections inside the span all file events cover
    std::vector<std::string> extra_side;  // ... inside the span that side's file events cover
};

double median_abs(std::vector<int> v) {
    if (v.empty()) return 0.0;
    for (int& x : v) x = std::abs(x);
    std::sort(v.begin(), v.end());
    const std::size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}
int max_abs(const std::vector<int>& v) {
    int m = 0;
    for (int x : v) m = std::max(m, std::abs(x));
    return m;
}

std::string describe(const GaitEvent& e) { return fmt::format("{} {} {}", to_string(e.side), to_string(e.type), e.frame_number); }

// Each file event is matched to the nearest unused detected event of the same side and type within
// the tolerance. Extra: a detected event not matched, inside the span the file's events cover; both
// the span of all of them and the span of that side's are reported. The rule asserted is per side:
// Nexus users mark each side from its own first foot strike, so the foot off of the other foot in the
// double support after the trial's first strike is a real event the file leaves out
// (docs/events.md, "Accuracy").
Comparison compare(const GaitEvents& file, const GaitEvents& detected) {
    Comparison c;
    std::vector<bool> used(detected.events.size(), false);
    for (const auto& f : file.events) {
        std::optional<std::size_t> best;
        for (std::size_t k = 0; k < detected.events.size(); ++k) {
            const auto& d = detected.events[k];
            if (used[k] || d.side != f.side || d.type != f.type) continue;
            if (std::abs(d.frame_number - f.frame_number) > kToleranceFrames) continue;
            if (!best || std::abs(d.frame_number - f.frame_number) < std::abs(detected.events[*best].frame_number - f.frame_number))
                best = k;
        }
        if (!best) {
            c.missed.push_back(describe(f));
            continue;
        }
        used[*best] = true;
        const int err = detected.events[*best].frame_number - f.frame_number;
        (f.type == GaitEventType::FootStrike ? c.strike_err : c.off_err).push_back(err);
    }
    const auto [first, last] = std::minmax_element(file.events.begin(), file.events.end(),
                                                    [](const GaitEvent& a, const GaitEvent& b) { return a.frame_number < b.frame_number; });
    for (Side s : {Side::Left, Side::Right}) {
        int lo = 0, hi = -1;
        for (const auto& f : file.events)
            if (f.side == s) {
                lo = hi < lo ? f.frame_number : std::min(lo, f.frame_number);
                hi = std::max(hi, f.frame_number);
            }
        for (std::size_t k = 0; k < detected.events.size(); ++k) {
            const auto& d = detected.events[k];
            if (d.side != s || used[k]) continue;
            if (d.frame_number >= first->frame_number && d.frame_number <= last->frame_number) c.extra.push_back(describe(d));
            if (d.frame_number >= lo && d.frame_number <= hi) c.extra_side.push_back(describe(d));
        }
    }
    return c;
}

std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : "; ") + x;
    return s.empty() ? "-" : s;
}

// What a method must meet: the criteria in full (coordinate), or only some (velocity).
struct Criteria {
    bool every_event_found = true;
    bool no_extra_events = true;
    bool medians = true;
};

void check_method(DetectionMethod method, const Criteria& must) {
    const auto root = gaitcmp::testing::shared_data();
    if (!root) GTEST_SKIP() << "shared data not found (set GAITCMP_SHARED_DATA to the shared data folder)";
    std::string table = fmt::format("\nkinematic:{} vs the file's events (frames; error = detected - file)\n", to_string(method));
    const auto row = [](auto&&... a) {
        return fmt::format("| {:<32} | {:>4} | {:>4} | {:>9} | {:>6} | {:>4} | {:>9} | {:>6} | {:<20} | {:<20} | {:<20} |\n",
                           a...);
    };
    table += row("trial", "Hz", "FS n", "FS med|e|", "FS max", "FO n", "FO med|e|", "FO max", "missed",
                 "extra (side's span)", "extra (all events' span)");
    std::vector<int> all_fs, all_fo;
    int trials = 0;
    std::string signed_errors;
    for (const auto& rel : kWalkingTrials) {
        const auto path = gaitcmp::testing::shared_c3d(rel);
        if (!path) {
            ADD_FAILURE() << "shared walking trial missing: " << rel;
            continue;
        }
        const Trial t = read_c3d(*path);
        const GaitEvents file = file_gait_events(t);
        ASSERT_FALSE(file.events.empty()) << rel;
        GaitEvents det;
        try {
            det = detect_gait_events(t, method);
        } catch (const Error& e) {
            ADD_FAILURE() << rel << ": " << e.what();
            continue;
        }
        const Comparison c = compare(file, det);
        ++trials;
        signed_errors += rel + " FS:";
        for (int e : c.strike_err) signed_errors += fmt::format(" {:+d}", e);
        signed_errors += "  FO:";
        for (int e : c.off_err) signed_errors += fmt::format(" {:+d}", e);
        signed_errors += "\n";
        all_fs.insert(all_fs.end(), c.strike_err.begin(), c.strike_err.end());
        all_fo.insert(all_fo.end(), c.off_err.begin(), c.off_err.end());
        table += row(rel, t.point_rate_hz, c.strike_err.size(), fmt::format("{:.1f}", median_abs(c.strike_err)),
                     max_abs(c.strike_err), c.off_err.size(), fmt::format("{:.1f}", median_abs(c.off_err)),
                     max_abs(c.off_err), join(c.missed), join(c.extra_side), join(c.extra));
        if (must.every_event_found) {
            EXPECT_TRUE(c.missed.empty()) << rel << ": file events with no detected event within 3 frames: " << join(c.missed);
        }
        if (must.no_extra_events) {
            EXPECT_TRUE(c.extra_side.empty()) << rel << ": detected events the file does not have: " << join(c.extra_side);
        }
        if (must.medians) {
            EXPECT_LE(median_abs(c.strike_err), 1.0) << rel << ": foot strike median |error|";
            EXPECT_LE(median_abs(c.off_err), 2.0) << rel << ": foot off median |error|";
        }
    }
    table += row(fmt::format("all {} trials", trials), "", all_fs.size(), fmt::format("{:.1f}", median_abs(all_fs)),
                 max_abs(all_fs), all_fo.size(), fmt::format("{:.1f}", median_abs(all_fo)), max_abs(all_fo), "", "", "");
    std::cout << table << std::flush;
    if (std::getenv("GAITCMP_EVENT_ERRORS")) std::cout << signed_errors << std::flush;
}

TEST(EventAccuracy, CoordinateMethodMatchesViconEventsOnEverySharedWalkingTrial) {
    check_method(DetectionMethod::Coordinate, {});
}

TEST(EventAccuracy, VelocityMethodErrorTable) {
    check_method(DetectionMethod::Velocity, {.every_event_found = false, .no_extra_events = false, .medians = false});
}

// Markers lost before the trial (FlatFoot Full's LHEE and LANK, the malleolus that would stand in
// for it, never valid): the left foot is left out with a warning, and the right foot's events and
// cycles are those of the whole trial, but for double support, which needs the left foot's events
// (NaN).
TEST(EventAccuracy, ALostHeelMarkerLeavesOutOnlyItsSide) {
    GAITCMP_REQUIRE_SHARED(path, "pig/PiG_Motion-FlatFoot-Full.c3d");
    const Trial full = read_c3d(path);
    Trial t = full;
    for (const char* label : {"LHEE", "LANK"})
        for (std::size_t f = 0; f < t.frame_count; ++f) t.set_invalid(*t.find_marker(label), f);
    const GaitEvents both = detect_gait_events(full, DetectionMethod::Coordinate);
    const GaitEvents right = detect_gait_events(t, DetectionMethod::Coordinate);
    std::vector<GaitEvent> expected;
    for (const auto& e : both.events)
        if (e.side == Side::Right) expected.push_back(e);
    ASSERT_GE(expected.size(), 4u);
    ASSERT_EQ(right.events.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
        EXPECT_EQ(right.events[i].side, Side::Right);
        EXPECT_EQ(right.events[i].type, expected[i].type);
        EXPECT_EQ(right.events[i].frame_number, expected[i].frame_number);
    }
    ASSERT_FALSE(right.warnings.empty());
    EXPECT_NE(right.warnings[0].find("LHEE has no valid sample: the left foot's events are not detected"), std::string::npos)
        << right.warnings[0];
    const auto a = gait_cycles(full, both).complete(Side::Right), b = gait_cycles(t, right).complete(Side::Right);
    ASSERT_FALSE(a.empty());
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(b[i].start_frame, a[i].start_frame);
        EXPECT_EQ(b[i].end_frame, a[i].end_frame);
        EXPECT_DOUBLE_EQ(b[i].stance_pct, a[i].stance_pct);
        EXPECT_DOUBLE_EQ(b[i].stride_length_mm, a[i].stride_length_mm);
        EXPECT_TRUE(std::isfinite(a[i].double_support_pct));
        EXPECT_TRUE(std::isnan(b[i].double_support_pct));
    }
}

// A foot that lands toes first (toe walking, equinus). No shared trial has one, so the PiG trials
// are played backwards: their foot offs, where the toes are the last part of the foot on the floor,
// become contacts where the toes are the first, with the file's (Nexus's) foot off as the truth
// (frame F becomes first + last - F + 1, the first frame on the floor). Backwards, the toes come down
// as slowly as they rose, which is harder than a real landing's impact. With the heel alone the
// strikes came 7-14 frames late (the heel comes down after the toes); from the toe tip, 3-6.
TEST(EventAccuracy, AFootLandingToesFirstStrikesWhenItsToesLand) {
    GAITCMP_REQUIRE_SHARED(probe, "pig/PiG_Motion-FlatFoot-One.c3d");
    std::vector<int> toe_first, heel_only;
    for (const char* name : {"pig/PiG_Motion-FlatFoot-Full.c3d", "pig/PiG_Motion-FlatFoot-One.c3d", "pig/PiG_Motion3_FF_N18.c3d"}) {
        const auto path = gaitcmp::testing::shared_c3d(name);
        if (!path) {
            ADD_FAILURE() << "shared data file missing: " << name;
            continue;
        }
        const Trial t = read_c3d(*path);
        Trial back = t;
        const std::size_t n = t.frame_count;
        for (std::size_t m = 0; m < t.point_count(); ++m)
            for (std::size_t f = 0; f < n; ++f) {
                const std::size_t a = m * n + f, b = m * n + (n - 1 - f);
                for (int k = 0; k < 3; ++k) back.xyz[3 * a + static_cast<std::size_t>(k)] = t.xyz[3 * b + static_cast<std::size_t>(k)];
                back.valid[a] = t.valid[b];
                back.residual[a] = t.residual[b];
            }
        const GaitEvents file = file_gait_events(t);
        DetectionOptions heel;
        heel.strike_toe_first = false;
        const GaitEvents with_toes = detect_gait_events(back, DetectionMethod::Coordinate);
        const GaitEvents without = detect_gait_events(back, DetectionMethod::Coordinate, heel);
        auto nearest = [](const GaitEvents& ev, Side side, int truth) {
            int best = 1 << 20;
            for (const auto& e : ev.events)
                if (e.side == side && e.type == GaitEventType::FootStrike && std::abs(e.frame_number - truth) < std::abs(best))
                    best = e.frame_number - truth;
            return best;
        };
        for (const auto& e : file.events) {
            if (e.type != GaitEventType::FootOff) continue;
            const int truth = t.first_frame + t.last_frame() - e.frame_number + 1;
            toe_first.push_back(nearest(with_toes, e.side, truth));
            heel_only.push_back(nearest(without, e.side, truth));
            std::printf("  %-34s %-5s toes first at %d: %+d frames (heel only %+d)\n", name, std::string(to_string(e.side)).c_str(),
                        truth, toe_first.back(), heel_only.back());
        }
    }
    ASSERT_EQ(toe_first.size(), 14u);  // the three files hold 14 foot offs
    for (std::size_t i = 0; i < toe_first.size(); ++i) {
        EXPECT_GE(toe_first[i], 0) << i;
        EXPECT_LE(toe_first[i], 6) << i;
        EXPECT_GE(heel_only[i], 7) << i << ": the heel alone is late by 7 or more";
    }
}

// A trial that moves one leg is not walking: FunctionalLHip.c3d (a hip calibration movement) swings
// its left leg back and forth, which makes Zeni's signal peak 7 times, while its right foot, seen
// in every frame, stands still. Its "cycles" (1.1-1.5 s, "1.2-1.7 m/s" over an imagined treadmill)
// were counted by `batch`; now no event is detected, and the warning says why. The walking trials
// keep every event (the tests above), as does a foot whose markers are lost (ALostHeelMarker...).
TEST(EventAccuracy, ATrialMovingOneLegIsNotWalking) {
    GAITCMP_REQUIRE_SHARED(path, "others/FunctionalLHip.c3d");
    const Trial t = read_c3d(path);
    const GaitEvents ev = detect_gait_events(t, DetectionMethod::Coordinate);
    EXPECT_TRUE(ev.events.empty()) << ev.events.size() << " events";
    const bool said = std::any_of(ev.warnings.begin(), ev.warnings.end(), [](const std::string& w) {
        return w.find("the left foot strikes 7 times") != std::string::npos && w.find("the right foot, seen throughout, never steps") != std::string::npos;
    });
    EXPECT_TRUE(said);
    EXPECT_TRUE(gait_cycles(t, ev).complete(Side::Left).empty());
    // The velocity method says the same of it.
    EXPECT_TRUE(detect_gait_events(t, DetectionMethod::Velocity).events.empty());
}

// A foot whose strikes a method misses still steps when it lifts: the velocity method finds none of
// sample09's right strikes but its three right foot offs, and the left foot's events stay (they
// were all dropped as a one-legged movement).
TEST(EventAccuracy, AFootWithFootOffsStepsEvenWithoutStrikes) {
    GAITCMP_REQUIRE_SHARED(path, "c3d.org/sample09/PlugInC3D.c3d");
    const GaitEvents ev = detect_gait_events(read_c3d(path), DetectionMethod::Velocity);
    const auto count = [&](Side side, GaitEventType type) {
        return std::count_if(ev.events.begin(), ev.events.end(), [&](const GaitEvent& e) { return e.side == side && e.type == type; });
    };
    EXPECT_EQ(count(Side::Right, GaitEventType::FootStrike), 0);
    EXPECT_EQ(count(Side::Right, GaitEventType::FootOff), 3);
    EXPECT_EQ(count(Side::Left, GaitEventType::FootStrike), 3);  // 39, 109, 181 (the file: 40, 110, 181)
    for (const auto& w : ev.warnings) EXPECT_EQ(w.find("never steps"), std::string::npos) << w;
}

// A standing trial gives no event, and says why: its heels stay within a foot's length (they move
// about 1 mm on the shared calibration trials; their heel-to-toe markers are 195-240 mm apart). A
// walking trial, which has events, gets no such warning.
TEST(EventAccuracy, AStandingTrialIsSaidNotToStep) {
    GAITCMP_REQUIRE_SHARED(path, "pig/PiG_Calibration-FlatFoot-Full.c3d");
    GAITCMP_REQUIRE_SHARED(walk, "pig/PiG_Motion-FlatFoot-Full.c3d");
    const GaitEvents ev = detect_gait_events(read_c3d(path), DetectionMethod::Coordinate);
    EXPECT_TRUE(ev.events.empty()) << ev.events.size() << " events";
    const auto said = [](const GaitEvents& e) {
        return std::count_if(e.warnings.begin(), e.warnings.end(), [](const std::string& w) {
            return w.find("no foot strike or foot off: neither heel moves a foot's length over the floor (at most 1 mm; heel "
                          "to toe marker 195 mm), so the subject does not step") != std::string::npos;
        });
    };
    EXPECT_EQ(said(ev), 1);
    const GaitEvents walking = detect_gait_events(read_c3d(walk), DetectionMethod::Coordinate);
    EXPECT_FALSE(walking.events.empty());
    for (const auto& w : walking.warnings) EXPECT_EQ(w.find("no foot strike"), std::string::npos) << w;
}

// c3d.org sample04 (60 Hz) has Matt:LHEE and Matt:RHEE, but neither has a valid sample: the lateral
// malleoli (Matt:LANK, Matt:RANK) stand in, with a warning, and the events are measured against the
// file's 8 events and the plates' 4 (docs/events.md, "No heel marker"). Without the malleoli too,
// the error names the heels, instead of "no frame has the pelvis and a heel marker at once".
TEST(EventAccuracy, HeelsThatAreNeverSeenGiveWayToTheMalleoli) {
    GAITCMP_REQUIRE_SHARED(path, "c3d.org/sample04/sub_labels.c3d");
    Trial t = read_c3d(path);
    const GaitEvents kin = detect_gait_events(t, DetectionMethod::Coordinate);
    for (const char* side : {"left", "right"}) {
        const std::string label = side[0] == 'l' ? "Matt:LANK" : "Matt:RANK";
        EXPECT_TRUE(std::any_of(kin.warnings.begin(), kin.warnings.end(), [&](const std::string& w) {
            return w.find("the ankle marker " + label + " (lateral malleolus) stands in for it") != std::string::npos;
        })) << side;
    }
    // |kinematic - reference| of the nearest kinematic event of the same side and type, in frames.
    const auto misses = [&](const std::vector<GaitEvent>& reference) {
        std::vector<double> out;
        for (const auto& r : reference) {
            double best = 99;
            for (const auto& k : kin.events)
                if (k.side == r.side && k.type == r.type)
                    best = std::min(best, std::abs(k.frame_number - (r.time_s * t.point_rate_hz + 1)));
            out.push_back(best);
        }
        std::sort(out.begin(), out.end());
        return out;
    };
    // Measured: file events 0, 0, 1, 1, 1, 1, 2, 5 frames (the first left strike, 63, found at 68);
    // plates 1.5, 2.7, 3.5, 4.6 (each kinematic event later than the plate's).
    const auto file = misses(file_gait_events(t).events);
    ASSERT_EQ(file.size(), 8u);
    EXPECT_LE(file[3], 1.0);
    EXPECT_LE(file.back(), 5.0);
    const auto plate = misses(force_plate_events(t).events.events);
    ASSERT_EQ(plate.size(), 4u);
    EXPECT_LE(plate.back(), 4.7);

    for (const char* label : {"Matt:LANK", "Matt:RANK"})
        for (std::size_t f = 0; f < t.frame_count; ++f) t.set_invalid(*t.find_marker(label), f);
    try {
        detect_gait_events(t, DetectionMethod::Coordinate);
        FAIL() << "detected events without heels";
    } catch (const Error& e) {
        EXPECT_EQ(e.problem(), "kinematic event detection needs a foot's heel and toe markers, and Matt:LHEE, Matt:RHEE have no valid sample");
    }
}

}  // namespace
