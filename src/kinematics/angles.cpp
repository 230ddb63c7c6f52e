// Joint angles by the paper's two-vector method (gaitcmp/angles.hpp).
#include "gaitcmp/angles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "gaitcmp/error.hpp"
#include "gaitcmp/filters.hpp"
#include "gaitcmp/markerset.hpp"

namespace gaitcmp {

std::string_view to_string(Convention c) noexcept { return c == Convention::Interior ? "interior" : "clinical"; }

std::optional<Convention> parse_convention(std::string_view s) noexcept {
    if (s == "interior") return Convention::Interior;
    if (s == "clinical") return Convention::Clinical;
    return std::nullopt;
}

std::optional<std::size_t> JointAngles::find(std::string_view name) const {
    for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) return i;
    return std::nullopt;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A point the angle loop reads: frames x 3 floats and a validity flag per frame, either a view of
// the trial's marker or an owned (gap-filled, filtered or averaged) copy.
struct PointData {
    const float* xyz = nullptr;
    const std::uint8_t* valid = nullptr;
};

struct OwnedMarker {
    std::size_t index;
    std::vector<float> xyz;
    std::vector<std::uint8_t> valid;
};

}  // namespace

JointAngles compute_joint_angles(const Trial& trial, const MarkerSet& ms, const AngleOptions& options) {
    JointAngles out;
    out.markerset = ms.name;
    out.convention = options.convention;
    out.rate_hz = trial.point_rate_hz;
    out.first_frame = trial.first_frame;
    out.frame_count = trial.frame_count;
    const std::size_t n = trial.frame_count;

    // Resolve every endpoint first, so a missing label fails before any work.
    struct Resolved {
        std::array<ResolvedPoint, 4> p;
    };
    std::vector<Resolved> resolved;
    std::vector<std::size_t> used;  // marker indices, first-use order
    for (const AngleSpec& a : ms.angles) {
        Resolved r;
        const PointSpec* specs[4] = {&a.v1.from, &a.v1.to, &a.v2.from, &a.v2.to};
        for (int k = 0; k < 4; ++k) {
            r.p[k] = resolve_point(trial, *specs[k], a.name, ms.name);
            for (std::size_t m : r.p[k].markers)
                if (std::find(used.begin(), used.end(), m) == used.end()) used.push_back(m);
        }
        resolved.push_back(std::move(r));
    }

    std::optional<Biquad> lowpass;
    if (options.lowpass_hz) {
        try {
            lowpass = butterworth_lowpass(*options.lowpass_hz, trial.point_rate_hz);
        } catch (const Error& e) {
            throw Error(trial.source, e.problem());
        }
    }

    // Markers that need processing get an owned copy; the others are read in place.
    std::vector<OwnedMarker> owned;
    owned.reserve(used.size());
    std::vector<PointData> marker_data(trial.point_count());
    for (std::size_t m : used) {
        const MarkerView v = trial.marker(m);
        MarkerGapFill gf;
        gf.label = std::string(v.label);
        const bool has_gap = std::find(v.valid.begin(), v.valid.end(), std::uint8_t{0}) != v.valid.end();
        if (has_gap || lowpass) {
            OwnedMarker o{m, std::vector<float>(v.xyz.data(), v.xyz.data() + 3 * n), std::vector<std::uint8_t>(v.valid.begin(), v.valid.end())};
            if (has_gap) {
                const GapFill g = fill_gaps(o.xyz, o.valid, options.max_gap_frames);
                gf.frames_filled = g.frames_filled;
                gf.gaps_filled = g.gaps_filled;
                gf.gaps_left = g.gaps_left;
            }
            if (lowpass) lowpass_marker(o.xyz, o.valid, *lowpass);
            owned.push_back(std::move(o));
            marker_data[m] = {owned.back().xyz.data(), owned.back().valid.data()};
        } else {
            marker_data[m] = {v.xyz.data(), v.valid.data()};
        }
        out.gap_fill.push_back(std::move(gf));
    }

    // Virtual points (midpoints): the mean of their markers, valid where all of them are.
    std::vector<OwnedMarker> virtuals;
    virtuals.reserve(resolved.size() * 4);
    auto point_data = [&](const ResolvedPoint& rp) -> PointData {
        if (rp.markers.size() == 1) return marker_data[rp.markers[0]];
        OwnedMarker o{0, std::vector<float>(3 * n, 0.0f), std::vector<std::uint8_t>(n, 1)};
        const float w = 1.0f / static_cast<float>(rp.markers.size());
        for (std::size_t m : rp.markers) {
            const PointData d = marker_data[m];
            for (std::size_t f = 0; f < n; ++f) {
                o.valid[f] &= d.valid[f];
                for (int k = 0; k < 3; ++k) o.xyz[3 * f + k] += w * d.xyz[3 * f + k];
            }
        }
        virtuals.push_back(std::move(o));
        return {virtuals.back().xyz.data(), virtuals.back().valid.data()};
    };

    constexpr double kRadToDeg = 180.0 / std::numbers::pi;
    for (std::size_t ai = 0; ai < ms.angles.size(); ++ai) {
        const AngleSpec& spec = ms.angles[ai];
        const PointData p1 = point_data(resolved[ai].p[0]), p2 = point_data(resolved[ai].p[1]);
        const PointData p3 = point_data(resolved[ai].p[2]), p4 = point_data(resolved[ai].p[3]);
        const bool clinical = options.convention == Convention::Clinical;
        const double offset = clinical ? spec.clinical_offset_deg : 0.0;
        const double sign = clinical ? spec.clinical_sign : 1.0;
        std::vector<double> values(n);
        // The hot loop: 4 points in, one angle out, no allocation; memory-bound (README, "Speed").
        for (std::size_t f = 0; f < n; ++f) {
            if (!(p1.valid[f] & p2.valid[f] & p3.valid[f] & p4.valid[f])) {
                values[f] = kNaN;
                continue;
            }
            const float* a = p1.xyz + 3 * f;
            const float* b = p2.xyz + 3 * f;
            const float* c = p3.xyz + 3 * f;
            const float* d = p4.xyz + 3 * f;
            const double ux = double(b[0]) - a[0], uy = double(b[1]) - a[1], uz = double(b[2]) - a[2];
            const double vx = double(d[0]) - c[0], vy = double(d[1]) - c[1], vz = double(d[2]) - c[2];
            const double dot = ux * vx + uy * vy + uz * vz;
            const double nn = (ux * ux + uy * uy + uz * uz) * (vx * vx + vy * vy + vz * vz);
            // A zero-length vector (coincident markers) has no direction: no angle.
            const double cosine = nn > 0 ? dot / std::sqrt(nn) : kNaN;
            values[f] = offset + sign * (std::acos(std::clamp(cosine, -1.0, 1.0)) * kRadToDeg);
        }
        out.names.push_back(spec.name);
        out.values_deg.push_back(std::move(values));
        out.clinical_names.push_back(spec.clinical_name);
    }

    // Processing stated in every output.
    std::vector<std::string> filled;
    std::size_t left = 0;
    for (const auto& g : out.gap_fill) {
        if (g.frames_filled) filled.push_back(fmt::format("{} {}", g.label, g.frames_filled));
        left += g.gaps_left;
    }
    out.notes.push_back(options.max_gap_frames > 0
                            ? fmt::format("gap filling: modified-Akima cubic spline (Boost.Math makima) over gaps of at most {} frames; "
                                          "frames filled per marker: {}; {} longer or end gaps left invalid",
                                          options.max_gap_frames, filled.empty() ? std::string("none") : fmt::format("{}", fmt::join(filled, ", ")), left)
                            : "gap filling: off");
    out.notes.push_back(lowpass ? fmt::format("low-pass: zero-lag Butterworth, 2nd order run forward and backward (4th order effective), "
                                              "{} Hz cutoff per pass, applied to the markers",
                                              *options.lowpass_hz)
                                : std::string("low-pass: off (as in the paper)"));
    if (left > 0) out.warnings.push_back(fmt::format("{} marker gaps were too long (or at a trial end) to fill; their frames have no angle", left));
    return out;
}

Trial trial_with_angle_points(const Trial& trial, const JointAngles& a) {
    Trial t = trial;
    if (a.frame_count != t.frame_count) throw Error(trial.source, "angles and trial differ in frame count");
    for (std::size_t i = 0; i < a.names.size(); ++i) {
        std::size_t m = 0;
        if (auto found = std::find(t.point_labels.begin(), t.point_labels.end(), a.names[i]); found != t.point_labels.end())
            m = static_cast<std::size_t>(found - t.point_labels.begin());
        else
            m = t.add_marker(a.names[i], fmt::format("{} angle ({}, {}), degrees", a.names[i], a.markerset, to_string(a.convention)));
        for (std::size_t f = 0; f < t.frame_count; ++f) t.set_point(m, f, static_cast<float>(a.values_deg[i][f]), 0.0f, 0.0f);
    }
    t.parameters.set("POINT", Parameter::make_strings("ANGLES", a.names));
    t.parameters.set("POINT", Parameter::make_strings("ANGLE_UNITS", {"deg"}));
    return t;
}

}  // namespace gaitcmp
