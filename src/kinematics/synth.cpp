// The synthetic gait generator (gaitcmp/synth.hpp). Everything is a function of the gait phase
// phi (0 = the leg's designed initial contact), so one cycle is tabulated once and every frame reads
// it; the per-frame work is a few trigonometric calls per leg.
#include "gaitcmp/synth.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "gaitcmp/error.hpp"

namespace gaitcmp {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// A smooth periodic bump (von Mises): 1 at phase mu, width ~sigma cycles, every derivative
// continuous across the cycle boundary (a wrapped Gaussian is not).
double bump(double phi, double mu, double sigma) {
    const double kappa = 1.0 / ((2.0 * kPi * sigma) * (2.0 * kPi * sigma));
    return std::exp(kappa * (std::cos(2.0 * kPi * (phi - mu)) - 1.0));
}

struct Amplitudes {
    double hip = 1.0, knee = 1.0, ankle = 1.0;
};

// C2 smoothstep on [0, 1] (0 and 1 with zero first and second derivatives at the ends), so curves
// pieced from it are smooth across the pieces.
double smoothstep(double t) {
    t = std::clamp(t, 0.0, 1.0);
    return t * t * t * (t * (6.0 * t - 15.0) + 10.0);
}

// The designed timing (fractions of the cycle, 0 = initial contact; Perry & Burnfield 2010, ch. 4):
// foot flat at 8% (end of the heel rocker), heel off at 30%, contralateral initial contact at 50%,
// toe off at 60%.
constexpr double kFootFlat = 0.08;
constexpr double kHeelOff = 0.30;
constexpr double kToeOff = 0.60;

// A smooth periodic curve through extrema (phase, value): C2 smoothstep pieces between them, so
// each keypoint is a turning point with zero slope and the curve repeats every cycle.
struct Key {
    double phase, value;
};
template <std::size_t N>
double through_keys(double phi, const std::array<Key, N>& k) {
    for (std::size_t i = 0; i < N; ++i) {
        const Key& a = k[i];
        const Key& b = k[(i + 1) % N];
        const double end = i + 1 < N ? b.phase : b.phase + 1.0;
        double p = phi;
        if (p < a.phase) p += 1.0;
        if (p >= a.phase && p < end) return a.value + (b.value - a.value) * smoothstep((p - a.phase) / (end - a.phase));
    }
    return k[0].value;
}

// Designed sagittal curves (degrees; phase in cycles, 0 = initial contact), after the features of
// normal gait in Perry & Burnfield (2010), ch. 4-6:
//  - hip: 30 deg flexion at initial contact, held through loading response, extending to -10 deg
//    at 50% (terminal stance), flexing to 35 deg at 87% and retracting to 30 deg at contact
//    (terminal swing: the retraction lowers the swing foot onto the floor);
double hip_flexion_deg(double phi, const Amplitudes& a) {
    static constexpr std::array<Key, 3> keys{{{0.0, 30.0}, {0.5, -10.0}, {0.87, 35.0}}};
    return a.hip * through_keys(phi, keys);
}
//  - knee: 5 deg at initial contact, ~18 deg loading-response flexion at 13%, 3-5 deg in mid and
//    terminal stance (the stance leg long), ~25 deg at toe off, ~60 deg peak flexion at 74%
//    (initial/mid swing, for toe clearance), back to ~5 deg in the last ~5% of swing;
double knee_flexion_deg(double phi, const Amplitudes& a) {
    // The pre-swing bump makes the knee flex faster around toe off than the swing peak alone.
    return a.knee * (3.0 + 15.0 * bump(phi, 0.13, 0.05) + 12.0 * bump(phi, 0.64, 0.04) + 57.0 * bump(phi, 0.745, 0.085));
}

// The foot's pitch (degrees above the horizontal, toe up > 0) while the floor sets it:
//  - ~14 deg toe up at initial contact, rolling over the heel to flat at 8% (heel rocker);
//  - flat until heel off (ankle rocker: the shank rotates over the flat foot, which is what
//    dorsiflexes the ankle);
//  - from heel off to 50% the heel rises (forefoot rocker) exactly as much as the other foot's
//    terminal-swing clearance needs (solved in synthesize_gait): the stance leg lengthens while
//    the swing leg's hip retracts and its knee extends to land;
//  - in double support, 50-60%, the floor closes the chain: the pitch is the one that keeps the
//    toe tip on the floor while the other foot is on it too (solved in synthesize_gait);
//  - after toe off it continues at its toe-off rate, blended into the swing curve below.
struct PitchPlan {
    double at_toe_off_deg = -40.0, rate_at_toe_off_deg = -300.0;  // degrees, degrees per cycle
};
double stance_foot_pitch_deg(double phi, const Amplitudes& a, const PitchPlan& plan) {
    if (phi < kFootFlat) return a.ankle * 14.0 * (1.0 - smoothstep(phi / kFootFlat));
    if (phi < kHeelOff) return 0.0;
    if (phi < 0.5) return 0.0;  // set by the contralateral swing foot's clearance (synthesize_gait)
    if (phi < 0.86) return plan.at_toe_off_deg + plan.rate_at_toe_off_deg * (phi - kToeOff);
    return a.ankle * 14.0;  // the pitch at initial contact, approached from the swing curve
}
//  - ankle dorsiflexion in swing, where the ankle muscles set it: plantarflexion just after toe
//    off, ~9 deg dorsiflexion by mid swing so the toe clears the floor where the swing foot is
//    lowest (~80%), then the stance pitch of initial contact (ankle about neutral) takes over.
double swing_ankle_deg(double phi, const Amplitudes& a) { return a.ankle * (-10.0 * bump(phi, 0.61, 0.035) + 9.0); }
// Weight of the stance pitch: 1 in stance, 0 in mid swing, C2 transitions in early and late swing.
double stance_weight(double phi) {
    if (phi < kToeOff) return 1.0;
    if (phi < 0.70) return 1.0 - smoothstep((phi - kToeOff) / (0.70 - kToeOff));
    if (phi < 0.86) return 0.0;
    return smoothstep((phi - 0.86) / (1.0 - 0.86));
}

struct V3 {
    double x = 0, y = 0, z = 0;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double angle_deg(V3 a, V3 b) {
    const double c = dot(a, b) / std::sqrt(dot(a, a) * dot(b, b));
    return std::acos(std::clamp(c, -1.0, 1.0)) / kDeg;
}

// Body dimensions as fractions of height (Winter 2009, table 4.1; pelvis and trunk landmarks set
// to plausible Plug-in Gait placements).
struct Body {
    double thigh_mm, shank_mm, foot_mm, ankle_height_mm;
    double hip_half_width_mm, knee_marker_out_mm, ankle_marker_out_mm;
    double pelvis_tilt_deg = 10.0;  // anterior tilt, Plug-in Gait's usual ~10 deg
    explicit Body(double height_mm)
        : thigh_mm(0.245 * height_mm),
          shank_mm(0.246 * height_mm),
          foot_mm(0.152 * height_mm),
          ankle_height_mm(0.039 * height_mm),
          hip_half_width_mm(0.05 * height_mm),
          knee_marker_out_mm(0.045 * height_mm),
          ankle_marker_out_mm(0.035 * height_mm) {}
};

// One leg in the pelvis-origin frame (x forward, y left, z up; origin = mid-point of the hip joints).
struct Leg {
    V3 thi, kne, tib, ank, hee, toe;  // markers
    V3 heel_sole, toe_sole;           // floor contact points
    double hip_deg, knee_deg, ankle_deg;
};

// pitch_deg: the foot's pitch when the floor closes the chain (double support), else NaN.
Leg leg_at(const Body& b, double phi, double side /* +1 left, -1 right */, const Amplitudes& amp, const PitchPlan& plan,
           double pitch_deg = std::numeric_limits<double>::quiet_NaN()) {
    Leg L{};
    L.hip_deg = hip_flexion_deg(phi, amp);
    L.knee_deg = knee_flexion_deg(phi, amp);
    // Absolute segment angles from the downward vertical, positive forward: the thigh is flexed
    // relative to the (anteriorly tilted) pelvis, the shank relative to the thigh. The foot's
    // forward axis (perpendicular to the shank at neutral dorsiflexion) has pitch th_f above the
    // horizontal: the stance pitch while the floor sets it, shank + swing ankle in swing.
    const double th_t_deg = L.hip_deg - b.pelvis_tilt_deg;
    const double th_s_deg = th_t_deg - L.knee_deg;
    const double w = stance_weight(phi);
    const double th_f_deg = std::isfinite(pitch_deg) ? pitch_deg
                            : w * stance_foot_pitch_deg(phi, amp, plan) + (1.0 - w) * (th_s_deg + swing_ankle_deg(phi, amp));
    L.ankle_deg = th_f_deg - th_s_deg;
    const double th_t = th_t_deg * kDeg, th_s = th_s_deg * kDeg, th_f = th_f_deg * kDeg;
    const V3 d_t{std::sin(th_t), 0, -std::cos(th_t)};
    const V3 d_s{std::sin(th_s), 0, -std::cos(th_s)};
    const V3 f{std::cos(th_f), 0, std::sin(th_f)};
    const V3 u{-std::sin(th_f), 0, std::cos(th_f)};
    const V3 hip{0, side * b.hip_half_width_mm, 0};
    const V3 knee = hip + b.thigh_mm * d_t;
    const V3 ankle = knee + b.shank_mm * d_s;
    const V3 knee_out{0, side * b.knee_marker_out_mm, 0};
    const V3 ankle_out{0, side * b.ankle_marker_out_mm, 0};
    // THI/KNE share one lateral offset and TIB/ANK another, so KNE->THI and TIB->ANK lie in
    // sagittal planes (the paper knee is then exactly 180 - flexion); HEE and TOE sit at the same
    // height in the foot frame (HEE->TOE is the foot's forward axis, paper ankle = 90 - dorsiflexion).
    // HEE is on the back of the calcaneus, TOE over the second metatarsal head (Plug-in Gait).
    L.thi = hip + 0.6 * b.thigh_mm * d_t + knee_out;
    L.kne = knee + knee_out;
    L.tib = knee + 0.6 * b.shank_mm * d_s + ankle_out;
    L.ank = ankle + ankle_out;
    L.hee = ankle - 0.26 * b.foot_mm * f - 0.6 * b.ankle_height_mm * u;
    L.toe = ankle + 0.50 * b.foot_mm * f - 0.6 * b.ankle_height_mm * u;
    // The rigid, flat sole touches the floor at the back of the heel (heel rocker), lies flat
    // (ankle rocker), then rolls over its front end, the toe tip (forefoot and toe rockers).
    L.heel_sole = ankle - 0.22 * b.foot_mm * f - b.ankle_height_mm * u;
    L.toe_sole = ankle + 0.68 * b.foot_mm * f - b.ankle_height_mm * u;
    return L;
}

// Pelvis and trunk markers in the pelvis-origin frame. The pelvis is tilted anteriorly; the trunk
// stays upright.
struct Torso {
    V3 lasi, rasi, lpsi, rpsi, c7, t10, clav, strn, rbak;
};
Torso torso(const Body& b, double height_mm) {
    const double a = b.pelvis_tilt_deg * kDeg;
    // Tilt about the medio-lateral axis, front down.
    auto tilt = [a](V3 p) { return V3{p.x * std::cos(a) + p.z * std::sin(a), p.y, p.z * std::cos(a) - p.x * std::sin(a)}; };
    const double H = height_mm;
    Torso t{};
    t.lasi = tilt({0.035 * H, 0.07 * H, 0.05 * H});
    t.rasi = tilt({0.035 * H, -0.07 * H, 0.05 * H});
    t.lpsi = tilt({-0.09 * H, 0.028 * H, 0.05 * H});
    t.rpsi = tilt({-0.09 * H, -0.028 * H, 0.05 * H});
    t.c7 = {-0.02 * H, 0, 0.37 * H};
    t.t10 = {-0.07 * H, 0, 0.24 * H};
    t.clav = {0.07 * H, 0, 0.32 * H};
    t.strn = {0.08 * H, 0, 0.25 * H};
    t.rbak = {-0.06 * H, -0.07 * H, 0.30 * H};
    return t;
}

double lowest_sole_z(const Leg& l) { return std::min(l.heel_sole.z, l.toe_sole.z); }

// The pitch (degrees) that puts the toe tip of leg `l` at height z_mm (pelvis frame), its ankle
// joint fixed: 0.68 F sin(p) - h cos(p) = z - ankle_z, the branch near horizontal.
double toe_on_floor_pitch_deg(const Body& b, const Leg& l, double z_mm) {
    const double a = 0.68 * b.foot_mm, h = b.ankle_height_mm;
    const double r = std::hypot(a, h);
    return (std::atan2(h, a) + std::asin(std::clamp((z_mm - l.ank.z) / r, -1.0, 1.0))) / kDeg;
}

double wrap01(double p) { return p - std::floor(p); }

// The swing foot's designed height above the floor in terminal swing (mm; swing phase s, landing
// at s = 1): a plateau of kClearanceMm that the heel leaves only in the last few percent, landing
// with zero vertical speed relative to the floor (c(1) = c'(1) = 0).
constexpr double kClearanceMm = 18.0;
double terminal_swing_clearance_mm(double s) {
    const double d = 1.0 - s;
    return kClearanceMm * (1.0 - std::exp(-20000.0 * d * d / kClearanceMm));
}

// A smooth minimum: within tau * ln 2 of min(a, b), and equal to it to within tau * exp(-|a - b| / tau).
double soft_min(double a, double b, double tau) {
    const double m = std::min(a, b);
    return m - tau * std::log(std::exp((m - a) / tau) + std::exp((m - b) / tau));
}

}  // namespace

std::vector<std::string> synth_base_marker_labels() {
    return {"LASI", "RASI", "LPSI", "RPSI", "LTHI", "LKNE", "LTIB", "LANK", "LHEE", "LTOE", "RTHI",
            "RKNE", "RTIB", "RANK", "RHEE", "RTOE", "C7",   "T10",  "CLAV", "STRN", "RBAK"};
}

SynthResult synthesize_gait(const SynthOptions& o) {
    const std::string src = "synth";
    if (!(o.rate_hz >= 1.0 && o.rate_hz <= 10000.0)) throw Error(src, fmt::format("rate {} Hz out of range [1, 10000]", o.rate_hz));
    if (!(o.speed_m_s >= 0.2 && o.speed_m_s <= 5.0)) throw Error(src, fmt::format("speed {} m/s out of range [0.2, 5]", o.speed_m_s));
    if (!(o.height_m >= 0.5 && o.height_m <= 2.5)) throw Error(src, fmt::format("height {} m out of range [0.5, 2.5]", o.height_m));
    if (!(o.variation >= 0.0 && o.variation <= 5.0)) throw Error(src, fmt::format("variation {} out of range [0, 5]", o.variation));
    if (o.frames == 0 && (o.cycles < 1 || o.cycles > 10000)) throw Error(src, fmt::format("cycles {} out of range [1, 10000]", o.cycles));
    if (o.frames > 10'000'000) throw Error(src, "more than 10 000 000 frames");
    const std::vector<std::string> base = synth_base_marker_labels();
    if (o.markers != 0 && o.markers < base.size())
        throw Error(src, fmt::format("--markers {}: the model writes at least {} markers", o.markers, base.size()));
    if (o.markers > 10000) throw Error(src, "more than 10 000 markers");

    std::mt19937 rng(o.seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    const double v = o.variation;
    // Trial-to-trial differences of one healthy subject (Kadaba et al. 1989 report within-subject
    // sagittal repeatability of a few degrees; speed differs by a few percent between trials).
    Amplitudes amp;
    amp.hip = 1.0 + 0.06 * v * normal(rng);
    amp.knee = 1.0 + 0.06 * v * normal(rng);
    amp.ankle = 1.0 + 0.06 * v * normal(rng);
    const double speed_mm_s = 1000.0 * o.speed_m_s * (1.0 + 0.05 * v * normal(rng));
    const double noise_mm = o.noise_mm >= 0.0 ? o.noise_mm : 0.5 * v;
    const double start_phase = wrap01(o.start_phase + 0.05 * v * normal(rng));

    const double height_mm = 1000.0 * o.height_m;
    const Body body(height_mm);
    const Torso tor = torso(body, height_mm);

    // Both legs at left phase phi (right phase phi + 0.5), in the pelvis frame. In double support
    // the trailing foot's pitch is the one that keeps its toe tip level with the leading foot's
    // lowest sole point, so both rest on the floor (a rigid model with prescribed angles would
    // otherwise lift one of them or push it through the floor).
    PitchPlan plan;
    auto legs_with = [&](double phi, const PitchPlan& pp) {
        const double pl = wrap01(phi), pr = wrap01(phi + 0.5);
        Leg l = leg_at(body, pl, +1, amp, pp), r = leg_at(body, pr, -1, amp, pp);
        // Terminal stance (heel off to contralateral contact): the heel rises as much as the other
        // foot's clearance needs, the stance foot staying flat while it is not needed. The swing
        // foot's lowest point is taken as a smooth minimum of its heel and toe (at most 2 mm below
        // the true one, exact at landing) so the stance pitch has no corner where they swap; the
        // heel rise fades in over 6% after heel off.
        auto terminal = [&](double ps, const Leg& stance, const Leg& swing, double side) {
            const double low = soft_min(swing.heel_sole.z, swing.toe_sole.z, 3.0);
            const double z = low - terminal_swing_clearance_mm(ps + 0.5);
            const double rise = smoothstep((ps - kHeelOff) / 0.06);
            return leg_at(body, ps, side, amp, pp, rise * soft_min(0.0, toe_on_floor_pitch_deg(body, stance, z), 0.5));
        };
        if (pl >= kHeelOff && pl < 0.5) l = terminal(pl, l, r, +1);
        else if (pr >= kHeelOff && pr < 0.5) r = terminal(pr, r, l, -1);
        if (pr >= 0.5 && pr < kToeOff) r = leg_at(body, pr, -1, amp, pp, toe_on_floor_pitch_deg(body, r, lowest_sole_z(l)));
        else if (pl >= 0.5 && pl < kToeOff) l = leg_at(body, pl, +1, amp, pp, toe_on_floor_pitch_deg(body, l, lowest_sole_z(r)));
        return std::make_pair(l, r);
    };
    // The trailing pitch and its rate at toe off (left phase 0.1, right 0.6) start the early-swing
    // piece, so the pitch is continuous there; at contralateral contact (right phase 0.5) the
    // terminal-stance solution meets the double-support one because the clearance is then zero.
    {
        auto trailing_pitch = [&](double phi_l) {
            const Leg l = leg_at(body, phi_l, +1, amp, plan), r = leg_at(body, phi_l + 0.5, -1, amp, plan);
            return toe_on_floor_pitch_deg(body, r, lowest_sole_z(l));
        };
        constexpr double kEps = 1e-6;
        plan.at_toe_off_deg = trailing_pitch(kToeOff - 0.5);
        plan.rate_at_toe_off_deg = (plan.at_toe_off_deg - trailing_pitch(kToeOff - 0.5 - kEps)) / kEps;
    }
    auto legs = [&](double phi) { return legs_with(phi, plan); };
    // Which foot is in its designed stance at left phase phi.
    auto in_stance = [](double phi) { return wrap01(phi) < kToeOff; };

    // One cycle tabulated: the pelvis's forward displacement X(phi) that keeps the supporting
    // feet's contact points from sliding (in double support each slides half of the difference,
    // 18.5 mm on the nominal walk: the chain is closed in height only), with X(0) = 0 and
    // X(1) = stride length.
    constexpr std::size_t kSteps = 4000;
    std::vector<double> table_x(kSteps + 1, 0.0);
    {
        auto contact_x = [](const Leg& now, const Leg& before) {
            const bool heel = now.heel_sole.z <= now.toe_sole.z;
            return heel ? now.heel_sole.x - before.heel_sole.x : now.toe_sole.x - before.toe_sole.x;
        };
        for (std::size_t i = 1; i <= kSteps; ++i) {
            const double p0 = static_cast<double>(i - 1) / kSteps, p1 = static_cast<double>(i) / kSteps;
            const double mid = 0.5 * (p0 + p1);
            const auto [l1, r1] = legs(p1);
            const auto [l0, r0] = legs(p0);
            double slide = 0.0;
            int feet = 0;
            if (in_stance(mid)) slide += contact_x(l1, l0), ++feet;
            if (in_stance(mid + 0.5)) slide += contact_x(r1, r0), ++feet;
            table_x[i] = table_x[i - 1] - slide / feet;
        }
    }
    const double stride_mm = table_x[kSteps];
    if (!(stride_mm > 100.0)) throw Error(src, "the model produced no forward progression");
    const double cycle_s = stride_mm / speed_mm_s;
    auto pelvis_x = [&](double phase_total) {
        const double c = std::floor(phase_total);
        const double f = (phase_total - c) * kSteps;
        const auto i = std::min<std::size_t>(static_cast<std::size_t>(f), kSteps - 1);
        const double w = f - static_cast<double>(i);
        return c * stride_mm + (1.0 - w) * table_x[i] + w * table_x[i + 1];
    };

    std::size_t n = o.frames;
    if (n == 0) n = static_cast<std::size_t>(std::llround(o.cycles * cycle_s * o.rate_hz)) + 1;

    SynthResult res;
    res.cycle_duration_s = cycle_s;
    res.stride_length_mm = stride_mm;
    res.mean_speed_m_s = speed_mm_s / 1000.0;
    res.noise_mm = noise_mm;
    res.angle_names = {"LHip", "LKnee", "LAnkle", "RHip", "RKnee", "RAnkle"};
    res.true_angles_deg.assign(6, std::vector<double>(n));
    res.true_clinical_deg.assign(6, std::vector<double>(n));
    res.left_on_ground.assign(n, 0);
    res.right_on_ground.assign(n, 0);
    res.left_sole_height_mm.assign(n, 0.0);
    res.right_sole_height_mm.assign(n, 0.0);

    Trial& t = res.trial;
    t.source = "synth";
    t.point_rate_hz = o.rate_hz;
    t.first_frame = 1;
    t.frame_count = n;
    t.point_units = "mm";
    t.point_labels = base;
    const std::size_t total_markers = std::max(o.markers, base.size());
    for (std::size_t i = base.size(); i < total_markers; ++i) t.point_labels.push_back(fmt::format("EXTRA{:03}", i - base.size() + 1));
    t.point_descriptions.assign(t.point_labels.size(), "");
    t.allocate_points();
    std::fill(t.valid.begin(), t.valid.end(), std::uint8_t{1});
    std::fill(t.residual.begin(), t.residual.end(), 0.0f);

    std::array<V3, 21> pts{};
    for (std::size_t f = 0; f < n; ++f) {
        const double time_s = static_cast<double>(f) / o.rate_hz;
        const double phase_total = start_phase + time_s / cycle_s;
        const auto [l, r] = legs(phase_total);
        const double low_l = lowest_sole_z(l), low_r = lowest_sole_z(r);
        // The supporting foot (both in double support, where low_l == low_r) rests on the floor, z = 0.
        const double pz = -std::min(low_l, low_r);
        const V3 P{pelvis_x(phase_total), 0.0, pz};
        pts = {tor.lasi, tor.rasi, tor.lpsi, tor.rpsi, l.thi, l.kne, l.tib, l.ank, l.hee, l.toe, r.thi,
               r.kne, r.tib, r.ank, r.hee, r.toe, tor.c7,  tor.t10, tor.clav, tor.strn, tor.rbak};
        for (auto& p : pts) p = p + P;

        // Ground truth, in double precision from the exact marker positions (paper preset).
        const V3 &lasi = pts[0], &rasi = pts[1], &clav = pts[18];
        res.true_angles_deg[0][f] = angle_deg(clav - lasi, pts[5] - pts[4]);
        res.true_angles_deg[3][f] = angle_deg(clav - rasi, pts[11] - pts[10]);
        res.true_angles_deg[1][f] = 180.0 - l.knee_deg;
        res.true_angles_deg[4][f] = 180.0 - r.knee_deg;
        res.true_angles_deg[2][f] = 90.0 - l.ankle_deg;
        res.true_angles_deg[5][f] = 90.0 - r.ankle_deg;
        res.true_clinical_deg[0][f] = l.hip_deg;
        res.true_clinical_deg[1][f] = l.knee_deg;
        res.true_clinical_deg[2][f] = l.ankle_deg;
        res.true_clinical_deg[3][f] = r.hip_deg;
        res.true_clinical_deg[4][f] = r.knee_deg;
        res.true_clinical_deg[5][f] = r.ankle_deg;
        res.left_sole_height_mm[f] = low_l + pz;
        res.right_sole_height_mm[f] = low_r + pz;
        res.left_on_ground[f] = res.left_sole_height_mm[f] <= o.contact_tolerance_mm ? 1 : 0;
        res.right_on_ground[f] = res.right_sole_height_mm[f] <= o.contact_tolerance_mm ? 1 : 0;

        for (std::size_t m = 0; m < total_markers; ++m) {
            V3 p = m < pts.size() ? pts[m] : P + V3{0, 0, 10.0 * static_cast<double>(m - pts.size() + 1)};
            if (noise_mm > 0) p = p + V3{noise_mm * normal(rng), noise_mm * normal(rng), noise_mm * normal(rng)};
            float* xyz = t.xyz.data() + (m * n + f) * 3;
            xyz[0] = static_cast<float>(p.x);
            xyz[1] = static_cast<float>(p.y);
            xyz[2] = static_cast<float>(p.z);
        }
    }
    // Contacts: a foot strikes at the first frame on the ground and leaves at the first frame off it.
    auto contacts = [&](const std::vector<std::uint8_t>& on, const char* side) {
        for (std::size_t f = 1; f < n; ++f) {
            if (on[f] == on[f - 1]) continue;
            SynthContact c;
            c.side = side;
            c.label = on[f] ? "Foot Strike" : "Foot Off";
            c.frame_number = static_cast<int>(f) + 1;
            c.time_s = static_cast<double>(f) / o.rate_hz;
            res.true_contacts.push_back(std::move(c));
        }
    };
    contacts(res.left_on_ground, "Left");
    contacts(res.right_on_ground, "Right");
    std::stable_sort(res.true_contacts.begin(), res.true_contacts.end(),
                     [](const SynthContact& a, const SynthContact& b) { return a.frame_number < b.frame_number; });
    // The C3D EVENT group holds at most 255 events (C3D user guide, parameter dimensions < 256).
    const std::size_t written = std::min<std::size_t>(res.true_contacts.size(), 255);
    if (written < res.true_contacts.size())
        t.warnings.push_back(fmt::format("{} contacts; only the first 255 are written as events", res.true_contacts.size()));
    for (std::size_t i = 0; i < written; ++i) {
        const SynthContact& c = res.true_contacts[i];
        Event e;
        e.context = c.side;
        e.label = c.label;
        e.description = c.label == "Foot Strike" ? "The instant the heel strikes the ground" : "The instant the toe leaves the ground";
        e.subject = "synth";
        e.time_s = c.time_s;
        e.frame_number = c.frame_number;
        e.icon_id = c.label == "Foot Strike" ? 1 : 2;
        e.in_group = true;
        t.events.push_back(std::move(e));
    }
    return res;
}

}  // namespace gaitcmp
