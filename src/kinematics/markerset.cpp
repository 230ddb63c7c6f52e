// Marker-set files (gaitcmp/markerset.hpp): parsing with toml++, label resolution with alternative
// labels, subject prefixes and "did you mean" suggestions.
#include "gaitcmp/markerset.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include "gaitcmp/error.hpp"
#include "gaitcmp/text.hpp"
#include "presets.hpp"

namespace gaitcmp {

const AngleSpec* MarkerSet::find(std::string_view angle_name) const {
    for (const auto& a : angles)
        if (a.name == angle_name) return &a;
    return nullptr;
}

namespace {

constexpr std::size_t kMaxAngleName = 64;  // bytes; the presets' longest is 6

using PointTable = std::vector<std::pair<std::string, PointSpec>>;

const PointSpec* find_named(const PointTable& t, std::string_view name) {
    for (const auto& [k, p] : t)
        if (k == name) return &p;
    return nullptr;
}

[[noreturn]] void bad(const std::string& source, const std::string& what) { throw Error(source, "marker set: " + what); }

PointSpec parse_point(const toml::node& node, const PointTable& named, const std::string& source, const std::string& where,
                      int depth = 0) {
    if (depth > 8) bad(source, where + ": midpoints nested too deeply");
    PointSpec p;
    if (const auto* s = node.as_string()) {
        const std::string label = s->get();
        if (label.empty()) bad(source, where + ": empty label");
        if (const PointSpec* n = find_named(named, label)) return *n;
        p.name = label;
        p.alternatives = {label};
        return p;
    }
    if (const auto* arr = node.as_array()) {
        for (const auto& e : *arr) {
            const auto* s = e.as_string();
            if (!s || s->get().empty()) bad(source, where + ": alternative labels must be non-empty strings");
            p.alternatives.push_back(s->get());
        }
        if (p.alternatives.empty()) bad(source, where + ": empty list of alternative labels");
        p.name = p.alternatives.front();
        return p;
    }
    if (const auto* tbl = node.as_table()) {
        const auto* mid = tbl->get("midpoint");
        const auto* arr = mid ? mid->as_array() : nullptr;
        if (!arr || arr->empty()) bad(source, where + ": a table endpoint needs midpoint = [endpoint, ...]");
        std::vector<std::string> names;
        for (std::size_t i = 0; i < arr->size(); ++i) {
            p.midpoint.push_back(parse_point(*arr->get(i), named, source, where + fmt::format(".midpoint[{}]", i), depth + 1));
            names.push_back(p.midpoint.back().name);
        }
        p.name = "midpoint(" + fmt::format("{}", fmt::join(names, ", ")) + ")";
        return p;
    }
    bad(source, where + ": an endpoint is a label, a list of alternative labels or {midpoint = [...]}");
}

// Upper case without blanks, underscores, hyphens and subject prefix, for "looks close" suggestions.
std::string normalise(std::string_view s) {
    if (auto c = s.rfind(':'); c != std::string_view::npos) s.remove_prefix(c + 1);
    std::string r;
    for (char ch : s)
        if (!std::isspace(static_cast<unsigned char>(ch)) && ch != '_' && ch != '-') r += static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    return r;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j)
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
        std::swap(prev, cur);
    }
    return prev[b.size()];
}


}  // namespace

MarkerSet parse_markerset(std::string_view text, const std::string& source) {
    toml::table doc;
    try {
        doc = toml::parse(text, source);
    } catch (const toml::parse_error& e) {
        throw Error(source, fmt::format("marker set: TOML error at line {}: {}", e.source().begin.line, e.description()));
    }
    MarkerSet ms;
    ms.source = source;
    ms.text = std::string(text);
    ms.name = doc["name"].value_or(std::string{});
    if (ms.name.empty()) bad(source, "missing name = \"...\"");
    ms.description = doc["description"].value_or(std::string{});

    PointTable named;
    if (const auto* pts = doc["points"].as_table()) {
        for (const auto& [k, v] : *pts) {
            PointSpec p = parse_point(v, named, source, "points." + std::string(k.str()));
            p.name = std::string(k.str());
            named.emplace_back(std::string(k.str()), std::move(p));
        }
    }
    const auto* angles = doc["angle"].as_array();
    if (!angles || angles->empty()) bad(source, "no [[angle]] entries");
    for (std::size_t i = 0; i < angles->size(); ++i) {
        const auto* t = angles->get(i)->as_table();
        const std::string where = fmt::format("angle[{}]", i);
        if (!t) bad(source, where + " is not a table");
        AngleSpec a;
        a.name = (*t)["name"].value_or(std::string{});
        if (a.name.empty()) bad(source, where + ": missing name");
        // The name heads table rows, plot titles and file names: one short line of text.
        if (!is_clean_utf8(a.name) || a.name.find_first_of("\t\n") != std::string::npos || a.name.size() > kMaxAngleName)
            bad(source, fmt::format("{}: the name '{}' must be one line of text of at most {} bytes, without control characters",
                                    where, one_line(a.name.substr(0, kMaxAngleName)), kMaxAngleName));
        if (ms.find(a.name)) bad(source, "angle '" + a.name + "' defined twice");
        for (const char* key : {"v1", "v2"}) {
            const auto* v = (*t)[key].as_array();
            if (!v || v->size() != 2) bad(source, fmt::format("angle '{}': {} must be [from, to]", a.name, key));
            VectorSpec vs{parse_point(*v->get(0), named, source, fmt::format("angle '{}'.{}[0]", a.name, key)),
                          parse_point(*v->get(1), named, source, fmt::format("angle '{}'.{}[1]", a.name, key))};
            (std::string_view(key) == "v1" ? a.v1 : a.v2) = std::move(vs);
        }
        if (const auto* c = (*t)["clinical"].as_table()) {
            a.clinical_offset_deg = (*c)["offset_deg"].value_or(180.0);
            a.clinical_sign = (*c)["sign"].value_or(-1.0);
            a.clinical_name = (*c)["name"].value_or(std::string{});
            if (a.clinical_sign != 1.0 && a.clinical_sign != -1.0)
                bad(source, fmt::format("angle '{}': clinical.sign must be 1 or -1", a.name));
        }
        ms.angles.push_back(std::move(a));
    }
    return ms;
}

std::vector<PresetInfo> markerset_presets() {
    std::vector<PresetInfo> r;
    for (const auto& p : presets::kPresets) {
        const MarkerSet ms = parse_markerset(p.text, "preset:" + std::string(p.name));
        r.push_back({ms.name, ms.description});
    }
    return r;
}

std::string_view markerset_preset_text(std::string_view name) {
    std::vector<std::string> names;
    for (const auto& p : presets::kPresets) {
        if (p.name == name) return p.text;
        names.emplace_back(p.name);
    }
    throw Error(std::string(name), fmt::format("no marker-set preset named '{}' (presets: {}; or give a .toml file)", name,
                                               fmt::join(names, ", ")));
}

bool is_markerset_file(std::string_view name_or_path) {
    if (name_or_path.find('/') != std::string_view::npos) return true;
    constexpr std::string_view ext = ".toml";  // in any case: set.TOML is a file too
    return name_or_path.size() >= ext.size() &&
           std::equal(ext.begin(), ext.end(), name_or_path.end() - static_cast<std::ptrdiff_t>(ext.size()),
                      [](char a, char b) { return a == std::tolower(static_cast<unsigned char>(b)); });
}

MarkerSet load_markerset(const std::string& name_or_path) {
    if (!is_markerset_file(name_or_path)) return parse_markerset(markerset_preset_text(name_or_path), "preset:" + name_or_path);
    std::ifstream in(name_or_path, std::ios::binary);
    if (!in) throw Error(name_or_path, "cannot open marker-set file");
    std::stringstream ss;
    ss << in.rdbuf();
    return parse_markerset(ss.str(), name_or_path);
}

ResolvedPoint resolve_point(const Trial& trial, const PointSpec& point, std::string_view angle_name, std::string_view ms_name) {
    ResolvedPoint r;
    if (!point.midpoint.empty()) {
        for (const auto& p : point.midpoint) {
            ResolvedPoint c = resolve_point(trial, p, angle_name, ms_name);
            r.markers.insert(r.markers.end(), c.markers.begin(), c.markers.end());
        }
        return r;
    }
    if (auto i = trial.find_preferred_marker(point.alternatives)) {
        r.markers.push_back(*i);
        return r;
    }
    // Suggestions: labels within edit distance 2 of an alternative, or containing it.
    std::vector<std::pair<std::size_t, std::string>> close;
    for (const auto& have : trial.point_labels) {
        const std::string h = normalise(have);
        std::size_t best = 99;
        for (const auto& want : point.alternatives) {
            const std::string w = normalise(want);
            std::size_t d = edit_distance(h, w);
            if (!w.empty() && !h.empty() && (h.find(w) != std::string::npos || w.find(h) != std::string::npos)) d = std::min<std::size_t>(d, 1);
            best = std::min(best, d);
        }
        if (best <= 2) close.emplace_back(best, have);
    }
    std::stable_sort(close.begin(), close.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<std::string> shown;
    for (std::size_t i = 0; i < close.size() && i < 8; ++i) shown.push_back("'" + close[i].second + "'");
    std::vector<std::string> tried;
    for (const auto& l : point.alternatives) tried.push_back("'" + l + "'");
    throw Error(trial.source,
                fmt::format("marker set '{}': angle '{}' needs marker {} (tried {}); {}", ms_name, angle_name, point.name,
                            fmt::join(tried, ", "),
                            shown.empty() ? fmt::format("no label looks close among the file's {} labels", trial.point_labels.size())
                                          : fmt::format("labels that look close: {}", fmt::join(shown, ", "))));
}

}  // namespace gaitcmp
