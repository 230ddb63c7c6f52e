// Parsing --range-a / --range-b.
#include <fmt/format.h>

#include <charconv>

#include "gaitcmp/compare.hpp"
#include "gaitcmp/error.hpp"

namespace gaitcmp {

namespace {
int parse_int(std::string_view s, const std::string& what, std::string_view whole) {
    int v = 0;
    const auto* end = s.data() + s.size();
    const auto [p, ec] = std::from_chars(s.data(), end, v);
    if (s.empty() || ec != std::errc{} || p != end)
        throw Error(what, fmt::format("'{}' is not a frame range START:END of C3D frame numbers", whole));
    return v;
}
}  // namespace

std::pair<int, int> parse_frame_range(std::string_view text, const std::string& what) {
    const auto colon = text.find(':');
    if (colon == std::string_view::npos)
        throw Error(what, fmt::format("'{}' is not a frame range START:END of C3D frame numbers", text));
    const int start = parse_int(text.substr(0, colon), what, text);
    const int end = parse_int(text.substr(colon + 1), what, text);
    if (end <= start) throw Error(what, fmt::format("range {}: END must be after START", text));
    return {start, end};
}

}  // namespace gaitcmp
