#pragma once
// The two sides of the body and every way their names are written: C3D event contexts ("Left"),
// prose and JSON keys ("left"), and the Plug-in Gait label prefixes ("L", as in LKnee or LHipAngles).
#include <array>
#include <cctype>
#include <cstdint>
#include <optional>
#include <string_view>

namespace gaitcmp {

enum class Side : std::uint8_t { Left, Right };
inline constexpr std::array<Side, 2> kSides{Side::Left, Side::Right};

// "Left" or "Right": the C3D event context and titles.
constexpr std::string_view to_string(Side s) noexcept { return s == Side::Left ? "Left" : "Right"; }
// "left" or "right": prose and JSON keys.
constexpr std::string_view side_word(Side s) noexcept { return s == Side::Left ? "left" : "right"; }
// 'L' or 'R': the label prefix of Plug-in Gait markers and outputs.
constexpr char side_letter(Side s) noexcept { return s == Side::Left ? 'L' : 'R'; }

// The side a name starts with: "Left..." or "Right...", or L/R followed by an upper-case letter or
// '_' (LKnee, R_Hip). "Lumbar" and "Trunk" have none.
inline std::optional<Side> name_side(std::string_view name) noexcept {
    auto starts = [&](std::string_view p) { return name.size() > p.size() && name.substr(0, p.size()) == p; };
    if (starts("Left")) return Side::Left;
    if (starts("Right")) return Side::Right;
    if (name.size() < 2 || (std::isupper(static_cast<unsigned char>(name[1])) == 0 && name[1] != '_')) return std::nullopt;
    if (name[0] == 'L' || name[0] == 'l') return Side::Left;
    if (name[0] == 'R' || name[0] == 'r') return Side::Right;
    return std::nullopt;
}

// The name without its side prefix: "LKnee" -> "Knee", "Left_Hip" -> "Hip"; a name without a side
// is returned whole.
inline std::string_view strip_side(std::string_view name) noexcept {
    if (!name_side(name)) return name;
    if (name.substr(0, 4) == "Left") name.remove_prefix(4);
    else if (name.substr(0, 5) == "Right") name.remove_prefix(5);
    else name.remove_prefix(1);
    if (!name.empty() && name[0] == '_') name.remove_prefix(1);
    return name;
}

}  // namespace gaitcmp
