#include "gaitcmp/trial.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include "gaitcmp/error.hpp"

namespace gaitcmp {

// POINT:UNITS is free text: "mm" is what gait systems write; metres come from some exporters
// ("m", "meters", or "mete" cut to four characters). Case, blanks and punctuation are ignored.
std::optional<double> mm_per_length_unit(std::string_view unit) noexcept {
    char u[12] = {};  // lower case, letters and digits only; longer texts are no unit we know
    std::size_t n = 0;
    for (char c : unit) {
        if (!std::isalnum(static_cast<unsigned char>(c))) continue;
        if (n == sizeof u) return std::nullopt;
        u[n++] = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    const std::string_view v(u, n);
    if (v == "mm" || v == "millimeter" || v == "millimeters" || v == "millimetre" || v == "millimetres") return 1.0;
    if (v == "m" || v == "mete" || v == "meter" || v == "meters" || v == "metre" || v == "metres") return 1000.0;
    if (v == "cm" || v == "centimeter" || v == "centimeters" || v == "centimetre" || v == "centimetres") return 10.0;
    return std::nullopt;
}

// Unstated or unknown units are taken as millimetres.
double Trial::mm_per_point_unit() const noexcept { return mm_per_length_unit(point_units).value_or(1.0); }

std::string_view to_string(Processor p) noexcept {
    switch (p) {
        case Processor::Intel: return "Intel";
        case Processor::Dec: return "DEC";
        case Processor::Mips: return "MIPS";
    }
    return "unknown";
}

std::string_view to_string(Storage s) noexcept { return s == Storage::Float ? "float" : "integer"; }

int event_frame_number(double time_s, double rate_hz) noexcept {
    const double f = std::round(time_s * rate_hz);
    if (!std::isfinite(f) || std::fabs(f) > 2.0e9) return 1;
    return static_cast<int>(f) + 1;
}

namespace {
// Case-insensitive, ignoring leading/trailing blanks.
bool loose_equal(std::string_view a, std::string_view b) {
    auto trim = [](std::string_view s) {
        while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
        while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
        return s;
    };
    return iequals(trim(a), trim(b));
}

std::optional<std::size_t> find_label(const std::vector<std::string>& labels, std::string_view label) {
    for (std::size_t i = 0; i < labels.size(); ++i)
        if (labels[i] == label) return i;
    for (std::size_t i = 0; i < labels.size(); ++i)
        if (loose_equal(labels[i], label)) return i;
    return std::nullopt;
}

std::string_view without_subject(std::string_view s) {
    if (auto c = s.rfind(':'); c != std::string_view::npos) s.remove_prefix(c + 1);
    return s;
}
}  // namespace

std::optional<std::size_t> Trial::find_marker(std::string_view label) const {
    if (auto i = find_label(point_labels, label)) return i;
    for (std::size_t i = 0; i < point_labels.size(); ++i)
        if (loose_equal(without_subject(point_labels[i]), without_subject(label))) return i;
    return std::nullopt;
}

bool Trial::has_valid_sample(std::size_t m) const {
    const std::size_t n = frame_count;
    if (m >= point_count()) return false;
    return std::any_of(valid.data() + m * n, valid.data() + (m + 1) * n, [](std::uint8_t v) { return v != 0; });
}

namespace {
// What find_marker's loosest pass compares: the label without its subject prefix, trimmed, in upper
// case (iequals's rule).
std::string loose_key(std::string_view label) {
    std::string_view s = without_subject(label);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    std::string key(s);
    for (char& c : key) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return key;
}

// find_marker for every alternative in one pass over the labels, so that a file declaring 65535
// points costs one pass per role, not one per spelling: each label is matched to the alternatives
// with its loose key, and find_marker's order (exact, then case-insensitive, then without the
// subject prefix; the first label of each) picks among those labels.
template <class Labels>
std::vector<std::optional<std::size_t>> find_all(const Trial& t, const Labels& alternatives) {
    std::unordered_map<std::string, std::vector<std::size_t>> by_key;  // key -> alternatives
    for (std::size_t a = 0; a < std::size(alternatives); ++a) by_key[loose_key(alternatives[a])].push_back(a);
    struct Match {
        std::optional<std::size_t> exact, loose, stripped;
    };
    std::vector<Match> m(std::size(alternatives));
    for (std::size_t i = 0; i < t.point_labels.size(); ++i) {
        const auto it = by_key.find(loose_key(t.point_labels[i]));
        if (it == by_key.end()) continue;
        for (std::size_t a : it->second) {
            const std::string_view alt = alternatives[a], label = t.point_labels[i];
            if (!m[a].exact && label == alt) m[a].exact = i;
            if (!m[a].loose && loose_equal(label, alt)) m[a].loose = i;
            if (!m[a].stripped) m[a].stripped = i;
        }
    }
    std::vector<std::optional<std::size_t>> out;
    for (const Match& x : m) out.push_back(x.exact ? x.exact : x.loose ? x.loose : x.stripped);
    return out;
}

template <class Labels>
std::optional<std::size_t> preferred(const Trial& t, const Labels& alternatives) {
    std::optional<std::size_t> first_present;
    for (const auto& i : find_all(t, alternatives)) {
        if (!i) continue;
        if (t.has_valid_sample(*i)) return i;
        if (!first_present) first_present = i;
    }
    return first_present;
}
}  // namespace

std::optional<std::size_t> Trial::find_preferred_marker(std::span<const std::string_view> alternatives) const {
    return preferred(*this, alternatives);
}
std::optional<std::size_t> Trial::find_preferred_marker(std::span<const std::string> alternatives) const {
    return preferred(*this, alternatives);
}

void Trial::set_point(std::size_t m, std::size_t f, float x, float y, float z, float r) {
    if (!(std::isfinite(x) && std::isfinite(y) && std::isfinite(z))) return set_invalid(m, f);
    const std::size_t k = m * frame_count + f;
    float* p = xyz.data() + 3 * k;
    p[0] = x;
    p[1] = y;
    p[2] = z;
    valid[k] = 1;
    residual[k] = r;
    camera_mask[k] = 0;
}

void Trial::set_invalid(std::size_t m, std::size_t f) {
    const std::size_t k = m * frame_count + f;
    float* p = xyz.data() + 3 * k;
    p[0] = p[1] = p[2] = std::numeric_limits<float>::quiet_NaN();
    valid[k] = 0;
    residual[k] = -1.0f;
    camera_mask[k] = 0;
}
std::optional<std::size_t> Trial::find_analog(std::string_view label) const { return find_label(analog_labels, label); }

MarkerView Trial::marker(std::size_t index) const {
    const std::size_t n = frame_count;
    return MarkerView{point_labels.at(index),
                      Eigen::Map<const Eigen::Matrix3Xf>(xyz.data() + index * n * 3, 3, static_cast<Eigen::Index>(n)),
                      std::span<const std::uint8_t>(valid.data() + index * n, n),
                      std::span<const float>(residual.data() + index * n, n),
                      std::span<const std::uint8_t>(camera_mask.data() + index * n, n)};
}

MarkerView Trial::marker(std::string_view label) const {
    auto i = find_marker(label);
    if (!i) throw Error(source, "no marker labelled '" + std::string(label) + "'");
    return marker(*i);
}

std::span<const float> Trial::analog_channel(std::size_t index) const {
    const std::size_t n = analog_sample_count();
    if (index >= analog_count()) throw Error(source, "analog channel index out of range");
    return {analog.data() + index * n, n};
}

void Trial::allocate_points() {
    const std::size_t n = point_labels.size() * frame_count;
    xyz.assign(n * 3, 0.0f);
    valid.assign(n, 0);
    residual.assign(n, -1.0f);
    camera_mask.assign(n, 0);
    point_label_stored.resize(point_labels.size(), 1);
}

std::size_t Trial::add_marker(std::string label, std::string description) {
    point_labels.push_back(std::move(label));
    if (point_descriptions.size() < point_labels.size() - 1) point_descriptions.resize(point_labels.size() - 1);
    point_descriptions.push_back(std::move(description));
    point_label_stored.resize(point_labels.size() - 1, 1);
    point_label_stored.push_back(1);
    const std::size_t n = frame_count;
    xyz.resize(xyz.size() + n * 3, 0.0f);
    valid.resize(valid.size() + n, 0);
    residual.resize(residual.size() + n, -1.0f);
    camera_mask.resize(camera_mask.size() + n, 0);
    return point_labels.size() - 1;
}

}  // namespace gaitcmp
