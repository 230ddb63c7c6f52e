// The synthetic walk's physics, against the values it was designed to (docs/angles.md, "Synthetic gait";
// gaitcmp/synth.hpp): the published features of normal gait (Perry & Burnfield 2010, ch. 4-6) and
// the ground contacts read back from the model's own sole heights.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gaitcmp/error.hpp"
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
// still; while it rolls over the heel (0-7%) and over the ball (36-49%, the toes flat on the floor)
// it turns about a fixed point on the floor: the point found from two frames (where the
// perpendicular bisectors of the HEE and TOE displacements meet) is at floor level, and every frame
// of the roll keeps both markers at their distances from it. While the toes peel off (51% to toe
// off) that ball point, carried with the foot, rises on a circle round a fixed point on the floor
// (the toe tip, found from three frames).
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
                // Sagittal (x, z) positions relative to HEE at frame `a` (the products below would lose
                // precision far from it).
                struct P2 {
                    double x, z;
                };
                auto rel = [&](const std::string& l, std::size_t f, std::size_t a) {
                    const P3 p = marker(r, l, f), o0 = marker(r, hee, a);
                    return P2{p.x - o0.x, p.z - o0.z};
                };
                // Where the perpendicular bisectors of the displacements a0->a1 and b0->b1 meet.
                auto centre = [](P2 a0, P2 a1, P2 b0, P2 b1, P2& c) {
                    const double d1x = a1.x - a0.x, d1z = a1.z - a0.z, d2x = b1.x - b0.x, d2z = b1.z - b0.z;
                    const double c1 = d1x * (a0.x + a1.x) / 2 + d1z * (a0.z + a1.z) / 2;
                    const double c2 = d2x * (b0.x + b1.x) / 2 + d2z * (b0.z + b1.z) / 2;
                    const double det = d1x * d2z - d1z * d2x;
                    c = {(c1 * d2z - c2 * d1z) / det, (d1x * c2 - d2x * c1) / det};
                    return std::abs(det) > 1.0;
                };
                // The rotation centre of a roll from frame a to b, relative to HEE at a, checked.
                auto roll = [&](std::size_t a, std::size_t b, const char* what) {
                    P2 c{};
                    EXPECT_TRUE(centre(rel(hee, a, a), rel(hee, b, a), rel(toe, a, a), rel(toe, b, a), c)) << what;
                    EXPECT_NEAR(c.z + marker(r, hee, a).z, 0.0, 0.1) << side << " " << what << " pivot height, stride from frame " << s.strike;
                    const P2 ha = rel(hee, a, a), ta = rel(toe, a, a);
                    const double rh = std::hypot(ha.x - c.x, ha.z - c.z), rt = std::hypot(ta.x - c.x, ta.z - c.z);
                    double worst = 0.0;
                    std::size_t worst_frame = a;
                    for (std::size_t f = a; f <= b; ++f) {
                        const P2 h = rel(hee, f, a), t = rel(toe, f, a);
                        const double dev = std::max(std::abs(std::hypot(h.x - c.x, h.z - c.z) - rh), std::abs(std::hypot(t.x - c.x, t.z - c.z) - rt));
                        if (dev > worst) worst = dev, worst_frame = f;
                    }
                    EXPECT_LE(worst, 0.05) << side << " " << what << ", frame " << worst_frame;
                    return c;
                };
                roll(s.strike, at(7), "heel rocker");
                const std::size_t fa = at(36);
                const P2 ball = roll(fa, at(49), "forefoot rocker");
                // The ball in the foot's frame (along HEE->TOE and across it), then carried with the foot.
                const P2 h = rel(hee, fa, fa), t = rel(toe, fa, fa);
                const double ax = t.x - h.x, az = t.z - h.z, l2 = ax * ax + az * az;
                const double u = ((ball.x - h.x) * ax + (ball.z - h.z) * az) / l2, v = ((ball.z - h.z) * ax - (ball.x - h.x) * az) / l2;
                auto ball_at = [&](std::size_t f) {
                    const P2 hf = rel(hee, f, fa), tf = rel(toe, f, fa);
                    const double bx = tf.x - hf.x, bz = tf.z - hf.z;
                    return P2{hf.x + u * bx - v * bz, hf.z + u * bz + v * bx};
                };
                const std::size_t p0 = at(51), p2 = s.off - 1, p1 = (p0 + p2) / 2;
                const double floor_z = -marker(r, hee, fa).z;
                EXPECT_NEAR(ball_at(p0).z, floor_z, 1.0) << side << " ball on the floor as the toes start to peel";
                EXPECT_GT(ball_at(p2).z - floor_z, 20.0) << side << " ball lifted by toe off";
                P2 tip{};
                ASSERT_TRUE(centre(ball_at(p0), ball_at(p1), ball_at(p1), ball_at(p2), tip)) << side << " toe peel";
                EXPECT_NEAR(tip.z, floor_z, 0.1) << side << " toe tip height, stride from frame " << s.strike;
                const double radius = std::hypot(ball_at(p0).x - tip.x, ball_at(p0).z - tip.z);
                double worst = 0.0;
                std::size_t worst_frame = p0;
                for (std::size_t f = p0; f <= p2; ++f) {
                    const double dev = std::abs(std::hypot(ball_at(f).x - tip.x, ball_at(f).z - tip.z) - radius);
                    if (dev > worst) worst = dev, worst_frame = f;
                }
                EXPECT_LE(worst, 0.05) << side << " toe peel, frame " << worst_frame;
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

// The walker's stride follows its height, not its speed: a speed that would make it step at a
// cadence no one walks at (outside 40-180 steps/min) is refused, naming the speeds that fit.
TEST(SynthPhysics, ASpeedGivingACadenceNoOneWalksAtIsRefused) {
    const double stride_m = synthesize_gait(SynthOptions{}).stride_length_mm / 1000.0;
    for (double speed : {5.0, 0.2}) {
        SynthOptions o;
        o.speed_m_s = speed;
        try {
            synthesize_gait(o);
            ADD_FAILURE() << "speed " << speed << " accepted";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("steps/min, not walking (40-180)"), std::string::npos) << e.what();
        }
    }
    // Just inside the limits: accepted, at the cadence asked.
    for (double cadence : {41.0, 179.0}) {
        SynthOptions o;
        o.speed_m_s = stride_m * cadence / 120.0;
        const SynthResult r = synthesize_gait(o);
        EXPECT_NEAR(120.0 / r.cycle_duration_s, cadence, 1e-6);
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
    EXPECT_GE(ankle_min, -21.0);  // peak plantar flexion 15-20 deg around toe off / initial swing ...
    EXPECT_LE(ankle_min, -10.0);
    EXPECT_LE(ankle_max, 16.0);  // ... and dorsiflexion within about 15 deg
    EXPECT_LE(at(1, 45), 8.0);  // the stance knee stays near extension through terminal stance
}

}  // namespace
