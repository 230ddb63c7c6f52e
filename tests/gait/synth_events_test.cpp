// Kinematic event detection (coordinate method: Zeni et al. 2008 + the heel and toe refinements)
// against the synthetic walk's physical contacts: the frames where the model's heel sole reaches
// the floor and its toe tip leaves it (gaitcmp/synth.hpp), never derived from a detector.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cmath>
#include <iostream>
#include <numbers>
#include <string>

#include "gaitcmp/events.hpp"
#include "gaitcmp/synth.hpp"
#include "test_support.hpp"

namespace {
using namespace gaitcmp;

struct Walk {
    unsigned seed;
    double variation, speed_m_s, height_m, noise_mm;
};

// Detected frame - true frame of the detected event of the truth's side and type nearest to it.
int nearest_error(const GaitEvents& det, const EventKind& kind, int true_frame) {
    int best = 1 << 20;
    for (const auto& d : det.events)
        if (d.side == kind.side && d.type == kind.type && std::abs(d.frame_number - true_frame) < std::abs(best))
            best = d.frame_number - true_frame;
    return best;
}

// Per true contact of `type` (away from the trial's ends, where an extremum has no data on one
// side): detected frame - true frame of the nearest detected event of the same side and type.
std::vector<int> errors(const Walk& w, GaitEventType type, const DetectionOptions& detection, int& checked) {
    SynthOptions o;
    o.seed = w.seed;
    o.cycles = 6;
    o.variation = w.variation;
    o.speed_m_s = w.speed_m_s;
    o.height_m = w.height_m;
    o.noise_mm = w.noise_mm;
    const SynthResult s = synthesize_gait(o);
    EventOptions eo;
    eo.source = EventSource::Kinematic;
    eo.method = DetectionMethod::Coordinate;
    eo.detection = detection;
    const GaitEvents det = gait_events(s.trial, eo);
    const int first = s.trial.first_frame, last = s.trial.last_frame();
    std::vector<int> out;
    checked = 0;
    for (const auto& truth : s.true_contacts) {
        const auto kind = classify_event(truth.side, truth.label);
        EXPECT_TRUE(kind);
        if (!kind || kind->type != type) continue;
        if (truth.frame_number - first < 15 || last - truth.frame_number < 15) continue;
        out.push_back(nearest_error(det, *kind, truth.frame_number));
        ++checked;
    }
    return out;
}

std::string describe(const Walk& w) {
    return "seed " + std::to_string(w.seed) + " variation " + std::to_string(w.variation) + " speed " + std::to_string(w.speed_m_s) +
           " height " + std::to_string(w.height_m) + " noise " + std::to_string(w.noise_mm);
}

// Walks without marker noise at slow, normal and fast speeds, short and tall subjects, and with
// trial-to-trial variation of speed, cycle duration and amplitudes (seeds 6 and 9 are the walks
// whose foot offs came 2 frames early with an earlier toe-peel profile), then varied walks with
// 0.5 mm marker noise.
const Walk kWalks[] = {{1, 0.0, 1.0, 1.75, 0.0},  {1, 0.0, 1.3, 1.75, 0.0},  {1, 0.0, 1.6, 1.75, 0.0},
                       {1, 0.0, 1.3, 1.60, 0.0},  {1, 0.0, 1.3, 1.90, 0.0},  {2, 1.0, 1.3, 1.75, 0.0},
                       {3, 1.0, 1.1, 1.70, 0.0},  {4, 1.0, 1.5, 1.80, 0.0},  {6, 1.0, 1.32, 1.75, 0.0},
                       {9, 1.0, 1.53, 1.75, 0.0}, {2, 1.0, 1.3, 1.75, -1.0}, {3, 1.0, 1.1, 1.70, -1.0},
                       {4, 1.0, 1.5, 1.80, -1.0}};

// The errors allowed: [lo, hi] frames without noise, [lo, noisy_hi] with noise, and at least 90% of
// them within one frame when `mostly_within_one`.
struct Bounds {
    int lo, hi, noisy_hi;
    bool mostly_within_one;
};

// Every contact of `type` within the bounds of the generator's at 100 Hz. The errors are printed per walk.
void expect_contacts_match(GaitEventType type, const DetectionOptions& detection, const Bounds& bounds) {
    int within_one = 0, total = 0;
    std::string table = "\n" + std::string(to_string(type)) + ", detected - true frame (coordinate method, 100 Hz):\n";
    for (const Walk& w : kWalks) {
        const bool noise_free = w.noise_mm == 0.0;
        int checked = 0;
        table += describe(w) + ":";
        for (int e : errors(w, type, detection, checked)) {
            EXPECT_GE(e, bounds.lo) << describe(w) << ": " << to_string(type) << " error " << e;
            EXPECT_LE(e, noise_free ? bounds.hi : bounds.noisy_hi) << describe(w) << ": " << to_string(type) << " error " << e;
            table += " " + std::to_string(e);
            within_one += std::abs(e) <= 1 ? 1 : 0;
            ++total;
        }
        table += "\n";
        EXPECT_GE(checked, 8) << describe(w);
    }
    std::cout << table << std::flush;
    if (bounds.mostly_within_one) {
        EXPECT_GE(10 * within_one, 9 * total) << within_one << " of " << total << " within one frame";
    }
}

// Foot strikes: the heel refinement (DetectionOptions::strike_*) against the heel sole reaching the
// floor: within one frame without noise, two with 0.5 mm noise, 90% within one.
TEST(SynthEvents, DetectedFootStrikesMatchTheGeneratorsContacts) {
    expect_contacts_match(GaitEventType::FootStrike, {}, {-1, 1, 2, true});
}

// Foot offs, as detected by default: the first frame at which the toe tip is seen lifted, so never
// before the generator's lift-off and at most two frames after it (three with noise).
TEST(SynthEvents, DetectedFootOffsFollowTheGeneratorsLiftOff) {
    expect_contacts_match(GaitEventType::FootOff, {}, {0, 2, 3, false});
}

// Foot offs with the lift extrapolated back to its instant (DetectionOptions::off_extrapolate_lift),
// exact for the generator's rigid foot: within one frame without noise, two with noise, 90% within one
// (docs/events.md, "Accuracy", has a wider set).
TEST(SynthEvents, ExtrapolatedFootOffsMatchTheGeneratorsContacts) {
    DetectionOptions o;
    o.off_extrapolate_lift = true;
    expect_contacts_match(GaitEventType::FootOff, o, {-1, 1, 2, true});
}

// Typical varied walks (variation 1: speed, cycle and amplitudes varied, 0.5 mm marker noise) at
// 1.0 m/s (strides about 1.3 s, 20 seeds) and at 0.6 m/s (about 2.2 s, 8 seeds, slower than the
// strides the detector was set on). There the heel comes down slowly, hovering 10-20 mm over the
// floor while it creeps forward, and noise made it look "stopped" at Zeni's frame: one strike in
// four walks at 1.0 m/s came 11-21 frames early, and most at 0.6 m/s 17-21 (the heel is stopped
// only when it is also slow forward and near its landing, DetectionOptions::strike_stop_above_lowest_mm).
// Now every strike is within 3 % of the cycle of the generator's contact (measured: -3..+1 frames
// at 1.0 m/s, -6..+1 at 0.6 m/s) and every foot off 0-5 % late (0..+5, +2..+9: a slow toe takes
// longer to rise the clearance above the floor; docs/events.md).
TEST(SynthEvents, TypicalVariedWalksAtNormalAndSlowSpeedsKeepTheirEvents) {
    for (const auto& [speed, seeds] : {std::pair{1.0, 20u}, std::pair{0.6, 8u}}) {
        for (unsigned seed = 1; seed <= seeds; ++seed) {
            const Walk w{seed, 1.0, speed, 1.75, -1.0};
            SynthOptions o;
            o.seed = w.seed;
            o.cycles = 6;
            o.variation = w.variation;
            o.speed_m_s = w.speed_m_s;
            const double cycle_frames = synthesize_gait(o).cycle_duration_s * o.rate_hz;
            int checked = 0;
            for (int e : errors(w, GaitEventType::FootStrike, {}, checked))
                EXPECT_LE(std::abs(e), 0.03 * cycle_frames) << describe(w) << ": strike error " << e;
            EXPECT_GE(checked, 8) << describe(w);
            for (int e : errors(w, GaitEventType::FootOff, {}, checked)) {
                EXPECT_GE(e, 0) << describe(w) << ": foot off error " << e;
                EXPECT_LE(e, 0.05 * cycle_frames) << describe(w) << ": foot off error " << e;
            }
            EXPECT_GE(checked, 8) << describe(w);
        }
    }
}

// The same walks on a treadmill: the markers are carried back at the walk's mean speed (the belt)
// and turned to a heading of 135 deg, so there is no net progression (the detector falls back to
// the pelvis's own axis) and the stance foot moves with the belt. Every contact within one frame,
// as over ground (the foot offs extrapolated to the lift-off instant, exact for the generator's
// rigid foot).
TEST(SynthEvents, TreadmillWalksMatchTheGeneratorsContacts) {
    for (unsigned seed : {1u, 2u, 3u})
        for (double speed : {1.0, 1.3, 1.6}) {
            SynthOptions o;
            o.seed = seed;
            o.cycles = 6;
            o.variation = seed == 1 ? 0.0 : 1.0;
            o.noise_mm = 0.0;
            o.speed_m_s = speed;
            SynthResult r = synthesize_gait(o);
            Trial& t = r.trial;
            const std::size_t n = t.frame_count;
            gaitcmp::testing::to_treadmill(t, 1000.0 * r.mean_speed_m_s, 135.0);
            EventOptions eo;
            eo.source = EventSource::Kinematic;
            eo.detection.off_extrapolate_lift = true;
            const GaitEvents det = gait_events(t, eo);
            int checked = 0;
            for (const auto& truth : r.true_contacts) {
                if (truth.frame_number < 16 || static_cast<int>(n) - truth.frame_number < 15) continue;
                const auto kind = classify_event(truth.side, truth.label);
                ASSERT_TRUE(kind);
                const int best = nearest_error(det, *kind, truth.frame_number);
                EXPECT_LE(std::abs(best), 1)
                    << "seed " << seed << " speed " << speed << " " << truth.side << " " << truth.label << " at " << truth.frame_number;
                ++checked;
            }
            EXPECT_GE(checked, 16) << "seed " << seed << " speed " << speed;
        }
}

}  // namespace
