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
    // The curves are interpolated between frames by Akima's cubic (makima), which needs 4 samples:
    // a shorter step had no value between its frames (its metrics from 2 samples: r = +-1).
    if (static_cast<long long>(end) - start + 1 < 4)
        throw Error(what, fmt::format("range {} has {} frames: a step to compare needs at least 4", text,
                                      static_cast<long long>(end) - start + 1));
    return {start, end};
}

}  // namespace gaitcmp
