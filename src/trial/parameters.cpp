#include "gaitcmp/parameters.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <utility>

namespace gaitcmp {

bool iequals(std::string_view a, std::string_view b) noexcept {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
               return std::toupper(static_cast<unsigned char>(x)) == std::toupper(static_cast<unsigned char>(y));
           });
}

std::string_view to_string(ParameterType t) noexcept {
    switch (t) {
        case ParameterType::Char: return "char";
        case ParameterType::Byte: return "byte";
        case ParameterType::Int16: return "int16";
        case ParameterType::Float: return "float";
    }
    return "unknown";
}

namespace {
std::string rstrip(std::string_view s) {
    std::size_t n = s.size();
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\0')) --n;
    return std::string(s.substr(0, n));
}
}  // namespace

std::size_t Parameter::element_count() const {
    // Saturating: a damaged file may declare dimensions whose product overflows.
    // A zero dimension makes the product zero whatever comes before it (fuzzer finding).
    if (std::any_of(dims.begin(), dims.end(), [](int d) { return d <= 0; })) return 0;
    std::size_t n = 1;
    for (int d : dims) {
        const auto k = static_cast<std::size_t>(d);
        if (n > std::numeric_limits<std::size_t>::max() / k) return std::numeric_limits<std::size_t>::max();
        n *= k;
    }
    return n;
}

std::optional<double> Parameter::number(std::size_t i) const {
    switch (type) {
        case ParameterType::Float:
            if (i < floats.size()) return floats[i];
            return std::nullopt;
        case ParameterType::Byte:
        case ParameterType::Int16:
            if (i < ints.size()) return ints[i];
            return std::nullopt;
        case ParameterType::Char:
            return std::nullopt;
    }
    return std::nullopt;
}

std::optional<int> Parameter::integer(std::size_t i) const {
    auto v = number(i);
    if (!v || !std::isfinite(*v) || std::fabs(*v) > 2.0e9) return std::nullopt;
    return static_cast<int>(std::lround(*v));
}

std::optional<std::uint32_t> Parameter::unsigned16(std::size_t i) const {
    if (type == ParameterType::Int16 && i < ints.size()) return static_cast<std::uint32_t>(ints[i]) & 0xFFFFu;
    auto v = integer(i);
    if (!v || *v < 0) return std::nullopt;
    return static_cast<std::uint32_t>(*v);
}

std::vector<double> Parameter::numbers() const {
    std::vector<double> out;
    if (type == ParameterType::Float) {
        out.assign(floats.begin(), floats.end());
    } else if (type != ParameterType::Char) {
        out.assign(ints.begin(), ints.end());
    }
    return out;
}

std::vector<std::string> Parameter::strings() const {
    std::vector<std::string> out;
    if (type != ParameterType::Char) return out;
    if (dims.empty()) {
        out.push_back(rstrip(chars));
        return out;
    }
    const std::size_t width = static_cast<std::size_t>(dims[0]);
    if (width == 0) return out;
    // Never trust the declared count beyond the bytes actually held.
    const std::size_t count = std::min(element_count() / width, (chars.size() + width - 1) / width);
    out.reserve(count);
    for (std::size_t k = 0; k < count && k * width < chars.size(); ++k)
        out.push_back(rstrip(std::string_view(chars).substr(k * width, width)));
    return out;
}

std::string Parameter::string() const { return type == ParameterType::Char ? rstrip(chars) : std::string(); }

Parameter Parameter::make_strings(std::string name, const std::vector<std::string>& values, std::string description) {
    Parameter p;
    p.name = std::move(name);
    p.description = std::move(description);
    p.type = ParameterType::Char;
    std::size_t width = 1;
    for (const auto& v : values) width = std::max(width, v.size());
    width = std::min<std::size_t>(width, 255);
    p.dims = {static_cast<int>(width), static_cast<int>(values.size())};
    p.chars.reserve(width * values.size());
    for (const auto& v : values) {
        std::string cell = v.substr(0, width);
        cell.resize(width, ' ');
        p.chars += cell;
    }
    return p;
}

Parameter Parameter::make_ints(std::string name, std::vector<std::int32_t> values, std::string description) {
    Parameter p;
    p.name = std::move(name);
    p.description = std::move(description);
    p.type = ParameterType::Int16;
    if (values.size() != 1) p.dims = {static_cast<int>(values.size())};
    p.ints = std::move(values);
    return p;
}

Parameter Parameter::make_floats(std::string name, std::vector<float> values, std::string description) {
    Parameter p;
    p.name = std::move(name);
    p.description = std::move(description);
    p.type = ParameterType::Float;
    if (values.size() != 1) p.dims = {static_cast<int>(values.size())};
    p.floats = std::move(values);
    return p;
}

const Parameter* ParameterGroup::find(std::string_view n) const {
    for (const auto& p : parameters)
        if (iequals(p.name, n)) return &p;
    return nullptr;
}
Parameter* ParameterGroup::find(std::string_view n) {
    return const_cast<Parameter*>(std::as_const(*this).find(n));
}

const ParameterGroup* ParameterTree::group(std::string_view n) const {
    for (const auto& g : groups)
        if (iequals(g.name, n)) return &g;
    return nullptr;
}
ParameterGroup* ParameterTree::group(std::string_view n) {
    return const_cast<ParameterGroup*>(std::as_const(*this).group(n));
}

const Parameter* ParameterTree::find(std::string_view g, std::string_view n) const {
    const ParameterGroup* grp = group(g);
    return grp ? grp->find(n) : nullptr;
}

const Parameter* ParameterTree::find(std::string_view qualified) const {
    const auto colon = qualified.find(':');
    if (colon == std::string_view::npos) return nullptr;
    return find(qualified.substr(0, colon), qualified.substr(colon + 1));
}

Parameter& ParameterTree::set(std::string_view g, Parameter parameter) {
    ParameterGroup* grp = group(g);
    if (!grp) {
        int id = 1;
        for (const auto& existing : groups) id = std::max(id, existing.id + 1);
        groups.push_back(ParameterGroup{std::string(g), {}, id, false, {}});
        grp = &groups.back();
    }
    if (Parameter* existing = grp->find(parameter.name)) {
        if (parameter.description.empty()) parameter.description = existing->description;
        *existing = std::move(parameter);
        return *existing;
    }
    grp->parameters.push_back(std::move(parameter));
    return grp->parameters.back();
}

void ParameterTree::erase(std::string_view g, std::string_view n) {
    if (ParameterGroup* grp = group(g))
        std::erase_if(grp->parameters, [&](const Parameter& p) { return iequals(p.name, n); });
}

std::optional<double> ParameterTree::number(std::string_view g, std::string_view n, std::size_t i) const {
    const Parameter* p = find(g, n);
    return p ? p->number(i) : std::nullopt;
}

std::vector<std::string> ParameterTree::strings(std::string_view g, std::string_view n) const {
    const Parameter* p = find(g, n);
    return p ? p->strings() : std::vector<std::string>{};
}

std::vector<std::string> ParameterTree::strings_continued(std::string_view g, std::string_view n) const {
    std::vector<std::string> out = strings(g, n);
    for (int k = 2;; ++k) {
        const Parameter* p = find(g, std::string(n) + std::to_string(k));
        if (!p) break;
        auto more = p->strings();
        out.insert(out.end(), more.begin(), more.end());
    }
    return out;
}

std::vector<double> ParameterTree::numbers_continued(std::string_view g, std::string_view n) const {
    std::vector<double> out;
    if (const Parameter* p = find(g, n)) out = p->numbers();
    for (int k = 2;; ++k) {
        const Parameter* p = find(g, std::string(n) + std::to_string(k));
        if (!p) break;
        auto more = p->numbers();
        out.insert(out.end(), more.begin(), more.end());
    }
    return out;
}

}  // namespace gaitcmp
