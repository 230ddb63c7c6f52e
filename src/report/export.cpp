#include <fmt/format.h>

#include <cmath>

#include "gaitcmp/error.hpp"
#include "gaitcmp/export.hpp"
#include "gaitcmp/forceplates.hpp"

namespace gaitcmp {

namespace {

std::vector<std::size_t> selected_markers(const Trial& t, const ExportOptions& o, bool stored_only) {
    std::vector<std::size_t> idx;
    if (o.markers.empty()) {
        for (std::size_t i = 0; i < t.point_count(); ++i)
            if (!stored_only || i >= t.point_label_stored.size() || t.point_label_stored[i]) idx.push_back(i);
        return idx;
    }
    for (const auto& m : o.markers) {
        auto i = t.find_marker(m);
        if (!i) throw Error(t.source, fmt::format("no marker labelled '{}' (export --markers)", m));
        idx.push_back(*i);
    }
    return idx;
}

void append_float(std::string& out, float v) {
    if (std::isfinite(v)) fmt::format_to(std::back_inserter(out), "{}", v);
    else out += "null";
}

void append_point_array(std::string& out, const Trial& t, std::size_t m) {
    const MarkerView mv = t.marker(m);
    out += '[';
    for (std::size_t f = 0; f < t.frame_count; ++f) {
        if (f) out += ',';
        if (!mv.is_valid(f)) {
            out += "null";
            continue;
        }
        out += '[';
        append_float(out, mv.xyz(0, static_cast<Eigen::Index>(f)));
        out += ',';
        append_float(out, mv.xyz(1, static_cast<Eigen::Index>(f)));
        out += ',';
        append_float(out, mv.xyz(2, static_cast<Eigen::Index>(f)));
        out += ']';
    }
    out += ']';
}

nlohmann::json events_json(const Trial& t) {
    nlohmann::json ev = nlohmann::json::array();
    for (const Event& e : t.events) {
        ev.push_back({{"context", sanitize_utf8(e.context)},
                      {"label", sanitize_utf8(e.label)},
                      {"description", sanitize_utf8(e.description)},
                      {"time", e.time_s},
                      {"frame", e.frame_number},
                      {"source", e.in_group && e.in_header ? "header+group" : e.in_group ? "group" : "header"}});
    }
    return ev;
}

nlohmann::json string_array(const std::vector<std::string>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& s : v) a.push_back(sanitize_utf8(s));
    return a;
}

}  // namespace

std::string trial_to_json(const Trial& t, const ExportOptions& o) {
    const auto markers = selected_markers(t, o, true);
    std::string out;
    out.reserve(64 + markers.size() * t.frame_count * 30 + t.analog.size() * 10);
    nlohmann::json head;
    std::vector<std::string> labels;
    for (auto m : markers) labels.push_back(t.point_labels[m]);
    out += fmt::format("{{\"point_rate\":{},\"first_frame\":{},\"frames\":{},\"processor\":{},\"storage\":{},\"point_units\":{},",
                       t.point_rate_hz, t.first_frame, t.frame_count, json_string(to_string(t.processor)),
                       json_string(to_string(t.storage)), json_string(t.point_units));
    out += "\"point_labels\":" + string_array(labels).dump() + ",\"points\":[";
    for (std::size_t k = 0; k < markers.size(); ++k) {
        if (k) out += ',';
        append_point_array(out, t, markers[k]);
    }
    out += "],";
    // Points the file does not label (no POINT:LABELS entry) are not mixed with labelled ones.
    if (o.markers.empty()) {
        out += "\"unlabelled_points\":[";
        bool first = true;
        for (std::size_t m = 0; m < t.point_count(); ++m) {
            if (m < t.point_label_stored.size() && t.point_label_stored[m]) continue;
            if (!first) out += ',';
            first = false;
            out += "{\"name\":" + json_string(t.point_labels[m]) + ",\"index\":" + std::to_string(m) + ",\"points\":";
            append_point_array(out, t, m);
            out += '}';
        }
        out += "],";
    }
    out += "\"force_plates\":" + force_plates_to_json(force_plates(t)).dump() + ",";  // docs/forceplates.md
    out += fmt::format("\"analog_rate\":{},\"analog_samples_per_frame\":{},\"analog_labels\":", t.analog_rate_hz,
                       t.analog_samples_per_frame);
    out += string_array(t.analog_labels).dump() + ",\"analog_units\":" + string_array(t.analog_units).dump() + ",\"analogs\":[";
    for (std::size_t c = 0; c < t.analog_count(); ++c) {
        if (c) out += ',';
        out += '[';
        const auto ch = t.analog_channel(c);
        for (std::size_t s = 0; s < ch.size(); ++s) {
            if (s) out += ',';
            append_float(out, ch[s]);
        }
        out += ']';
    }
    out += "],\"events\":" + events_json(t).dump() + ",\"warnings\":" + string_array(t.warnings).dump() + "}\n";
    return out;
}

std::string trial_to_csv(const Trial& t, const ExportOptions& o) {
    const auto markers = selected_markers(t, o, false);
    std::string out;
    out += "frame,time_s";
    for (auto m : markers)
        for (const char* axis : {"_x", "_y", "_z"}) out += "," + csv_text(t.point_labels[m] + axis);
    const std::size_t spf = t.analog_samples_per_frame;
    if (o.analogs_in_csv)
        for (std::size_t c = 0; c < t.analog_count(); ++c)
            for (std::size_t s = 0; s < spf; ++s)
                out += "," + csv_text(spf == 1 ? t.analog_labels[c] : fmt::format("{}_{}", t.analog_labels[c], s + 1));
    out += '\n';
    for (std::size_t f = 0; f < t.frame_count; ++f) {
        // time_s = (frame_number - first_frame) / rate: 0 at the trial's first frame (README).
        fmt::format_to(std::back_inserter(out), "{},{}", t.first_frame + static_cast<long>(f),
                       csv_number(t.point_rate_hz > 0 ? static_cast<double>(f) / t.point_rate_hz : 0.0));
        for (auto m : markers) {
            const std::size_t k = m * t.frame_count + f;
            if (t.valid[k]) fmt::format_to(std::back_inserter(out), ",{},{},{}", t.xyz[3 * k], t.xyz[3 * k + 1], t.xyz[3 * k + 2]);
            else out += ",,,";
        }
        if (o.analogs_in_csv)
            for (std::size_t c = 0; c < t.analog_count(); ++c) {
                const auto ch = t.analog_channel(c);
                for (std::size_t s = 0; s < spf; ++s) {
                    out += ',';
                    if (std::isfinite(ch[f * spf + s])) fmt::format_to(std::back_inserter(out), "{}", ch[f * spf + s]);
                }
            }
        out += '\n';
    }
    return out;
}

nlohmann::json with_reading_warnings(const Trial& trial, nlohmann::json doc) {
    nlohmann::json w = nlohmann::json::array();
    for (const auto& s : trial.warnings) w.push_back(sanitize_utf8(s));
    if (doc.contains("warnings"))
        for (auto& s : doc["warnings"]) w.push_back(std::move(s));
    doc["warnings"] = std::move(w);
    return doc;
}

nlohmann::json force_plates_json(const Trial& trial, const ForcePlates& plates) {
    return with_reading_warnings(trial, force_plates_to_json(plates));
}

nlohmann::json trial_summary_json(const Trial& t) {
    std::size_t valid = 0;
    for (auto v : t.valid) valid += v;
    return {{"file", sanitize_utf8(t.source)},
            {"processor", to_string(t.processor)},
            {"storage", to_string(t.storage)},
            {"point_rate", t.point_rate_hz},
            {"analog_rate", t.analog_rate_hz},
            {"first_frame", t.first_frame},
            {"last_frame", t.last_frame()},
            {"frames", t.frame_count},
            {"duration_s", t.duration_s()},
            {"point_count", t.point_count()},
            {"point_units", sanitize_utf8(t.point_units)},
            {"valid_point_samples", valid},
            {"analog_count", t.analog_count()},
            {"analog_samples_per_frame", t.analog_samples_per_frame},
            {"point_labels", string_array(t.point_labels)},
            {"analog_labels", string_array(t.analog_labels)},
            {"events", events_json(t)},
            {"parameter_groups", t.parameters.groups.size()},
            {"warnings", string_array(t.warnings)}};
}

// Every field on its own line: a line break in a label or a file name shows as U+FFFD.
std::string trial_summary_text(const Trial& t) {
    std::string s;
    auto line = [&](std::string_view k, const std::string& v) { s += fmt::format("{:<18}{}\n", k, v); };
    line("file", one_line(t.source));
    line("format", fmt::format("{} processor, {} storage", to_string(t.processor), to_string(t.storage)));
    line("point rate", fmt::format("{} Hz", t.point_rate_hz));
    line("frames", fmt::format("{}-{} ({} frames, {:.3f} s)", t.first_frame, t.last_frame(), t.frame_count, t.duration_s()));
    line("points", fmt::format("{} ({})", t.point_count(), t.point_units.empty() ? "no units" : one_line(t.point_units)));
    line("analogs", fmt::format("{} channels at {} Hz ({} per frame)", t.analog_count(), t.analog_rate_hz, t.analog_samples_per_frame));
    std::string labels;
    // A label with a blank or a quote (c3d.org's "l mall"), or an empty one, is shown quoted as a JSON
    // string, so the blanks between labels are never ambiguous.
    for (std::size_t i = 0; i < t.point_labels.size(); ++i) {
        const std::string& label = t.point_labels[i];
        const bool plain = !label.empty() && label.find_first_of(" \t\"") == std::string::npos;
        labels += (i ? " " : "") + (plain ? one_line(label) : json_string(label));
    }
    line("point labels", labels.empty() ? "-" : labels);
    labels.clear();
    for (std::size_t i = 0; i < t.analog_labels.size(); ++i) labels += (i ? " | " : "") + one_line(t.analog_labels[i]);
    line("analog labels", labels.empty() ? "-" : labels);
    line("events", std::to_string(t.events.size()));
    for (const Event& e : t.events)
        s += fmt::format("  frame {:>6}  {:>9.4f} s  {:<8} {}\n", e.frame_number, e.time_s, one_line(e.context), one_line(e.label));
    return s;
}

namespace {

// A parameter's values as the format stores them: strings for Char (one per dims[0]-wide row),
// numbers otherwise, in C3D order (dims[0] fastest).
nlohmann::json parameter_values(const Parameter& p) {
    if (p.type == ParameterType::Char) {
        if (p.dims.size() <= 1) return sanitize_utf8(p.string());
        return string_array(p.strings());
    }
    nlohmann::json v = nlohmann::json::array();
    for (double x : p.numbers()) {
        if (std::isfinite(x))
            v.push_back(x);
        else
            v.push_back(nullptr);
    }
    return v;
}

}  // namespace

nlohmann::json parameters_json(const ParameterTree& tree) {
    nlohmann::json groups = nlohmann::json::array();
    for (const auto& g : tree.groups) {
        nlohmann::json params = nlohmann::json::array();
        for (const auto& p : g.parameters)
            params.push_back({{"name", sanitize_utf8(p.name)},
                              {"type", to_string(p.type)},
                              {"dims", p.dims},
                              {"locked", p.locked},
                              {"description", sanitize_utf8(p.description)},
                              {"values", parameter_values(p)}});
        groups.push_back({{"group", sanitize_utf8(g.name)},
                          {"id", g.id},
                          {"locked", g.locked},
                          {"description", sanitize_utf8(g.description)},
                          {"parameters", std::move(params)}});
    }
    return groups;
}

// One line per group and parameter, whatever its text holds (a line break in a value would forge a
// line of the listing).
std::string parameters_text(const ParameterTree& tree) {
    std::string s;
    for (const auto& g : tree.groups) {
        s += fmt::format("{}  (group {}{}){}\n", one_line(g.name), g.id, g.locked ? ", locked" : "",
                         g.description.empty() ? "" : "  " + one_line(g.description));
        for (const auto& p : g.parameters) {
            const std::string dims = p.dims.empty() ? "scalar" : fmt::format("{}", fmt::join(p.dims, "x"));
            const nlohmann::json v = parameter_values(p);
            std::string values = v.is_string() ? v.get<std::string>() : v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
            if (values.size() > 200) values = values.substr(0, 200) + fmt::format("... ({} bytes)", values.size());
            s += fmt::format("  {}:{}  {} [{}]{}  {}{}\n", one_line(g.name), one_line(p.name), to_string(p.type), dims,
                             p.locked ? " locked" : "", one_line(values),
                             p.description.empty() ? "" : "  -- " + one_line(p.description));
        }
    }
    return s;
}

}  // namespace gaitcmp
