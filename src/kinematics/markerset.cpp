// Marker-set files (gaitcmp/markerset.hpp): parsing with toml++, label resolution with alternative
// labels, subject prefixes and "did you mean" suggestions.
#include "gaitcmp/markerset.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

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
// Sizes no marker set comes near (the presets: 6 angles, 15 points, 4 labels a point, 2 markers an
// endpoint), refused before they cost: a point may name other points, so 40 lines of nested
// midpoints otherwise made an endpoint of 2^40 markers (gigabytes from a file under 1 kB).
constexpr std::size_t kMaxAngles = 256, kMaxPoints = 1024, kMaxAlternatives = 64, kMaxEndpointMarkers = 64;

using PointTable = std::vector<std::pair<std::string, PointSpec>>;

[[noreturn]] void bad(const std::string& source, const std::string& what) { throw Error(source, "marker set: " + what); }

// The markers an endpoint reads: its own label or the markers of its midpoint's endpoints.
std::size_t marker_count(const PointSpec& p) {
    if (p.midpoint.empty()) return 1;
    std::size_t n = 0;
    for (const auto& m : p.midpoint) n += marker_count(m);
    return n;
}

// The [points] table, each parsed when first named: a point may name one defined after it (the
// table is read in key order, so "P10" names "P9" before it is read). A point named while it is
// being parsed (LASI = "LASI", or A = "B" with B = "A") is the marker of that label.
struct NamedPoints {
    const toml::table* raw = nullptr;
    std::string source;
    PointTable done;
    std::vector<std::string> parsing;
    const PointSpec* get(const std::string& name, int depth);
};

PointSpec parse_point(const toml::node& node, NamedPoints& named, const std::string& where, int depth = 0) {
    const std::string& source = named.source;
    if (depth > 8) bad(source, where + ": midpoints nested too deeply");
    PointSpec p;
    if (const auto* s = node.as_string()) {
        const std::string label = s->get();
        if (label.empty()) bad(source, where + ": empty label");
        if (const PointSpec* n = named.get(label, depth)) return *n;
        p.name = label;
        p.alternatives = {label};
        return p;
    }
    if (const auto* arr = node.as_array()) {
        if (arr->size() > kMaxAlternatives) bad(source, fmt::format("{}: more than {} alternative labels", where, kMaxAlternatives));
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
        std::size_t markers = 0;
        for (std::size_t i = 0; i < arr->size(); ++i) {
            p.midpoint.push_back(parse_point(*arr->get(i), named, where + fmt::format(".midpoint[{}]", i), depth + 1));
            names.push_back(p.midpoint.back().name);
            markers += marker_count(p.midpoint.back());
            if (markers > kMaxEndpointMarkers) bad(source, fmt::format("{}: an endpoint of more than {} markers", where, kMaxEndpointMarkers));
        }
        p.name = "midpoint(" + fmt::format("{}", fmt::join(names, ", ")) + ")";
        return p;
    }
    bad(source, where + ": an endpoint is a label, a list of alternative labels or {midpoint = [...]}");
}

const PointSpec* NamedPoints::get(const std::string& name, int depth) {
    for (const auto& [k, p] : done)
        if (k == name) return &p;
    const toml::node* node = raw ? raw->get(name) : nullptr;
    if (!node || std::find(parsing.begin(), parsing.end(), name) != parsing.end()) return nullptr;
    parsing.push_back(name);
    PointSpec p = parse_point(*node, *this, "points." + name, depth + 1);
    parsing.pop_back();
    p.name = name;
    done.emplace_back(name, std::move(p));
    return &done.back().second;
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


// One line of text of at most kMaxAngleName bytes without control characters: it heads table rows,
// plot titles and file names.
void check_label(const std::string& text, const std::string& what, const std::string& source) {
    if (!is_clean_utf8(text) || text.find_first_of("\t\n") != std::string::npos || text.size() > kMaxAngleName)
        bad(source, fmt::format("{} '{}' must be one line of text of at most {} bytes, without control characters", what,
                                one_line(text.substr(0, kMaxAngleName)), kMaxAngleName));
}

// clinical = {offset_deg, sign, name}: each of its type when given (a text as offset_deg used to
// give 180 without a word), the offset finite, the sign 1 or -1.
void read_clinical(const toml::table& c, AngleSpec& a, const std::string& source) {
    auto number = [&](const char* key, double fallback) {
        const toml::node* n = c.get(key);
        if (!n) return fallback;
        const std::optional<double> v = n->value<double>();
        if (!v || !std::isfinite(*v)) bad(source, fmt::format("angle '{}': clinical.{} must be a finite number", a.name, key));
        return *v;
    };
    a.clinical_offset_deg = number("offset_deg", 180.0);
    a.clinical_sign = number("sign", -1.0);
    if (a.clinical_sign != 1.0 && a.clinical_sign != -1.0) bad(source, fmt::format("angle '{}': clinical.sign must be 1 or -1", a.name));
    if (const toml::node* n = c.get("name")) {
        if (!n->is_string()) bad(source, fmt::format("angle '{}': clinical.name must be a text", a.name));
        a.clinical_name = n->value<std::string>().value_or(std::string{});
        check_label(a.clinical_name, fmt::format("angle '{}': clinical.name", a.name), source);
    }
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

    NamedPoints named;
    named.source = source;
    if (const auto* pts = doc["points"].as_table()) {
        if (pts->size() > kMaxPoints) bad(source, fmt::format("more than {} [points]", kMaxPoints));
        named.raw = pts;
        named.done.reserve(pts->size());  // get() hands out pointers into it
        for (const auto& [k, v] : *pts) named.get(std::string(k.str()), 0);
    }
    const auto* angles = doc["angle"].as_array();
    if (!angles || angles->empty()) bad(source, "no [[angle]] entries");
    if (angles->size() > kMaxAngles) bad(source, fmt::format("more than {} [[angle]] entries", kMaxAngles));
    for (std::size_t i = 0; i < angles->size(); ++i) {
        const auto* t = angles->get(i)->as_table();
        const std::string where = fmt::format("angle[{}]", i);
        if (!t) bad(source, where + " is not a table");
        AngleSpec a;
        a.name = (*t)["name"].value_or(std::string{});
        if (a.name.empty()) bad(source, where + ": missing name");
        check_label(a.name, where + ": the name", source);
        if (ms.find(a.name)) bad(source, "angle '" + a.name + "' defined twice");
        for (const char* key : {"v1", "v2"}) {
            const auto* v = (*t)[key].as_array();
            if (!v || v->size() != 2) bad(source, fmt::format("angle '{}': {} must be [from, to]", a.name, key));
            VectorSpec vs{parse_point(*v->get(0), named, fmt::format("angle '{}'.{}[0]", a.name, key)),
                          parse_point(*v->get(1), named, fmt::format("angle '{}'.{}[1]", a.name, key))};
            (std::string_view(key) == "v1" ? a.v1 : a.v2) = std::move(vs);
        }
        if (const auto* c = (*t)["clinical"].as_table()) read_clinical(*c, a, source);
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
    // A marker set is some kB (the presets 2-4 kB): a larger file is refused before toml++ holds it
    // (10^5 angles took 25 s and 785 MB), a FIFO before it waits for a writer.
    return parse_markerset(read_small_file(name_or_path, 1u << 20, "marker-set file"), name_or_path);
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
