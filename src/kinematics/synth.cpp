// The synthetic gait generator (gaitcmp/synth.hpp). Everything is a function of the gait phase
// (0 = a leg's initial contact); the per-frame work is a few trigonometric calls and two
// closed-form inverse-kinematics solutions per leg.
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
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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
//  - hip, the swing leg's (in stance the floor and the pelvis set the thigh, see Walker): -10 deg
//    extension at 50%, flexing to 35 deg at 87% and retracting to 30 deg at contact (terminal
//    swing: the retraction lowers the swing foot onto the floor);
double hip_flexion_deg(double phi, const Amplitudes& a) {
    static constexpr std::array<Key, 3> keys{{{0.0, 30.0}, {0.5, -10.0}, {0.87, 35.0}}};
    return a.hip * through_keys(phi, keys);
}
//  - knee, in stance and swing: 5 deg at initial contact, ~18 deg loading-response flexion at
//    13%, 3-5 deg in mid and terminal stance (the stance leg long), ~40 deg at toe off, ~60 deg
//    peak flexion at ~71% (initial/mid swing, for toe clearance), back to ~5 deg in the last ~5% of
//    swing;
double knee_flexion_deg(double phi, const Amplitudes& a) {
    // The pre-swing bump flexes the knee to ~40 deg by toe off (Perry & Burnfield), which pitches the
    // trailing foot down ~50 deg there.
    return a.knee * (3.0 + 15.0 * bump(phi, 0.13, 0.05) + 25.0 * bump(phi, 0.615, 0.05) + 54.0 * bump(phi, 0.73, 0.08));
}
//  - the foot's pitch at initial contact (toe up), rolling over the heel to flat at 8%;
double heel_rocker_pitch_deg(double phi, const Amplitudes& a) { return a.ankle * 14.0 * (1.0 - smoothstep(phi / kFootFlat)); }
//  - ankle dorsiflexion in swing, where the ankle muscles set it: plantarflexion just after toe
//    off, ~9 deg dorsiflexion by mid swing so the toe clears the floor where the swing foot is
//    lowest (~80%), then the pitch of initial contact (ankle about neutral) takes over.
double swing_ankle_deg(double phi, const Amplitudes& a) { return a.ankle * (-10.0 * bump(phi, 0.61, 0.035) + 9.0); }
// Weight of the stance values in swing (hip, foot pitch): 1 at toe off, 0 from 70% of the cycle,
// a C2 transition between; the foot pitch's weight returns to 1 from 86% to contact.
double early_swing_weight(double phi) { return phi < 0.70 ? 1.0 - smoothstep((phi - kToeOff) / (0.70 - kToeOff)) : 0.0; }
double pitch_weight(double phi) { return phi < 0.86 ? early_swing_weight(phi) : smoothstep((phi - 0.86) / (1.0 - 0.86)); }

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
    // The sole, ankle_height below the ankle joint, runs from the back of the heel, 0.22 foot
    // lengths behind the ankle joint, to the toe tip, 0.78 in front of it (the whole foot length:
    // Winter's 0.152 x height). It has two segments: the foot, rigid, from the heel to the ball
    // (the metatarsal heads, under TOE, 0.50 foot lengths in front of the ankle), and the toes,
    // from the ball to the tip, hinged at the ball (metatarsophalangeal joint).
    double heel_back_mm() const { return 0.22 * foot_mm; }
    double ball_front_mm() const { return 0.50 * foot_mm; }
    double toe_front_mm() const { return 0.78 * foot_mm; }
    double toe_length_mm() const { return toe_front_mm() - ball_front_mm(); }
    double sole_mm() const { return heel_back_mm() + toe_front_mm(); }
    // Hip-joint-to-ankle-joint distance at a knee flexion.
    double reach_mm(double knee_deg) const {
        return std::sqrt(thigh_mm * thigh_mm + shank_mm * shank_mm + 2.0 * thigh_mm * shank_mm * std::cos(knee_deg * kDeg));
    }
};

// A leg's joint angles: hip flexion (thigh relative to the pelvis), knee flexion, the foot's pitch
// above the horizontal (toe up > 0) and the toes' extension relative to the foot (up > 0), all
// degrees.
struct Pose {
    double hip_deg, knee_deg, pitch_deg, toe_deg = 0.0;
};

// One leg in the pelvis frame (x forward, y left, z up; origin = mid-point of the hip joints).
struct Leg {
    V3 thi, kne, tib, ank, hee, toe;  // markers
    V3 heel_sole, ball_sole, toe_sole;  // the sole's heel, ball and toe tip
    double hip_deg, knee_deg, ankle_deg;
};

Leg place_leg(const Body& b, const Pose& pose, double side /* +1 left, -1 right */) {
    Leg L{};
    L.hip_deg = pose.hip_deg;
    L.knee_deg = pose.knee_deg;
    // Absolute segment angles from the downward vertical, positive forward: the thigh is flexed
    // relative to the (anteriorly tilted) pelvis, the shank relative to the thigh. The foot's
    // forward axis (perpendicular to the shank at neutral dorsiflexion) has pitch th_f.
    const double th_t_deg = pose.hip_deg - b.pelvis_tilt_deg;
    const double th_s_deg = th_t_deg - pose.knee_deg;
    L.ankle_deg = pose.pitch_deg - th_s_deg;
    const double th_t = th_t_deg * kDeg, th_s = th_s_deg * kDeg, th_f = pose.pitch_deg * kDeg;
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
    L.heel_sole = ankle - b.heel_back_mm() * f - b.ankle_height_mm * u;
    L.ball_sole = ankle + b.ball_front_mm() * f - b.ankle_height_mm * u;
    const double th_toe = (pose.pitch_deg + pose.toe_deg) * kDeg;
    L.toe_sole = L.ball_sole + b.toe_length_mm() * V3{std::cos(th_toe), 0, std::sin(th_toe)};
    return L;
}

// Pelvis and trunk markers in the pelvis frame. The pelvis is tilted anteriorly; the trunk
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

double wrap01(double p) { return p - std::floor(p); }

// The swing foot's designed height above the floor in terminal swing (mm; swing phase s, landing
// at s = 1): a plateau of kClearanceMm that the heel leaves only in the last few percent, landing
// at kLandingMmPerCycle (c(1) = 0, -c'(1) = kClearanceMm k): 100 mm/s in a 1 s cycle, where the
// Vicon trials' HEE markers descend at 10-210 mm/s at their foot strikes. A landing with zero
// vertical speed would leave the heel within marker noise of the floor for frames before contact.
constexpr double kClearanceMm = 18.0;
constexpr double kLandingMmPerCycle = 100.0;
double terminal_swing_clearance_mm(double s) {
    const double d = 1.0 - s;
    return kClearanceMm * (1.0 - std::exp(-278.0 * d * d - kLandingMmPerCycle / kClearanceMm * d));
}

// A smooth minimum: within tau * ln 2 of min(a, b), and equal to it to within tau * exp(-|a - b| / tau).
double soft_min(double a, double b, double tau) {
    const double m = std::min(a, b);
    return m - tau * std::log(std::exp((m - a) / tau) + std::exp((m - b) / tau));
}

// Sagittal points (x forward, z up) for the stance solutions below.
struct P2 {
    double x = 0, z = 0;
};

// The walking model. The pelvis (hip-joint centre) moves forward at a prescribed, nearly constant
// speed: X(phase) = S (phase + a / (4 pi) sin(4 pi (phase - 0.05))), S the stride length, so its
// speed is v (1 + a cos(...)), fastest in the middle of each double support and slowest in mid
// stance, as the body's centre of mass (inverted pendulum; Winter 2009). Each foot is a rigid sole
// with hinged toes that, on the floor, does not slide: it lands on the back of the heel where the
// swing placed it, rolls over the heel to flat (heel rocker, 0-8%), stays flat (ankle rocker),
// rolls over the ball from heel off (30%) with the toes flat on the floor (forefoot rocker), and in
// pre-swing (from 50%) the toes peel off: they turn about their tip, lifting the ball, until the
// tip leaves the floor at toe off (60%). The stance legs are solved to that (inverse
// kinematics of the thigh-shank pair with the designed knee curve), which closes the chain:
//  - the leg in its first half cycle (phase 0-50%: loading response, mid and terminal stance)
//    carries the pelvis: its ankle position on the floor, its knee flexion and the pelvis's
//    forward position give the pelvis height and the hip angle; from heel off its heel rises as
//    much as the other foot's terminal-swing clearance needs;
//  - the other leg, in double support (50-60%), keeps its toe tip on the floor: the toes' peel
//    sets where its ball is, and its pitch round the ball is the one that makes the hip-ankle
//    distance its knee's; in swing (60-100%) the designed curves set hip, knee and ankle, blended
//    in early swing from the values and rates at toe off.
// The stride length S is the one at which the trailing hip is extended to the designed -10 deg
// (times the subject's hip amplitude) at contralateral contact.
class Walker {
public:
    Walker(const Body& body, const Amplitudes& amp, double speed_ripple) : b_(body), amp_(amp), ripple_(speed_ripple) {
        const Leg ic = place_leg(b_, {hip_flexion_deg(0.0, amp_), knee_flexion_deg(0.0, amp_), heel_rocker_pitch_deg(0.0, amp_)}, 1.0);
        heel_at_contact_x_ = ic.heel_sole.x;
        solve_stride();
        // The trailing leg's hip and pitch at toe off, and their rates (one-sided), start the
        // early-swing blends, so hip and pitch are continuous there with continuous slopes.
        constexpr double kEps = 1e-6;
        const Pose a = trailing(kToeOff - kEps), c = trailing(kToeOff - 2.0 * kEps);
        hip_off_ = a.hip_deg;
        hip_off_rate_ = (a.hip_deg - c.hip_deg) / kEps;
        pitch_off_ = a.pitch_deg;
        pitch_off_rate_ = (a.pitch_deg - c.pitch_deg) / kEps;
        toe_off_ = a.toe_deg;
        toe_off_rate_ = (a.toe_deg - c.toe_deg) / kEps;
    }

    double stride_mm() const { return stride_; }
    // Pelvis forward displacement at total left phase (cycles since a left contact).
    double pelvis_x(double phase) const { return stride_ * (phase + ripple_ / (4.0 * kPi) * std::sin(4.0 * kPi * (phase - 0.05))); }

    struct State {
        Leg left, right;  // pelvis frame
        double pelvis_z;  // hip-joint centre height above the floor
    };
    State at(double phase) const {
        const double pl = wrap01(phase), pr = wrap01(phase + 0.5);
        const bool left_leads = pl < 0.5;
        const double lead = left_leads ? pl : pr, other = lead + 0.5;
        const double lead_side = left_leads ? 1.0 : -1.0;
        State s{};
        Leg swing{};
        Pose sp{};
        if (other >= kToeOff) swing = place_leg(b_, sp = swing_pose(other), -lead_side);
        double z = 0.0;
        const Pose lp = leader(lead, swing, z);
        const Leg lead_leg = place_leg(b_, lp, lead_side);
        if (other >= kToeOff) {
            // Mid swing: the ankle dorsiflexes as much as the toe tip needs to clear the floor by
            // kMinToeClearanceMm (a short hip and knee swing would otherwise drag it), faded in
            // after toe off and out before the foot turns to its contact pitch. Raising the toe
            // lowers the heel a little; where this overlaps terminal swing (80-85%), the pelvis
            // height above came from the unadjusted foot, and synthesize_gait's floor check guards
            // the result (no sole below the floor).
            const double fade = smoothstep((other - 0.62) / 0.06) * (1.0 - smoothstep((other - 0.80) / 0.05));
            if (fade > 0.0) {
                const double needed = toe_clearance_pitch_deg(swing, z, kMinToeClearanceMm);
                const double raised = -soft_min(-sp.pitch_deg, -needed, 1.0);
                sp.pitch_deg += fade * (raised - sp.pitch_deg);
                swing = place_leg(b_, sp, -lead_side);
            }
        }
        const Leg other_leg = other < kToeOff ? place_leg(b_, trailing(other, z), -lead_side) : swing;
        s.left = left_leads ? lead_leg : other_leg;
        s.right = left_leads ? other_leg : lead_leg;
        s.pelvis_z = z;
        return s;
    }

private:
    // Pelvis progression since the leg's contact, at the leg's phase psi (the ripple has half a
    // cycle's period, so it is the same for both legs).
    double advance(double psi) const { return pelvis_x(psi) - pelvis_x(0.0); }
    // Where the leg's heel and toe tip rest on the floor, relative to the hip joints, at phase psi.
    double heel_x(double psi) const { return heel_at_contact_x_ - advance(psi); }
    double toe_x(double psi) const { return heel_x(psi) + b_.sole_mm(); }
    double ball_x(double psi) const { return toe_x(psi) - b_.toe_length_mm(); }
    // The toes' turn about their tip (ball up, degrees): none until they start to peel, then
    // 1 - cos(pi s / 2) of the turn that lifts the ball kBallRiseAtToeOff at toe off (s = 0..1 over
    // the peel): the ball leaves the floor smoothly (zero speed, finite acceleration) and rises
    // fastest, pi / 2 times its mean rate, as the tip leaves the floor. (A turn growing as s^2, twice
    // the mean rate at the end, put 3 of 224 detected foot offs 2 frames early in fast varied walks.)
    double toe_peel_deg(double psi) const {
        if (psi <= kToePeel) return 0.0;
        const double s = (psi - kToePeel) / (kToeOff - kToePeel);
        return std::asin(kBallRiseAtToeOff * b_.foot_mm / b_.toe_length_mm()) / kDeg * (1.0 - std::cos(0.5 * kPi * s));
    }
    // Where the ball of a foot whose toe tip is on the floor is, at the leg's phase psi.
    P2 ball_at(double psi) const {
        const double g = toe_peel_deg(psi) * kDeg;
        return {toe_x(psi) - b_.toe_length_mm() * std::cos(g), b_.toe_length_mm() * std::sin(g)};
    }

    // The ankle joint of a foot resting on its heel's back at (x, 0) / its ball at B with pitch p.
    P2 ankle_on_heel(double x, double pitch_deg) const {
        const double p = pitch_deg * kDeg;
        return {x + b_.heel_back_mm() * std::cos(p) - b_.ankle_height_mm * std::sin(p),
                b_.heel_back_mm() * std::sin(p) + b_.ankle_height_mm * std::cos(p)};
    }
    P2 ankle_on_ball(P2 ball, double pitch_deg) const {
        const double p = pitch_deg * kDeg;
        return {ball.x - b_.ball_front_mm() * std::cos(p) - b_.ankle_height_mm * std::sin(p),
                ball.z - b_.ball_front_mm() * std::sin(p) + b_.ankle_height_mm * std::cos(p)};
    }
    // The pitch at which a foot pivoting on its ball at B has its ankle at distance d from the hip
    // at (0, hip_z): the ankle runs on a circle of radius r round the ball, A = B - r (cos q, sin q)
    // with q = pitch - atan(h / ball_front), and |A - H| = d fixes q. NaN when unreachable.
    double ball_pivot_pitch_deg(P2 ball, double hip_z, double d) const {
        const double r = std::hypot(b_.ball_front_mm(), b_.ankle_height_mm);
        const double delta = std::atan2(b_.ankle_height_mm, b_.ball_front_mm());
        const double wx = ball.x, wz = ball.z - hip_z, w = std::hypot(wx, wz);  // ball - hip
        const double c = (w * w + r * r - d * d) / (2.0 * r * w);
        if (!(std::abs(c) <= 1.0)) return kNaN;
        // The branch with the ankle above and behind the ball (heel up, not foot tucked under).
        const double q = std::atan2(wz, wx) + std::acos(c);
        return (q + delta) / kDeg;
    }
    // The pitch (toe up, the ankle joint fixed) at which the toe tip of swing leg l is `clearance`
    // above the floor, the pelvis at pelvis_z: toe_front sin p - h cos p = clearance - ankle height.
    // The toes are taken in line with the foot: where they are still extended after toe off, their
    // tip is higher than that, so the clearance is at least the one asked for.
    double toe_clearance_pitch_deg(const Leg& l, double pelvis_z, double clearance) const {
        const double r = std::hypot(b_.toe_front_mm(), b_.ankle_height_mm);
        const double delta = std::atan2(b_.ankle_height_mm, b_.toe_front_mm());
        const double ankle_z = l.ank.z + pelvis_z;
        return (delta + std::asin(std::clamp((clearance - ankle_z) / r, -1.0, 1.0))) / kDeg;
    }
    // The hip flexion that puts the ankle joint at A (relative to the hip joint; the distance sets
    // the knee flexion): the thigh is ahead of the hip-ankle line by the triangle's angle at the hip.
    double hip_for_ankle(P2 a) const {
        const double d = std::hypot(a.x, a.z);
        const double c = (b_.thigh_mm * b_.thigh_mm + d * d - b_.shank_mm * b_.shank_mm) / (2.0 * b_.thigh_mm * d);
        const double thigh = std::atan2(a.x, -a.z) + std::acos(std::clamp(c, -1.0, 1.0));
        return thigh / kDeg + b_.pelvis_tilt_deg;
    }
    // The pelvis height that puts the hip joint at distance d from the ankle A (above it).
    static double hip_height(P2 a, double d) { return a.z + std::sqrt(std::max(0.0, d * d - a.x * a.x)); }

    // The leading leg (phase 0-50%) and the pelvis height it sets. `swing` is the other leg when it
    // is in swing (used from heel off: the heel rises as much as the swing foot's clearance needs).
    Pose leader(double psi, const Leg& swing, double& pelvis_z) const {
        const double knee = knee_flexion_deg(psi, amp_), d = b_.reach_mm(knee);
        double pitch = 0.0;
        P2 a;
        if (psi < kHeelOff) {
            pitch = psi < kFootFlat ? heel_rocker_pitch_deg(psi, amp_) : 0.0;
            a = ankle_on_heel(heel_x(psi), pitch);
        } else {
            // The swing foot's lowest point (a smooth minimum of heel and toe, at most 2 mm below the
            // true one and exact at landing, so the pitch has no corner where they swap) must be at the
            // designed clearance: that puts the hip at a known height, and the pivot on the ball gives
            // the pitch (the toes stay flat on the floor).
            // The heel rise fades in over 6% after heel off; the foot stays flat while it is not needed.
            const double low = soft_min(swing.heel_sole.z, swing.toe_sole.z, 3.0);
            const double hip_z = terminal_swing_clearance_mm(psi + 0.5) - low;
            const double needed = ball_pivot_pitch_deg({ball_x(psi), 0.0}, hip_z, d);
            const double rise = smoothstep((psi - kHeelOff) / 0.06);
            // The corner where the rise starts is rounded by 3 deg, narrowing to none at landing
            // (the pitch is then exactly the one that puts the swing heel on the floor).
            const double tau = 3.0 * smoothstep((0.5 - psi) / 0.1) + 1e-3;
            if (std::isfinite(needed)) pitch = rise * soft_min(0.0, needed, tau);
            a = ankle_on_ball({ball_x(psi), 0.0}, pitch);
        }
        pelvis_z = hip_height(a, d);
        return {hip_for_ankle({a.x, a.z - pelvis_z}), knee, pitch, psi < kHeelOff ? 0.0 : -pitch};
    }
    // The trailing leg in double support (phase 50-60%), toe tip on the floor, the pelvis at pelvis_z.
    Pose trailing(double psi, double pelvis_z) const {
        const double knee = knee_flexion_deg(psi, amp_), d = b_.reach_mm(knee);
        const P2 ball = ball_at(psi);
        const double pitch = ball_pivot_pitch_deg(ball, pelvis_z, d);
        const P2 a = ankle_on_ball(ball, pitch);
        return {hip_for_ankle({a.x, a.z - pelvis_z}), knee, pitch, -toe_peel_deg(psi) - pitch};
    }
    // The same, with the pelvis height the leading leg (phase psi - 0.5 < 10%, on its heel) sets.
    Pose trailing(double psi) const {
        double z = 0.0;
        (void)leader(psi - 0.5, Leg{}, z);
        return trailing(psi, z);
    }
    Pose swing_pose(double psi) const {
        const double w = early_swing_weight(psi), dt = psi - kToeOff;
        const double hip = w * (hip_off_ + hip_off_rate_ * dt) + (1.0 - w) * hip_flexion_deg(psi, amp_);
        // The extra knee flexion (zero, with zero slope, at toe off; it swings the shank back and so
        // lifts the foot) makes the toe tip rise from the floor at once: carried on at its toe-off
        // rates alone, the foot can keep rolling toe-down for a few milliseconds and dip its tip
        // through the floor by a few hundredths of a millimetre.
        const double knee = knee_flexion_deg(psi, amp_) + kToeOffLiftDegPerCycle2 * dt * dt * w;
        const double shank = hip - b_.pelvis_tilt_deg - knee;
        const double stance_pitch = psi < 0.86 ? pitch_off_ + pitch_off_rate_ * dt : heel_rocker_pitch_deg(0.0, amp_);
        const double wp = pitch_weight(psi);
        // The toes, carried on at their toe-off extension and rate, return in line with the foot
        // by kToesInLine.
        const double toes = (toe_off_ + toe_off_rate_ * dt) * (1.0 - smoothstep(dt / (kToesInLine - kToeOff)));
        return {hip, knee, wp * stance_pitch + (1.0 - wp) * (shank + swing_ankle_deg(psi, amp_)), toes};
    }
    // The stride length, by bisection: a longer stride leaves the trailing foot further behind, which
    // extends its hip more and raises its heel more at contralateral contact (or makes it
    // unreachable). The stride is the longest whose trailing hip is not extended past the designed
    // angle there, but at least the shortest whose heel is raised by kMinHeelRiseDeg: with less, the
    // swing heel could not land without the stance heel going through the floor.
    static constexpr double kMinHeelRiseDeg = 10.0;
    static constexpr double kToeOffLiftDegPerCycle2 = 1000.0;
    static constexpr double kMinToeClearanceMm = 8.0;
    // The toes start to peel at contralateral contact (50%; on the Vicon trials the foot leaves its
    // ball 5-10 frames before the foot off) and have lifted the ball by 0.19 foot lengths (50 mm at
    // 1.75 m; the Vicon trials: about 20-60 mm at the foot off) at toe off: about the least with
    // which the trailing leg, with the designed knee and hip, reaches the floor in every varied walk
    // (with 0.18, 3 of 200 cannot). In swing the toes are back in line with the foot by 66%.
    static constexpr double kToePeel = 0.50;
    static constexpr double kBallRiseAtToeOff = 0.19;
    static constexpr double kToesInLine = 0.66;
    void solve_stride() {
        auto bisect = [&](auto too_long) {
            double lo = 0.2 * b_.reach_mm(0.0), hi = 4.0 * b_.reach_mm(0.0);
            for (int i = 0; i < 100; ++i) {
                stride_ = 0.5 * (lo + hi);
                (too_long() ? hi : lo) = stride_;
            }
            return 0.5 * (lo + hi);
        };
        const double target = hip_flexion_deg(0.5, amp_);
        const double by_hip = bisect([&] {
            const double hip = trailing(0.5).hip_deg;
            return !std::isfinite(hip) || hip < target;
        });
        const double by_rise = bisect([&] {
            const double pitch = trailing(0.5).pitch_deg;
            return !std::isfinite(pitch) || pitch < -kMinHeelRiseDeg;
        });
        stride_ = std::max(by_hip, by_rise);
    }

    Body b_;
    Amplitudes amp_;
    double ripple_;
    double stride_ = 0.0, heel_at_contact_x_ = 0.0;
    double hip_off_ = 0.0, hip_off_rate_ = 0.0, pitch_off_ = 0.0, pitch_off_rate_ = 0.0, toe_off_ = 0.0, toe_off_rate_ = 0.0;
};

double lowest_sole_z(const Leg& l) { return std::min({l.heel_sole.z, l.ball_sole.z, l.toe_sole.z}); }

}  // namespace

std::vector<std::string> synth_base_marker_labels() {
    return {"LASI", "RASI", "LPSI", "RPSI", "LTHI", "LKNE", "LTIB", "LANK", "LHEE", "LTOE", "RTHI",
            "RKNE", "RTIB", "RANK", "RHEE", "RTOE", "C7",   "T10",  "CLAV", "STRN", "RBAK"};
}

namespace {

void check_options(const SynthOptions& o, std::size_t base_markers) {
    const std::string src = "synth";
    if (!(o.rate_hz >= 1.0 && o.rate_hz <= 10000.0)) throw Error(src, fmt::format("rate {} Hz out of range [1, 10000]", o.rate_hz));
    if (!(o.speed_m_s >= 0.2 && o.speed_m_s <= 5.0)) throw Error(src, fmt::format("speed {} m/s out of range [0.2, 5]", o.speed_m_s));
    if (!(o.height_m >= 0.5 && o.height_m <= 2.5)) throw Error(src, fmt::format("height {} m out of range [0.5, 2.5]", o.height_m));
    if (!(o.variation >= 0.0 && o.variation <= 5.0)) throw Error(src, fmt::format("variation {} out of range [0, 5]", o.variation));
    if (!std::isfinite(o.start_phase)) throw Error(src, fmt::format("start phase {} is not a number (a phase of the cycle, 0 to 1)", o.start_phase));
    if (o.frames == 0 && (o.cycles < 1 || o.cycles > 10000)) throw Error(src, fmt::format("cycles {} out of range [1, 10000]", o.cycles));
    if (o.frames > 10'000'000) throw Error(src, "more than 10 000 000 frames");
    if (o.markers != 0 && o.markers < base_markers)
        throw Error(src, fmt::format("{}{}: the model writes at least {} markers", in_user_terms("--markers ", "markers="), o.markers,
                                     base_markers));
    if (o.markers > 10000) throw Error(src, "more than 10 000 markers");
}

// The way out of a walk the seed and variation made impossible, in the caller's terms.
std::string other_draw() {
    return in_user_terms("a smaller --variation or another --seed", "a smaller variation or another seed");
}

// The walker's stride is set by its body (it does not shorten at a slow speed, as a person's does),
// so a speed far from its own makes a cadence no one walks at: refused rather than written (the
// cadence of adult walking is about 100-120 steps/min, from 60-70 in slow pathological gait to 140
// in fast walking; Perry & Burnfield 2010; above ~180 is running).
void check_cadence(const SynthOptions& o, double stride_mm, double speed_mm_s) {
    constexpr double kMin = 40.0, kMax = 180.0;  // steps/min
    auto cadence = [&](double mm_s) { return 120.0 * mm_s / stride_mm; };
    if (const double c = cadence(speed_mm_s); c >= kMin && c <= kMax) return;
    const double asked = cadence(1000.0 * o.speed_m_s);
    if (asked < kMin || asked > kMax)
        throw Error("synth", fmt::format("a {:.0f} mm stride at {:.2f} m/s is {:.0f} steps/min, not walking ({:g}-{:g}); the walker's "
                                         "stride follows its height, so give a speed of {:.2f}-{:.2f} m/s for this one",
                                         stride_mm, o.speed_m_s, asked, kMin, kMax, stride_mm * kMin / 120.0 / 1000.0,
                                         stride_mm * kMax / 120.0 / 1000.0));
    throw Error("synth", fmt::format("with seed {} and variation {:g} the walk is at {:.2f} m/s, {:.0f} steps/min, not walking "
                                     "({:g}-{:g}); use {}, or a speed further inside the range",
                                     o.seed, o.variation, speed_mm_s / 1000.0, cadence(speed_mm_s), kMin, kMax, other_draw()));
}

// The trial-to-trial differences of one walk, drawn in a fixed order from the seed.
struct Variation {
    Amplitudes amp;
    double speed_mm_s = 0.0, noise_mm = 0.0, start_phase = 0.0;
};

Variation draw_variation(const SynthOptions& o, std::mt19937& rng, std::normal_distribution<double>& normal) {
    const double v = o.variation;
    // Trial-to-trial differences of one healthy subject (Kadaba et al. 1989 report within-subject
    // sagittal repeatability of a few degrees; speed differs by a few percent between trials).
    Variation w;
    // Each amplitude within two standard deviations of variation 1 (+-12%): beyond, a short hip and
    // knee swing drags the toe (checked below in any case).
    auto amplitude = [&] { return std::clamp(1.0 + 0.06 * v * normal(rng), 0.88, 1.12); };
    w.amp.hip = amplitude();
    w.amp.knee = amplitude();
    w.amp.ankle = amplitude();
    w.speed_mm_s = 1000.0 * o.speed_m_s * (1.0 + 0.05 * v * normal(rng));
    w.noise_mm = o.noise_mm >= 0.0 ? o.noise_mm : 0.5 * v;
    w.start_phase = wrap01(o.start_phase + 0.05 * v * normal(rng));
    return w;
}

void size_result(SynthResult& res, std::size_t n) {
    res.angle_names = {"LHip", "LKnee", "LAnkle", "RHip", "RKnee", "RAnkle"};
    res.true_angles_deg.assign(6, std::vector<double>(n));
    res.true_clinical_deg.assign(6, std::vector<double>(n));
    res.left_on_ground.assign(n, 0);
    res.right_on_ground.assign(n, 0);
    res.left_sole_height_mm.assign(n, 0.0);
    res.right_sole_height_mm.assign(n, 0.0);
}

// Ground truth of frame f, in double precision from the exact marker positions (paper preset), and
// the soles' heights.
void record_truth(SynthResult& res, std::size_t f, const std::array<V3, 21>& pts, const Leg& l, const Leg& r, double pz,
                  double contact_tolerance_mm) {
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
    res.left_sole_height_mm[f] = lowest_sole_z(l) + pz;
    res.right_sole_height_mm[f] = lowest_sole_z(r) + pz;
    res.left_on_ground[f] = res.left_sole_height_mm[f] <= contact_tolerance_mm ? 1 : 0;
    res.right_on_ground[f] = res.right_sole_height_mm[f] <= contact_tolerance_mm ? 1 : 0;
}

// The walk must be physical: no sole below the floor, and each foot's stance and swing whole
// (a toe touching down in mid swing would be a contact the model did not design).
void check_physical(const SynthOptions& o, double cycle_s, const std::vector<double>& h, const std::vector<std::uint8_t>& on,
                    const char* side) {
    const std::string src = "synth";
    const std::size_t n = on.size();
    const auto low = std::min_element(h.begin(), h.end());
    if (low != h.end() && *low < -0.01)
        throw Error(src, fmt::format("with seed {} and variation {} the {} foot passes {:.2f} mm through the floor at frame {}; "
                                     "use {}",
                                     o.seed, o.variation, side, -*low, low - h.begin() + 1, other_draw()));
    const auto min_run = static_cast<std::size_t>(0.3 * cycle_s * o.rate_hz);
    std::size_t begin = 0;
    for (std::size_t f = 1; f <= n; ++f) {
        if (f < n && on[f] == on[begin]) continue;
        if (begin > 0 && f < n && f - begin < min_run)
            throw Error(src, fmt::format("with seed {} and variation {} the {} foot is {} for only {} frames from frame {}; "
                                         "use {}",
                                         o.seed, o.variation, side, on[begin] ? "down" : "up", f - begin, begin + 1, other_draw()));
        begin = f;
    }
}

// Contacts: a foot strikes at the first frame on the ground and leaves at the first frame off it.
void add_contacts(SynthResult& res, const std::vector<std::uint8_t>& on, const char* side, double rate_hz) {
    for (std::size_t f = 1; f < on.size(); ++f) {
        if (on[f] == on[f - 1]) continue;
        SynthContact c;
        c.side = side;
        c.label = on[f] ? "Foot Strike" : "Foot Off";
        c.frame_number = static_cast<int>(f) + 1;
        c.time_s = static_cast<double>(f) / rate_hz;
        res.true_contacts.push_back(std::move(c));
    }
}

// The true contacts as the trial's events. The C3D EVENT group holds at most 255 events (C3D user
// guide, parameter dimensions < 256).
void write_events(SynthResult& res) {
    Trial& t = res.trial;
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
}

// The trial's header: n frames of the base markers and the EXTRA ones up to o.markers, all invalid.
void start_trial(Trial& t, const SynthOptions& o, const std::vector<std::string>& base, std::size_t n) {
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
}

// After the frames: the feet's contacts checked, listed in time order, and written as the events.
void finish_contacts(SynthResult& res, const SynthOptions& o, double cycle_s) {
    check_physical(o, cycle_s, res.left_sole_height_mm, res.left_on_ground, "left");
    check_physical(o, cycle_s, res.right_sole_height_mm, res.right_on_ground, "right");
    add_contacts(res, res.left_on_ground, "Left", o.rate_hz);
    add_contacts(res, res.right_on_ground, "Right", o.rate_hz);
    std::stable_sort(res.true_contacts.begin(), res.true_contacts.end(),
                     [](const SynthContact& a, const SynthContact& b) { return a.frame_number < b.frame_number; });
    write_events(res);
}

}  // namespace

SynthResult synthesize_gait(const SynthOptions& o) {
    const std::string src = "synth";
    const std::vector<std::string> base = synth_base_marker_labels();
    check_options(o, base.size());
    std::mt19937 rng(o.seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    const Variation var = draw_variation(o, rng, normal);

    const double height_mm = 1000.0 * o.height_m;
    const Body body(height_mm);
    const Torso tor = torso(body, height_mm);
    // The pelvis's forward speed ripples by +-6% round its mean (real walking: within about +-10%).
    const Walker walker(body, var.amp, 0.06);
    const double stride_mm = walker.stride_mm();
    if (!(stride_mm > 100.0)) throw Error(src, "the model produced no forward progression");
    const double cycle_s = stride_mm / var.speed_mm_s;
    check_cadence(o, stride_mm, var.speed_mm_s);
    std::size_t n = o.frames;
    if (n == 0) n = static_cast<std::size_t>(std::llround(o.cycles * cycle_s * o.rate_hz)) + 1;

    SynthResult res;
    res.cycle_duration_s = cycle_s;
    res.stride_length_mm = stride_mm;
    res.mean_speed_m_s = var.speed_mm_s / 1000.0;
    res.noise_mm = var.noise_mm;
    size_result(res, n);

    Trial& t = res.trial;
    start_trial(t, o, base, n);
    const std::size_t total_markers = t.point_count();

    std::array<V3, 21> pts{};
    for (std::size_t f = 0; f < n; ++f) {
        const double phase_total = var.start_phase + static_cast<double>(f) / o.rate_hz / cycle_s;
        const Walker::State w = walker.at(phase_total);
        const Leg &l = w.left, &r = w.right;
        const V3 P{walker.pelvis_x(phase_total), 0.0, w.pelvis_z};
        pts = {tor.lasi, tor.rasi, tor.lpsi, tor.rpsi, l.thi, l.kne, l.tib, l.ank, l.hee, l.toe, r.thi,
               r.kne, r.tib, r.ank, r.hee, r.toe, tor.c7,  tor.t10, tor.clav, tor.strn, tor.rbak};
        for (auto& p : pts) p = p + P;
        // Options far from normal walking (a tiny subject, extreme variation) can ask a leg to reach
        // further than it can: say so rather than write NaN markers.
        const bool finite = std::all_of(pts.begin(), pts.end(), [](const V3& p) { return std::isfinite(p.x) && std::isfinite(p.z); });
        if (!finite || !std::isfinite(l.ankle_deg) || !std::isfinite(r.ankle_deg))
            throw Error(src, fmt::format("the walking model has no solution at frame {} (height {} m, speed {} m/s, variation {}, "
                                         "seed {}): a leg cannot reach the floor; use options closer to normal walking",
                                         f + 1, o.height_m, o.speed_m_s, o.variation, o.seed));
        record_truth(res, f, pts, l, r, w.pelvis_z, o.contact_tolerance_mm);
        for (std::size_t m = 0; m < total_markers; ++m) {
            V3 p = m < pts.size() ? pts[m] : P + V3{0, 0, 10.0 * static_cast<double>(m - pts.size() + 1)};
            if (var.noise_mm > 0) p = p + V3{var.noise_mm * normal(rng), var.noise_mm * normal(rng), var.noise_mm * normal(rng)};
            t.set_point(m, f, static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z));
        }
    }
    finish_contacts(res, o, cycle_s);
    return res;
}

}  // namespace gaitcmp
