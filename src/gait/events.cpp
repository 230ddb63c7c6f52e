// Gait events from the file: label recognition, and the dispatch between file and kinematic events.
#include "gaitcmp/events.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <set>

#include <boost/math/statistics/univariate_statistics.hpp>

#include "common.hpp"
#include "gaitcmp/error.hpp"
#include "gaitcmp/filters.hpp"
#include "gaitcmp/text.hpp"

namespace gaitcmp {

std::string_view to_string(GaitEventType t) noexcept {
    return t == GaitEventType::FootStrike ? "Foot Strike" : "Foot Off";
}
std::string_view to_string(EventSource s) noexcept {
    switch (s) {
        case EventSource::Auto: return "auto";
        case EventSource::File: return "file";
        case EventSource::Kinematic: return "kinematic";
    }
    return "auto";
}
std::string_view to_string(EventOrigin o) noexcept {
    switch (o) {
        case EventOrigin::File: return "file";
        case EventOrigin::KinematicCoordinate: return "kinematic:coordinate";
        case EventOrigin::KinematicVelocity: return "kinematic:velocity";
        case EventOrigin::ForcePlate: return "forceplate";
    }
    return "?";
}

std::string_view to_string(DetectionMethod m) noexcept {
    return m == DetectionMethod::Coordinate ? "coordinate" : "velocity";
}

namespace gait_detail {
double median(std::vector<double>& v) {
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    return boost::math::statistics::median(v);
}

double median_where_lowest(std::vector<std::pair<double, double>>& samples, double fallback) {
    if (samples.size() < 10) return fallback;
    const auto cut = samples.begin() + static_cast<std::ptrdiff_t>(samples.size() / 10);
    std::nth_element(samples.begin(), cut, samples.end());
    std::vector<double> v;
    for (auto it = samples.begin(); it != cut; ++it) v.push_back(it->second);
    return median(v);
}

std::string squash(std::string_view s) {
    std::string out;
    for (char c : s)
        if (std::isalnum(static_cast<unsigned char>(c))) out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    return out;
}

FilledMarker short_gaps_filled(const Trial& t, std::size_t marker, double max_gap_s) {
    const MarkerView v = t.marker(marker);
    FilledMarker out{std::vector<float>(v.xyz.data(), v.xyz.data() + 3 * t.frame_count),
                     std::vector<std::uint8_t>(v.valid.begin(), v.valid.end()), 0, 0, 0};
    out.max_gap_frames = static_cast<int>(std::floor(max_gap_s * t.point_rate_hz + 1e-9));
    if (out.max_gap_frames < 1) return out;
    const GapFill g = fill_gaps(out.xyz, out.valid, out.max_gap_frames);
    out.gaps_filled = g.gaps_filled;
    out.frames_filled = g.frames_filled;
    return out;
}

double foot_length(const Trial& t, std::size_t heel, std::size_t toe) {
    const MarkerView h = t.marker(heel), o = t.marker(toe);
    std::vector<double> d;
    for (std::size_t f = 0; f < t.frame_count; ++f)
        if (h.is_valid(f) && o.is_valid(f))
            d.push_back((h.xyz.col(static_cast<Eigen::Index>(f)) - o.xyz.col(static_cast<Eigen::Index>(f))).cast<double>().norm());
    return median(d);
}

void sort_events(std::vector<GaitEvent>& ev) {
    std::stable_sort(ev.begin(), ev.end(), [](const GaitEvent& a, const GaitEvent& b) {
        if (a.frame_number != b.frame_number) return a.frame_number < b.frame_number;
        if (a.side != b.side) return a.side < b.side;
        return a.type < b.type;
    });
}
}  // namespace gait_detail

namespace {
using gait_detail::squash;

// Spellings of the event types after squash() (docs/events.md, "label spellings"). "Initial contact" is the
// clinical name of foot strike (Perry, "Gait Analysis", 1992); "IC" appears in c3d.org sample18.
struct TypeSpelling {
    std::string_view text;
    GaitEventType type;
};
constexpr std::array<TypeSpelling, 19> kTypes{{
    {"footstrike", GaitEventType::FootStrike},   {"fs", GaitEventType::FootStrike},
    {"heelstrike", GaitEventType::FootStrike},   {"hs", GaitEventType::FootStrike},
    {"initialcontact", GaitEventType::FootStrike}, {"ic", GaitEventType::FootStrike},
    {"footcontact", GaitEventType::FootStrike},  {"fc", GaitEventType::FootStrike},
    {"heelcontact", GaitEventType::FootStrike},  {"hc", GaitEventType::FootStrike},
    {"footoff", GaitEventType::FootOff},         {"fo", GaitEventType::FootOff},
    {"toeoff", GaitEventType::FootOff},          {"to", GaitEventType::FootOff},
    {"toelift", GaitEventType::FootOff},         {"footlift", GaitEventType::FootOff},
    {"footoffground", GaitEventType::FootOff},   {"finalcontact", GaitEventType::FootOff},
    {"lastcontact", GaitEventType::FootOff},
}};

std::optional<GaitEventType> type_of(std::string_view squashed) {
    for (const auto& t : kTypes)
        if (t.text == squashed) return t.type;
    return std::nullopt;
}

std::optional<Side> side_word(std::string_view squashed) {
    if (squashed == "left" || squashed == "l" || squashed == "lt") return Side::Left;
    if (squashed == "right" || squashed == "r" || squashed == "rt") return Side::Right;
    return std::nullopt;
}

struct Parsed {
    std::optional<Side> side;
    GaitEventType type;
};
// The label alone, possibly with a side prefix or suffix: "RHS", "Left Foot Off", "HS_L".
std::optional<Parsed> parse_label(std::string_view squashed) {
    if (auto t = type_of(squashed)) return Parsed{std::nullopt, *t};
    static constexpr std::array<std::pair<std::string_view, Side>, 4> kAffixes{
        {{"left", Side::Left}, {"right", Side::Right}, {"l", Side::Left}, {"r", Side::Right}}};
    for (const auto& [affix, side] : kAffixes) {
        if (squashed.size() > affix.size() && squashed.starts_with(affix))
            if (auto t = type_of(squashed.substr(affix.size()))) return Parsed{side, *t};
        if (squashed.size() > affix.size() && squashed.ends_with(affix))
            if (auto t = type_of(squashed.substr(0, squashed.size() - affix.size()))) return Parsed{side, *t};
    }
    return std::nullopt;
}
}  // namespace

std::optional<EventKind> classify_event(std::string_view context, std::string_view label) {
    const auto parsed = parse_label(squash(label));
    if (!parsed) return std::nullopt;
    const auto context_side = side_word(squash(context));
    if (parsed->side && context_side && *parsed->side != *context_side) return std::nullopt;  // contradictory
    const auto side = parsed->side ? parsed->side : context_side;
    if (!side) return std::nullopt;
    return EventKind{*side, parsed->type};
}

GaitEvents file_gait_events(const Trial& trial) {
    GaitEvents out;
    out.source_used = "file";
    std::set<std::string> unrecognised;
    std::set<std::tuple<int, int, int>> seen;
    std::size_t outside = 0;
    const long long first = trial.first_frame, last = static_cast<long long>(trial.last_frame());
    for (const Event& e : trial.events) {
        const auto kind = classify_event(e.context, e.label);
        if (!kind) {
            unrecognised.insert(e.context.empty() ? e.label : e.context + " " + e.label);
            continue;
        }
        // An event past the trial's frames (a truncated file, or events of a longer recording) has
        // no data: it would make cycles of frames the trial does not hold.
        if (e.frame_number < first || e.frame_number > last) {
            ++outside;
            continue;
        }
        // Header and EVENT-group copies of one event are merged by the reader; drop any leftover twin.
        if (!seen.insert({static_cast<int>(kind->side), static_cast<int>(kind->type), e.frame_number}).second) continue;
        out.events.push_back({kind->side, kind->type, e.frame_number, trial.file_time_s(e.frame_number), EventOrigin::File});
    }
    gait_detail::sort_events(out.events);
    if (outside > 0)
        out.warnings.push_back(fmt::format("{} file event(s) lie outside the trial's frames {}-{} (a truncated file?) and are not used",
                                           outside, first, last));
    if (!unrecognised.empty() && !out.events.empty()) {
        std::vector<std::string> quoted;
        for (const auto& u : unrecognised) quoted.push_back("'" + u + "'");
        out.warnings.push_back(fmt::format("file events not taken as foot strike / foot off: {}", first_few(quoted, 10)));
    }
    return out;
}

namespace {

// The file's events may cover part of a long trial (a lab labels the strides over its force
// plates, or the first few): the cycles outside them are then not compared, without a word. When
// the markers show a whole cycle outside the file's events (two foot strikes of one side before
// the first file event, or after the last), that is said. Nothing is said when the detector cannot
// run on the trial's markers.
void say_cycles_outside_the_file_events(const Trial& trial, const EventOptions& options, GaitEvents& file) {
    const auto [lo, hi] = std::minmax_element(file.events.begin(), file.events.end(),
                                              [](const GaitEvent& a, const GaitEvent& b) { return a.frame_number < b.frame_number; });
    // A detected strike within 0.1 s of the file's first or last event is that event (the detector's
    // frames differ from a lab's by a few). A whole cycle outside needs two strikes, at least
    // min_interval_s apart, beyond that: without as many frames before the first event or after the
    // last, the markers are not searched (the file's events span the trial, the usual case).
    const int near = std::max(1, static_cast<int>(std::lround(0.1 * trial.point_rate_hz)));
    const int room = near + static_cast<int>(std::lround(options.detection.min_interval_s * trial.point_rate_hz));
    if (lo->frame_number - trial.first_frame <= room && trial.last_frame() - hi->frame_number <= room) return;
    GaitEvents detected;
    try {
        detected = detect_gait_events(trial, options.method, options.detection);
    } catch (const Error&) {
        return;
    }
    std::vector<std::string> sides;
    for (Side side : {Side::Left, Side::Right}) {
        std::vector<int> before, after;
        for (const GaitEvent& e : detected.events) {
            if (e.side != side || e.type != GaitEventType::FootStrike) continue;
            if (e.frame_number < lo->frame_number - near) before.push_back(e.frame_number);
            if (e.frame_number > hi->frame_number + near) after.push_back(e.frame_number);
        }
        std::vector<int> outside;
        if (before.size() >= 2) outside.insert(outside.end(), before.begin(), before.end());
        if (after.size() >= 2) outside.insert(outside.end(), after.begin(), after.end());
        if (!outside.empty()) sides.push_back(fmt::format("{} {}", side_word(side), fmt::join(outside, " ")));
    }
    if (sides.empty()) return;
    file.warnings.push_back(fmt::format("the file's events cover frames {}-{} of {}-{}, and the markers show whole cycles outside "
                                        "them (foot strikes: {}) that have no events from the file; {} detects the events "
                                        "of the whole trial",
                                        lo->frame_number, hi->frame_number, trial.first_frame, trial.last_frame(),
                                        fmt::join(sides, "; "), in_user_terms("--source kinematic", "source='kinematic'")));
}

}  // namespace

GaitEvents gait_events(const Trial& trial, const EventOptions& options) {
    if (options.source != EventSource::Kinematic) {
        GaitEvents file = file_gait_events(trial);
        if (!file.events.empty()) {
            if (options.source == EventSource::Auto) say_cycles_outside_the_file_events(trial, options, file);
            return file;
        }
        if (options.source == EventSource::File)
            throw Error(trial.source,
                        "the file has no foot strike / foot off events" +
                            std::string(file.warnings.empty() ? "" : " within its frames") +
                            " (recognised labels: Foot Strike, Foot Off, Heel Strike, Toe Off, HS, TO, FS, FO, IC with a side "
                            "context or L/R prefix)");
        GaitEvents detected = detect_gait_events(trial, options.method, options.detection);
        detected.warnings.insert(detected.warnings.begin(), file.warnings.begin(), file.warnings.end());
        return detected;
    }
    return detect_gait_events(trial, options.method, options.detection);
}

std::vector<Event> to_c3d_events(const GaitEvents& events, const Trial& trial) {
    std::string subject;
    for (const Event& e : trial.events)
        if (!e.subject.empty()) {
            subject = e.subject;
            break;
        }
    std::vector<Event> out;
    for (const GaitEvent& g : events.events) {
        Event e;
        e.context = std::string(to_string(g.side));
        e.label = std::string(to_string(g.type));
        // Vicon Nexus's own descriptions and icon ids (1 foot strike, 2 foot off), so Nexus and Mokka
        // draw the familiar markers.
        e.description = g.type == GaitEventType::FootStrike ? "The instant the heel strikes the ground"
                                                             : "The instant the toe leaves the ground";
        e.subject = subject;
        e.frame_number = g.frame_number;
        e.time_s = trial.file_time_s(g.frame_number);
        e.icon_id = g.type == GaitEventType::FootStrike ? 1 : 2;
        e.in_group = true;
        e.in_header = true;
        out.push_back(std::move(e));
    }
    return out;
}

}  // namespace gaitcmp
