// The synthetic gait generator (gaitcmp/synth.hpp). Everything is a function of the gait phase
// phi (0 = the leg's designed initial contact), so one cycle is tabulated once and every frame reads
// it; the per-frame work is a few trigonometric calls per leg.
#include "gaitcmp/synth.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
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

// Designed sagittal curves (degrees; phase in cycles, 0 = initial contact), after the features of
// normal gait in Perry & Burnfield (2010), ch. 4-6:
//  - hip: ~31 deg flexion at initial contact, ~-10 deg peak extension near 42% (terminal stance),
//    ~34 deg peak flexion in late swing;
double hip_flexion_deg(double phi, const Amplitudes& a) { return a.hip * (12.0 + 22.0 * std::cos(2.0 * kPi * (phi - 0.99))); }
//  - knee: ~5 deg at initial contact, ~18 deg loading-response flexion at ~13%, near extension in
//    mid/terminal stance, ~60 deg peak flexion at ~72% (initial/mid swing);
double knee_flexion_deg(double phi, const Amplitudes& a) {
    return a.knee * (1.0 + 16.0 * bump(phi, 0.13, 0.06) + 58.0 * bump(phi, 0.72, 0.10) + 15.0 * bump(phi, 0.9, 0.04));
}
//  - ankle: slight plantarflexion in loading response, ~10 deg dorsiflexion in terminal stance,
//    ~-15 deg plantarflexion just after toe off, back to neutral in swing.
double ankle_dorsiflexion_deg(double phi, const Amplitudes& a) {
    return a.ankle * (-6.0 * bump(phi, 0.05, 0.035) + 12.0 * bump(phi, 0.47, 0.09) - 18.0 * bump(phi, 0.63, 0.05) +
                      7.0 * bump(phi, 0.86, 0.09));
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

Leg leg_at(const Body& b, double phi, double side /* +1 left, -1 right */, const Amplitudes& amp) {
    Leg L{};
    L.hip_deg = hip_flexion_deg(phi, amp);
    L.knee_deg = knee_flexion_deg(phi, amp);
    L.ankle_deg = ankle_dorsiflexion_deg(phi, amp);
    // Absolute segment angles from the downward vertical, positive forward: the thigh is flexed
    // relative to the (anteriorly tilted) pelvis, the shank relative to the thigh, the foot's
    // forward axis is perpendicular to the shank at neutral dorsiflexion.
    const double th_t = (L.hip_deg - b.pelvis_tilt_deg) * kDeg;
    const double th_s = th_t - L.knee_deg * kDeg;
    const double th_f = th_s + L.ankle_deg * kDeg;
    const double y = side * b.hip_half_width_mm;
    const V3 hip{0, y, 0};
    const V3 d_t{std::sin(th_t), 0, -std::cos(th_t)};
    const V3 d_s{std::sin(th_s), 0, -std::cos(th_s)};
    const V3 f{std::cos(th_f), 0, std::sin(th_f)};
    const V3 u{-std::sin(th_f), 0, std::cos(th_f)};
    const V3 knee = hip + b.thigh_mm * d_t;
    const V3 ankle = knee + b.shank_mm * d_s;
    const V3 knee_out{0, side * b.knee_marker_out_mm, 0};
    const V3 ankle_out{0, side * b.ankle_marker_out_mm, 0};
    // THI/KNE share one lateral offset and TIB/ANK another, so KNE->THI and TIB->ANK lie in
    // sagittal planes (the paper knee is then exactly 180 - flexion); HEE and TOE sit at the same
    // height in the foot frame (HEE->TOE is the foot's forward axis, paper ankle = 90 - dorsiflexion).
    L.thi = hip + 0.6 * b.thigh_mm * d_t + knee_out;
    L.kne = knee + knee_out;
    L.tib = knee + 0.6 * b.shank_mm * d_s + ankle_out;
    L.ank = ankle + ankle_out;
    L.hee = ankle - 0.25 * b.foot_mm * f - 0.6 * b.ankle_height_mm * u;
    L.toe = ankle + 0.55 * b.foot_mm * f - 0.6 * b.ankle_height_mm * u;
    // The foot rolls over the heel, then pivots on the metatarsal heads (under the TOE marker) in
    // terminal stance (Perry & Burnfield's heel, ankle and forefoot rockers).
    L.heel_sole = ankle - 0.2 * b.foot_mm * f - b.ankle_height_mm * u;
    L.toe_sole = ankle + 0.55 * b.foot_mm * f - b.ankle_height_mm * u;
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

double wrap01(double p) { return p - std::floor(p); }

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
    const double noise_mm = 0.5 * v;
    const double start_phase = wrap01(o.start_phase + 0.05 * v * normal(rng));

    const double height_mm = 1000.0 * o.height_m;
    const Body body(height_mm);
    const Torso tor = torso(body, height_mm);

    // One cycle tabulated: the pelvis's forward displacement X(phi) that keeps the supporting
    // (lower) foot's contact point from sliding, with X(0) = 0 and X(1) = stride length.
    constexpr std::size_t kSteps = 4000;
    std::vector<double> table_x(kSteps + 1, 0.0);
    {
        auto support = [&](double phi, bool& left) {
            const Leg l = leg_at(body, wrap01(phi), +1, amp), r = leg_at(body, wrap01(phi + 0.5), -1, amp);
            left = lowest_sole_z(l) <= lowest_sole_z(r);
            return std::make_pair(l, r);
        };
        for (std::size_t i = 1; i <= kSteps; ++i) {
            const double p0 = static_cast<double>(i - 1) / kSteps, p1 = static_cast<double>(i) / kSteps;
            bool left1 = true, left0 = true;
            const auto [l1, r1] = support(p1, left1);
            const auto [l0, r0] = support(p0, left0);
            // The point that supports at p1, followed from p0: the heel or toe of the same foot.
            const Leg& s1 = left1 ? l1 : r1;
            const Leg& s0 = left1 ? l0 : r0;
            const bool heel = s1.heel_sole.z <= s1.toe_sole.z;
            const double dx = (heel ? s1.heel_sole.x - s0.heel_sole.x : s1.toe_sole.x - s0.toe_sole.x);
            table_x[i] = table_x[i - 1] - dx;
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
        const double phi_l = wrap01(phase_total), phi_r = wrap01(phase_total + 0.5);
        const Leg l = leg_at(body, phi_l, +1, amp), r = leg_at(body, phi_r, -1, amp);
        // The lower foot rests on the floor (z = 0).
        const double pz = -std::min(lowest_sole_z(l), lowest_sole_z(r));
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
        res.left_sole_height_mm[f] = lowest_sole_z(l) + pz;
        res.right_sole_height_mm[f] = lowest_sole_z(r) + pz;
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

    // A swing foot skims the floor for a few frames before it lands (the model has no toe
    // clearance control); off-ground spells shorter than 12% of a cycle are part of the contact,
    // so a foot strike is the first touch of the landing foot.
    const auto min_air = static_cast<std::size_t>(std::ceil(0.12 * cycle_s * o.rate_hz));
    auto debounce = [&](std::vector<std::uint8_t>& on) {
        std::size_t f = 0;
        while (f < n) {
            if (on[f]) { ++f; continue; }
            const std::size_t a = f;
            while (f < n && !on[f]) ++f;
            if (a > 0 && f < n && f - a < min_air) std::fill(on.begin() + static_cast<std::ptrdiff_t>(a), on.begin() + static_cast<std::ptrdiff_t>(f), std::uint8_t{1});
        }
    };
    debounce(res.left_on_ground);
    debounce(res.right_on_ground);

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
