// The synthetic walk's physics, against the values it was designed to (README, "Synthetic gait";
// gaitcmp/synth.hpp): the published features of normal gait (Perry & Burnfield 2010, ch. 4-6) and
// the ground contacts read back from the model's own sole heights.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gaitcmp/synth.hpp"

namespace {
using namespace gaitcmp;

// Frame indices (0-based) of one side's true contacts of one kind.
std::vector<std::size_t> contact_frames(const SynthResult& r, const std::string& side, const std::string& label) {
    std::vector<std::size_t> out;
    for (const auto& c : r.true_contacts)
        if (c.side == side && c.label == label) out.push_back(static_cast<std::size_t>(c.frame_number - 1));
    return out;
}

// One complete stride of one side: strike, the foot off inside it, the next strike.
struct Stride {
    std::size_t strike, off, next;
};
std::vector<Stride> strides(const SynthResult& r, const std::string& side) {
    const auto fs = contact_frames(r, side, "Foot Strike"), fo = contact_frames(r, side, "Foot Off");
    std::vector<Stride> out;
    for (std::size_t i = 0; i + 1 < fs.size(); ++i) {
        const auto off = std::find_if(fo.begin(), fo.end(), [&](std::size_t f) { return f > fs[i] && f < fs[i + 1]; });
        if (off != fo.end()) out.push_back({fs[i], *off, fs[i + 1]});
    }
    return out;
}

// The nominal walk and two varied ones (speed, cycle duration and amplitudes differ; no noise, so
// the sole heights are the model's).
std::vector<SynthOptions> walks(double rate_hz) {
    std::vector<SynthOptions> out;
    for (unsigned seed : {1u, 2u, 3u}) {
        SynthOptions o;
        o.seed = seed;
        o.cycles = 5;
        o.rate_hz = rate_hz;
        o.variation = seed == 1 ? 0.0 : 1.0;
        o.noise_mm = 0.0;
        out.push_back(o);
    }
    return out;
}

TEST(SynthPhysics, KneeIsAboutFiveDegreesAtTheTrueInitialContact) {
    for (const SynthOptions& o : walks(100.0)) {
        const SynthResult r = synthesize_gait(o);
        int checked = 0;
        for (const auto& c : r.true_contacts) {
            if (c.label != "Foot Strike") continue;
            const std::size_t knee = c.side == "Left" ? 1 : 4;
            const double deg = r.true_clinical_deg[knee][static_cast<std::size_t>(c.frame_number - 1)];
            EXPECT_NEAR(deg, 5.0, 3.0) << "seed " << o.seed << " " << c.side << " strike at frame " << c.frame_number;
            ++checked;
        }
        EXPECT_GE(checked, 8) << "seed " << o.seed;
    }
}

TEST(SynthPhysics, StanceIs58To64PercentWithDoubleSupportOnBothSides) {
    for (const SynthOptions& o : walks(1000.0)) {
        const SynthResult r = synthesize_gait(o);
        for (const std::string side : {"Left", "Right"}) {
            const auto& other = side == "Left" ? r.right_on_ground : r.left_on_ground;
            const auto st = strides(r, side);
            ASSERT_GE(st.size(), 3u) << side;
            for (const Stride& s : st) {
                const double len = static_cast<double>(s.next - s.strike);
                EXPECT_GE(100.0 * static_cast<double>(s.off - s.strike) / len, 58.0) << side << " " << s.strike;
                EXPECT_LE(100.0 * static_cast<double>(s.off - s.strike) / len, 64.0) << side << " " << s.strike;
                // Loading response: the other foot is still down when this one strikes, and it is
                // down again (its own strike) before this one leaves: two double-support periods,
                // each about 10% of the cycle (Perry & Burnfield: 0-10% and 50-60%).
                std::size_t first = 0, second = 0;
                for (std::size_t f = s.strike; f < s.off; ++f) {
                    if (!other[f]) continue;
                    if (f < s.strike + (s.off - s.strike) / 2) ++first;
                    else ++second;
                }
                EXPECT_NEAR(100.0 * static_cast<double>(first) / len, 10.0, 3.0) << side << " initial double support, strike " << s.strike;
                EXPECT_NEAR(100.0 * static_cast<double>(second) / len, 10.0, 3.0) << side << " terminal double support, strike " << s.strike;
            }
        }
    }
}

TEST(SynthPhysics, SwingFootClearsTheFloorByFiveMillimetresFrom65To95Percent) {
    for (const SynthOptions& o : walks(1000.0)) {
        const SynthResult r = synthesize_gait(o);
        for (const std::string side : {"Left", "Right"}) {
            const auto& h = side == "Left" ? r.left_sole_height_mm : r.right_sole_height_mm;
            for (const Stride& s : strides(r, side)) {
                const double len = static_cast<double>(s.next - s.strike);
                double lowest = 1e9;
                for (std::size_t f = s.strike + static_cast<std::size_t>(std::ceil(0.65 * len));
                     f <= s.strike + static_cast<std::size_t>(std::floor(0.95 * len)); ++f)
                    lowest = std::min(lowest, h[f]);
                EXPECT_GE(lowest, 5.0) << "seed " << o.seed << " " << side << " stride from frame " << s.strike;
                // ... and lands exactly at the next strike, not before: it is in the air until then.
                for (std::size_t f = s.off; f < s.next; ++f) ASSERT_GT(h[f], o.contact_tolerance_mm) << side << " frame " << f;
                EXPECT_LE(h[s.next], o.contact_tolerance_mm);
            }
        }
    }
}

// Marker position (mm) of label `m` at frame f.
struct P3 {
    double x, y, z;
};
P3 marker(const SynthResult& r, const std::string& label, std::size_t f) {
    const Trial& t = r.trial;
    const auto it = std::find(t.point_labels.begin(), t.point_labels.end(), label);
    const auto m = static_cast<std::size_t>(it - t.point_labels.begin());
    const float* p = t.xyz.data() + (m * t.frame_count + f) * 3;
    return {p[0], p[1], p[2]};
}

// The pelvis (mean of the four pelvis markers) moves forward at a nearly constant speed, as in real
// walking (within about +-10% of the mean over a stride), and oscillates vertically by a few cm.
TEST(SynthPhysics, PelvisMovesForwardWithinTenPercentOfItsMeanSpeed) {
    for (const SynthOptions& o : walks(1000.0)) {
        const SynthResult r = synthesize_gait(o);
        const std::size_t n = r.trial.frame_count;
        auto pelvis = [&](std::size_t f) {
            P3 c{0, 0, 0};
            for (const char* l : {"LASI", "RASI", "LPSI", "RPSI"}) {
                const P3 p = marker(r, l, f);
                c = {c.x + p.x / 4, c.y + p.y / 4, c.z + p.z / 4};
            }
            return c;
        };
        const double mean = (pelvis(n - 1).x - pelvis(0).x) / (static_cast<double>(n - 1) / o.rate_hz) / 1000.0;
        double lo = 1e9, hi = -1e9, zlo = 1e9, zhi = -1e9;
        for (std::size_t f = 5; f + 5 < n; ++f) {
            const double v = (pelvis(f + 5).x - pelvis(f - 5).x) / (10.0 / o.rate_hz) / 1000.0;
            lo = std::min(lo, v);
            hi = std::max(hi, v);
            zlo = std::min(zlo, pelvis(f).z);
            zhi = std::max(zhi, pelvis(f).z);
        }
        EXPECT_NEAR(mean, r.mean_speed_m_s, 0.02 * r.mean_speed_m_s) << "seed " << o.seed;
        EXPECT_GE(lo, 0.9 * mean) << "seed " << o.seed;
        EXPECT_LE(hi, 1.1 * mean) << "seed " << o.seed;
        EXPECT_GE(zhi - zlo, 15.0) << "seed " << o.seed;  // real walking: a few centimetres
        EXPECT_LE(zhi - zlo, 60.0) << "seed " << o.seed;
    }
}

// A foot on the floor does not slide. While it is flat (10-28% of the stride) HEE and TOE stand
// still; while it rolls over the heel (0-7%) and over the toe tip (36% to toe off) it turns about a
// fixed point on the floor: the point found from two frames (where the perpendicular bisectors of
// the HEE and TOE displacements meet) is at floor level, and every frame of the roll keeps both
// markers at their distances from it.
TEST(SynthPhysics, FeetDoNotSlideOnTheFloor) {
    for (const SynthOptions& o : walks(1000.0)) {
        const SynthResult r = synthesize_gait(o);
        for (const std::string side : {"Left", "Right"}) {
            const std::string hee = side.substr(0, 1) + "HEE", toe = side.substr(0, 1) + "TOE";
            for (const Stride& s : strides(r, side)) {
                const double len = static_cast<double>(s.next - s.strike);
                auto at = [&](double pct) { return s.strike + static_cast<std::size_t>(pct / 100.0 * len); };
                const P3 h0 = marker(r, hee, at(10)), t0 = marker(r, toe, at(10));
                for (std::size_t f = at(10); f <= at(28); ++f) {
                    const P3 h = marker(r, hee, f), t = marker(r, toe, f);
                    ASSERT_NEAR(h.x, h0.x, 0.01) << side << " flat foot, frame " << f;
                    ASSERT_NEAR(h.z, h0.z, 0.01) << side << " flat foot, frame " << f;
                    ASSERT_NEAR(t.x, t0.x, 0.01) << side << " flat foot, frame " << f;
                    ASSERT_NEAR(t.z, t0.z, 0.01) << side << " flat foot, frame " << f;
                }
                auto roll = [&](std::size_t a, std::size_t b, const char* what) {
                    // Rotation centre in the sagittal (x, z) plane from frames a and b, in coordinates
                    // relative to HEE at frame a (the products below would lose precision far from it).
                    const P3 o0 = marker(r, hee, a);
                    auto rel = [&](const std::string& l, std::size_t f) {
                        const P3 p = marker(r, l, f);
                        return P3{p.x - o0.x, p.y, p.z - o0.z};
                    };
                    const P3 ha = rel(hee, a), hb = rel(hee, b), ta = rel(toe, a), tb = rel(toe, b);
                    // (p - mid) . d = 0 for both markers' displacements d.
                    const double d1x = hb.x - ha.x, d1z = hb.z - ha.z, d2x = tb.x - ta.x, d2z = tb.z - ta.z;
                    const double c1 = d1x * (ha.x + hb.x) / 2 + d1z * (ha.z + hb.z) / 2;
                    const double c2 = d2x * (ta.x + tb.x) / 2 + d2z * (ta.z + tb.z) / 2;
                    const double det = d1x * d2z - d1z * d2x;
                    ASSERT_GT(std::abs(det), 1.0) << what;
                    const double px = (c1 * d2z - c2 * d1z) / det, pz = (d1x * c2 - d2x * c1) / det;
                    EXPECT_NEAR(pz + o0.z, 0.0, 0.1) << side << " " << what << " pivot height, stride from frame " << s.strike;
                    const double rh = std::hypot(ha.x - px, ha.z - pz), rt = std::hypot(ta.x - px, ta.z - pz);
                    for (std::size_t f = a; f <= b; ++f) {
                        const P3 h = rel(hee, f), t = rel(toe, f);
                        ASSERT_NEAR(std::hypot(h.x - px, h.z - pz), rh, 0.05) << side << " " << what << ", frame " << f;
                        ASSERT_NEAR(std::hypot(t.x - px, t.z - pz), rt, 0.05) << side << " " << what << ", frame " << f;
                    }
                };
                roll(s.strike, at(7), "heel rocker");
                roll(at(36), s.off - 1, "toe rocker");
            }
        }
    }
}

// Trial-to-trial variation (speed, cycle duration, amplitudes) keeps every walk physical: the
// generator rejects a walk whose sole goes below the floor or whose stance or swing is broken (a toe
// dragging in mid swing); none of these seeds may be rejected, and each walk has its contacts.
TEST(SynthPhysics, VariedWalksArePhysical) {
    for (double variation : {1.0, 2.0})
        for (unsigned seed = 1; seed <= 100; ++seed) {
            SynthOptions o;
            o.seed = seed;
            o.variation = variation;
            o.noise_mm = 0.0;
            SynthResult r;
            ASSERT_NO_THROW(r = synthesize_gait(o)) << "seed " << seed << " variation " << variation;
            EXPECT_GE(r.true_contacts.size(), 16u) << "seed " << seed << " variation " << variation;
            const double low = std::min(*std::min_element(r.left_sole_height_mm.begin(), r.left_sole_height_mm.end()),
                                        *std::min_element(r.right_sole_height_mm.begin(), r.right_sole_height_mm.end()));
            EXPECT_GE(low, -0.01) << "seed " << seed << " variation " << variation;
        }
}

TEST(SynthPhysics, JointCurvesHaveTheShapeOfNormalGait) {
    SynthOptions o;
    o.rate_hz = 1000.0;
    o.cycles = 3;
    const SynthResult r = synthesize_gait(o);
    const auto st = strides(r, "Left");
    ASSERT_GE(st.size(), 1u);
    const Stride s = st.front();
    const double len = static_cast<double>(s.next - s.strike);
    auto at = [&](std::size_t joint, double pct) { return r.true_clinical_deg[joint][s.strike + static_cast<std::size_t>(pct / 100.0 * len)]; };
    double loading = -1e9, swing_peak = -1e9, swing_peak_pct = 0, hip_min = 1e9, hip_max = -1e9, ankle_min = 1e9, ankle_max = -1e9;
    for (int pct = 0; pct < 100; ++pct) {
        if (pct <= 25) loading = std::max(loading, at(1, pct));
        if (at(1, pct) > swing_peak) swing_peak = at(1, pct), swing_peak_pct = pct;
        hip_min = std::min(hip_min, at(0, pct));
        hip_max = std::max(hip_max, at(0, pct));
        ankle_min = std::min(ankle_min, at(2, pct));
        ankle_max = std::max(ankle_max, at(2, pct));
    }
    EXPECT_GE(loading, 15.0);  // loading-response knee flexion 15-20 deg
    EXPECT_LE(loading, 20.0);
    EXPECT_NEAR(swing_peak, 60.0, 5.0);  // ~60 deg in initial/mid swing
    EXPECT_NEAR(swing_peak_pct, 73.0, 4.0);
    EXPECT_NEAR(at(0, 0), 30.0, 3.0);  // hip ~30 deg flexion at contact ...
    EXPECT_NEAR(hip_min, -10.0, 2.0);  // ... to ~-10 deg extension
    EXPECT_LE(hip_max, 37.0);
    EXPECT_GE(ankle_min, -16.0);  // ankle within about +-15 deg
    EXPECT_LE(ankle_max, 16.0);
    EXPECT_LE(at(1, 45), 8.0);  // the stance knee stays near extension through terminal stance
}

}  // namespace
