// Joint angles by the paper's two-vector method (gaitcmp/angles.hpp).
#include "gaitcmp/angles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>
#include <optional>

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

// The four endpoints of every angle, resolved before any work; nullopt for an angle one of whose
// markers the file does not have (its reason in `missing`).
using AngleEndpoints = std::array<ResolvedPoint, 4>;

std::vector<std::optional<AngleEndpoints>> resolve_endpoints(const Trial& trial, const MarkerSet& ms, std::vector<std::size_t>& used,
                                                             std::vector<Error>& missing) {
    std::vector<std::optional<AngleEndpoints>> resolved;
    for (const AngleSpec& a : ms.angles) {
        AngleEndpoints r;
        const PointSpec* specs[4] = {&a.v1.from, &a.v1.to, &a.v2.from, &a.v2.to};
        try {
            for (int k = 0; k < 4; ++k) r[k] = resolve_point(trial, *specs[k], a.name, ms.name);
        } catch (const Error& e) {
            missing.push_back(e);
            resolved.emplace_back();
            continue;
        }
        for (const auto& point : r)
            for (std::size_t m : point.markers)
                if (std::find(used.begin(), used.end(), m) == used.end()) used.push_back(m);
        resolved.emplace_back(std::move(r));
    }
    return resolved;
}

// An angle whose markers the file lacks (the paper's hip needs the trunk's CLAV, which a lower-body
// Plug-in Gait trial has not) has no value, and a warning says why; the others are computed. When
// no angle can be, the first reason is the error, with the ways out.
void explain_missing_markers(const Trial& trial, const MarkerSet& ms, const std::vector<Error>& missing, JointAngles& out) {
    if (missing.empty()) return;
    if (missing.size() == ms.angles.size())
        throw Error(trial.source, missing.front().problem() + "; no angle of this marker set can be computed (" +
                                      in_user_terms("choose another with --markerset, see gaitcmp markersets, or use --model pig|file",
                                                    "choose another with markerset=, or use Plug-in Gait's angles, "
                                                    "gaitcmp.angles(..., model='pig' or 'file')") +
                                      ")");
    for (const Error& e : missing) out.warnings.push_back(e.problem() + ": that angle has no value");
}

// The points the angle loop reads. Markers that need processing (gaps, low-pass) get an owned copy;
// the others are read in place. Midpoints are the mean of their markers, valid where all are.
class PointStore {
public:
    explicit PointStore(const Trial& trial) : n_(trial.frame_count), data_(trial.point_count()) {}

    MarkerGapFill add_marker(const Trial& trial, std::size_t m, const AngleOptions& options, const std::optional<Biquad>& lowpass) {
        const MarkerView v = trial.marker(m);
        MarkerGapFill gf;
        gf.label = std::string(v.label);
        const bool has_gap = std::find(v.valid.begin(), v.valid.end(), std::uint8_t{0}) != v.valid.end();
        if (!has_gap && !lowpass) {
            data_[m] = {v.xyz.data(), v.valid.data()};
            return gf;
        }
        FilledSamples& o = owned_.emplace_back(filled_copy(std::span(v.xyz.data(), 3 * n_), v.valid, options.max_gap_frames));
        static_cast<GapFill&>(gf) = o.fill;
        if (lowpass) lowpass_marker(o.xyz, o.valid, *lowpass);
        data_[m] = {o.xyz.data(), o.valid.data()};
        return gf;
    }

    PointData point(const ResolvedPoint& rp) {
        if (rp.markers.size() == 1) return data_[rp.markers[0]];
        FilledSamples& o = owned_.emplace_back(FilledSamples{std::vector<float>(3 * n_, 0.0f), std::vector<std::uint8_t>(n_, 1), {}});
        const float w = 1.0f / static_cast<float>(rp.markers.size());
        for (std::size_t m : rp.markers) {
            const PointData d = data_[m];
            for (std::size_t f = 0; f < n_; ++f) {
                o.valid[f] &= d.valid[f];
                for (int k = 0; k < 3; ++k) o.xyz[3 * f + k] += w * d.xyz[3 * f + k];
            }
        }
        return {o.xyz.data(), o.valid.data()};
    }

private:
    std::size_t n_;
    std::vector<PointData> data_;
    std::deque<FilledSamples> owned_;  // a deque: the addresses handed out stay valid
};

// The paper's eq. 1 for every frame: 4 points in, one angle out, no allocation; memory-bound
// (docs/performance.md). offset + sign * beta gives the clinical convention.
std::vector<double> two_vector_angles(const std::array<PointData, 4>& p, std::size_t n, double offset, double sign) {
    constexpr double kRadToDeg = 180.0 / std::numbers::pi;
    std::vector<double> values(n);
    for (std::size_t f = 0; f < n; ++f) {
        if (!(p[0].valid[f] & p[1].valid[f] & p[2].valid[f] & p[3].valid[f])) {
            values[f] = kNaN;
            continue;
        }
        const float* a = p[0].xyz + 3 * f;
        const float* b = p[1].xyz + 3 * f;
        const float* c = p[2].xyz + 3 * f;
        const float* d = p[3].xyz + 3 * f;
        const double ux = double(b[0]) - a[0], uy = double(b[1]) - a[1], uz = double(b[2]) - a[2];
        const double vx = double(d[0]) - c[0], vy = double(d[1]) - c[1], vz = double(d[2]) - c[2];
        const double dot = ux * vx + uy * vy + uz * vz;
        const double nn = (ux * ux + uy * uy + uz * uz) * (vx * vx + vy * vy + vz * vz);
        // A zero-length vector (coincident markers) has no direction: no angle.
        const double cosine = nn > 0 ? dot / std::sqrt(nn) : kNaN;
        values[f] = offset + sign * (std::acos(std::clamp(cosine, -1.0, 1.0)) * kRadToDeg);
    }
    return values;
}

// The processing, stated in every output.
void add_processing_notes(JointAngles& out, const AngleOptions& options, bool lowpass) {
    std::size_t left = 0;
    for (const auto& g : out.gap_fill) left += g.gaps_left;
    out.notes.push_back(gap_fill_note(options.max_gap_frames, out.gap_fill));
    out.notes.push_back(lowpass ? fmt::format("low-pass: zero-lag Butterworth, 2nd order run forward and backward (4th order effective), "
                                              "{} Hz cutoff per pass, applied to the markers",
                                              *options.lowpass_hz)
                                : std::string("low-pass: off (as in the paper)"));
    if (left > 0) out.warnings.push_back(unfilled_gaps_warning(left, options.max_gap_frames, out.gap_fill, "angle"));
}

}  // namespace

std::string unfilled_gap_reasons(int max_gap_frames, const std::vector<MarkerGapFill>& gap_fill) {
    GapFill sum;
    for (const auto& g : gap_fill) {
        sum.too_long += g.too_long;
        sum.at_end += g.at_end;
        sum.no_context += g.no_context;
        sum.never_seen += g.never_seen;
    }
    std::vector<std::string> parts;
    if (sum.too_long) parts.push_back(fmt::format("{} longer than {} frame{}", sum.too_long, max_gap_frames, max_gap_frames == 1 ? "" : "s"));
    if (sum.at_end) parts.push_back(fmt::format("{} at a trial end", sum.at_end));
    if (sum.no_context) parts.push_back(fmt::format("{} with fewer than 2 valid samples next to {} on a side", sum.no_context,
                                                    sum.no_context == 1 ? "it" : "them"));
    if (sum.never_seen) parts.push_back(fmt::format("{} marker{} never seen", sum.never_seen, sum.never_seen == 1 ? "" : "s"));
    return fmt::format("{}", fmt::join(parts, ", "));
}

std::string unfilled_gaps_warning(std::size_t left, int max_gap_frames, const std::vector<MarkerGapFill>& gap_fill, std::string_view output) {
    const std::string gaps = fmt::format("{} marker gap{}", left, left == 1 ? "" : "s");
    if (max_gap_frames <= 0) return fmt::format("{} (gap filling is off); their frames have no {}", gaps, output);
    return fmt::format("{} could not be filled ({}); their frames have no {}", gaps, unfilled_gap_reasons(max_gap_frames, gap_fill), output);
}

std::string gap_fill_note(int max_gap_frames, const std::vector<MarkerGapFill>& gap_fill) {
    if (max_gap_frames <= 0) return "gap filling: off";
    std::vector<std::string> filled;
    std::size_t left = 0;
    for (const auto& g : gap_fill) {
        if (g.frames_filled) filled.push_back(fmt::format("{} {}", g.label, g.frames_filled));
        left += g.gaps_left;
    }
    return fmt::format("gap filling: modified-Akima cubic spline (Boost.Math makima) over gaps of at most {} frames; "
                       "frames filled per marker: {}; {} gaps left invalid (longer, at a trial end, or without 2 valid "
                       "samples on a side)",
                       max_gap_frames, filled.empty() ? std::string("none") : fmt::format("{}", fmt::join(filled, ", ")), left);
}

void require_an_angle_value(const JointAngles& angles, const std::string& file) {
    for (const auto& v : angles.values_deg)
        if (std::any_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); })) return;
    throw Error(file, fmt::format("no angle has a value in any frame ({}){}", angles.frame_count == 0 ? "the trial has no frame" : "of " + std::to_string(angles.frame_count) + " frames",
                                  angles.warnings.empty() ? "" : fmt::format(": {}", fmt::join(angles.warnings, "; "))));
}

JointAngles compute_joint_angles(const Trial& trial, const MarkerSet& ms, const AngleOptions& options) {
    JointAngles out;
    out.markerset = ms.name;
    out.convention = options.convention;
    out.rate_hz = trial.point_rate_hz;
    out.first_frame = trial.first_frame;
    out.frame_count = trial.frame_count;

    std::vector<std::size_t> used;  // marker indices, first-use order
    std::vector<Error> missing;
    const auto resolved = resolve_endpoints(trial, ms, used, missing);
    explain_missing_markers(trial, ms, missing, out);
    std::optional<Biquad> lowpass;
    if (options.lowpass_hz) {
        try {
            lowpass = butterworth_lowpass(*options.lowpass_hz, trial.point_rate_hz);
        } catch (const Error& e) {
            throw Error(trial.source, e.problem());
        }
    }
    PointStore points(trial);
    for (std::size_t m : used) out.gap_fill.push_back(points.add_marker(trial, m, options, lowpass));

    const bool clinical = options.convention == Convention::Clinical;
    for (std::size_t ai = 0; ai < ms.angles.size(); ++ai) {
        const AngleSpec& spec = ms.angles[ai];
        out.names.push_back(spec.name);
        out.clinical_names.push_back(spec.clinical_name);
        if (!resolved[ai]) {
            out.values_deg.emplace_back(trial.frame_count, std::numeric_limits<double>::quiet_NaN());
            continue;
        }
        const AngleEndpoints& r = *resolved[ai];
        const std::array<PointData, 4> p{points.point(r[0]), points.point(r[1]), points.point(r[2]), points.point(r[3])};
        out.values_deg.push_back(two_vector_angles(p, trial.frame_count, clinical ? spec.clinical_offset_deg : 0.0,
                                                   clinical ? spec.clinical_sign : 1.0));
    }
    add_processing_notes(out, options, lowpass.has_value());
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
