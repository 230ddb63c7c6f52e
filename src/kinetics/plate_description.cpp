// Reading and checking the FORCE_PLATFORM group against the trial (C3D user guide, "The
// FORCE_PLATFORM group": USED, TYPE, CHANNEL, CORNERS, ORIGIN, CAL_MATRIX, ZERO). Nothing here
// throws: a plate whose description does not fit is skipped with a warning naming the problem.
#include "plate_description.hpp"

#include <Eigen/Geometry>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace gaitcmp::kinetics {

namespace {

constexpr int kMaxPlates = 64;  // far above any lab; bounds the work a damaged USED can ask for

std::vector<double> values(const Trial& trial, const char* name) {
    const Parameter* p = trial.parameters.find("FORCE_PLATFORM", name);
    return p ? p->numbers() : std::vector<double>{};
}

// dims[0] of a 2-D parameter (the per-plate stride), or `fallback` when it is not 2-D.
std::size_t stride(const Trial& trial, const char* name, std::size_t fallback) {
    const Parameter* p = trial.parameters.find("FORCE_PLATFORM", name);
    if (p && p->dims.size() >= 2 && p->dims[0] > 0) return static_cast<std::size_t>(p->dims[0]);
    return fallback;
}

bool all_finite(const std::vector<double>& v, std::size_t first, std::size_t n) {
    for (std::size_t i = first; i < first + n; ++i)
        if (!std::isfinite(v[i])) return false;
    return true;
}

// The plate count: USED, bounded by TYPE's size (as BTK's ForcePlatformsExtractor does).
int plate_count(const Trial& trial, const std::vector<double>& types, std::vector<std::string>& warnings) {
    const auto used = trial.parameters.number("FORCE_PLATFORM", "USED");
    if (!used || !std::isfinite(*used) || *used < 1) return 0;
    int n = static_cast<int>(std::min(*used, static_cast<double>(kMaxPlates)));
    if (*used > kMaxPlates) warnings.push_back(fmt::format("FORCE_PLATFORM:USED is {}; only {} plates are read", *used, kMaxPlates));
    if (types.size() < static_cast<std::size_t>(n)) {
        warnings.push_back(fmt::format("FORCE_PLATFORM:USED is {} but TYPE lists {} plates; {} are read", n, types.size(),
                                       types.size()));
        n = static_cast<int>(types.size());
    }
    return n;
}

std::optional<std::string> read_channels(const Trial& trial, int plate, int count, PlateDescription& d) {
    const std::vector<double> ch = values(trial, "CHANNEL");
    if (ch.empty()) return "FORCE_PLATFORM:CHANNEL is missing";
    const std::size_t step = stride(trial, "CHANNEL", static_cast<std::size_t>(count));
    if (step < static_cast<std::size_t>(count))
        return fmt::format("FORCE_PLATFORM:CHANNEL has {} entries per plate, type {} needs {}", step, d.type, count);
    const std::size_t first = static_cast<std::size_t>(plate) * step;
    if (ch.size() < first + static_cast<std::size_t>(count)) return "FORCE_PLATFORM:CHANNEL has no entries for it";
    for (int k = 0; k < count; ++k) {
        const double c = ch[first + static_cast<std::size_t>(k)];
        if (!(c >= 1 && c <= static_cast<double>(trial.analog_count())))
            return fmt::format("FORCE_PLATFORM:CHANNEL names analog channel {} but the trial has {}", c, trial.analog_count());
        d.channels.push_back(static_cast<std::size_t>(c) - 1);
    }
    return std::nullopt;
}

std::optional<std::string> read_corners(const Trial& trial, int plate, PlateDescription& d) {
    const std::vector<double> c = values(trial, "CORNERS");
    const std::size_t first = static_cast<std::size_t>(plate) * 12;
    if (c.size() < first + 12) return "FORCE_PLATFORM:CORNERS has no entries for it";
    if (!all_finite(c, first, 12)) return "FORCE_PLATFORM:CORNERS is not finite";
    for (std::size_t k = 0; k < 4; ++k) d.corners[k] = Eigen::Vector3d(c[first + 3 * k], c[first + 3 * k + 1], c[first + 3 * k + 2]);
    // The plate's x and y axes run from corner 2 to 1 and from corner 4 to 1 (C3D guide, CORNERS).
    const Eigen::Vector3d x = d.corners[0] - d.corners[1], y = d.corners[0] - d.corners[3];
    if (x.norm() <= 0 || y.norm() <= 0 || x.normalized().cross(y.normalized()).norm() < 0.5)
        return "FORCE_PLATFORM:CORNERS do not form a plate (edges of zero length or parallel)";
    // A plate's working surface is a rectangle: corner 3 lies where corners 1, 2 and 4 put it (its
    // edges 3-4 and 3-2 equal 2-1 and 4-1). Measured corners are within millimetres of that; one
    // more than 10 % of the shorter edge away is no plate (the centre, the mean of the four, would be
    // wrong).
    const Eigen::Vector3d expected = d.corners[1] + d.corners[3] - d.corners[0];
    const double off = (d.corners[2] - expected).norm();
    if (!(off <= 0.1 * std::min(x.norm(), y.norm())))
        return fmt::format("FORCE_PLATFORM:CORNERS do not form a rectangle (corner 3 is {:.0f} mm from where corners 1, 2 and 4 put "
                           "it)",
                           off * trial.mm_per_point_unit());
    return std::nullopt;
}

void read_origin(const Trial& trial, int plate, PlateDescription& d, std::vector<std::string>& warnings) {
    const std::vector<double> o = values(trial, "ORIGIN");
    const std::size_t first = static_cast<std::size_t>(plate) * 3;
    if (o.size() >= first + 3 && all_finite(o, first, 3)) {
        d.origin = Eigen::Vector3d(o[first], o[first + 1], o[first + 2]);
        // A Kistler plate's sensors sit off its centre (ORIGIN a, b; C3D guide, type 3): with both
        // zero its moments vanish and its COP stays at the centre, whatever the load (sample15).
        if (d.type == 3 && d.origin.x() == 0.0 && d.origin.y() == 0.0)
            warnings.push_back(fmt::format("force plate {}: type 3 with FORCE_PLATFORM:ORIGIN a = b = 0 (the sensor offsets): its "
                                           "moments are zero and its centre of pressure stays at the plate's centre",
                                           d.number));
    } else {
        warnings.push_back(fmt::format("force plate {}: FORCE_PLATFORM:ORIGIN is missing or not finite; (0, 0, 0) is used", d.number));
    }
}

// CAL_MATRIX(rows, cols, plate), stored column by column (C3D guide, CAL_MATRIX).
void read_cal_matrix(const Trial& trial, int plate, PlateDescription& d) {
    const Parameter* p = trial.parameters.find("FORCE_PLATFORM", "CAL_MATRIX");
    const auto n = static_cast<int>(d.channels.size());
    if (!p || p->dims.size() < 2 || p->dims[0] != n || p->dims[1] != n) return;
    const std::vector<double> v = p->numbers();
    const std::size_t size = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
    const std::size_t first = static_cast<std::size_t>(plate) * size;
    if (v.size() < first + size || !all_finite(v, first, size)) return;
    Eigen::MatrixXd m(n, n);
    for (int col = 0; col < n; ++col)
        for (int row = 0; row < n; ++row) m(row, col) = v[first + static_cast<std::size_t>(col * n + row)];
    d.cal_matrix = m;
}

}  // namespace

int channel_count(int type) {
    switch (type) {
        case 1:
        case 2:
        case 4: return 6;
        case 3: return 8;
        default: return 0;
    }
}

std::vector<PlateDescription> read_plate_descriptions(const Trial& trial, std::vector<std::string>& warnings) {
    std::vector<PlateDescription> out;
    if (!trial.parameters.group("FORCE_PLATFORM")) return out;
    const std::vector<double> types = values(trial, "TYPE");
    const int n = plate_count(trial, types, warnings);
    for (int p = 0; p < n; ++p) {
        PlateDescription d;
        d.number = p + 1;
        const double type = types[static_cast<std::size_t>(p)];
        d.type = std::isfinite(type) ? static_cast<int>(type) : 0;
        const int count = channel_count(d.type);
        std::optional<std::string> problem;
        if (count == 0) problem = fmt::format("type {} is not supported (types 1 to 4 are)", type);
        if (!problem) problem = read_channels(trial, p, count, d);
        if (!problem) problem = read_corners(trial, p, d);
        if (problem) {
            warnings.push_back(fmt::format("force plate {} skipped: {}", d.number, *problem));
            continue;
        }
        read_origin(trial, p, d, warnings);
        read_cal_matrix(trial, p, d);
        out.push_back(std::move(d));
    }
    return out;
}

std::optional<ZeroRange> zero_range(const Trial& trial, std::vector<std::string>& warnings) {
    const std::vector<double> z = values(trial, "ZERO");
    if (z.size() < 2 || !std::isfinite(z[0]) || !std::isfinite(z[1])) return std::nullopt;
    // 0 0 means no baseline; Vicon Nexus writes 1 0 for the same (its channels are already zeroed).
    // A first frame of 0 is no frame (FunctionalStatic stores 0 10 while its subject stands on the
    // plate from the first frame): no baseline either.
    if (z[1] < z[0] || z[0] < 1) return std::nullopt;
    const double first = z[0];
    if (first > static_cast<double>(trial.frame_count)) {
        warnings.push_back(fmt::format("FORCE_PLATFORM:ZERO ({} to {}) is beyond the trial's {} frames; no baseline is subtracted",
                                       z[0], z[1], trial.frame_count));
        return std::nullopt;
    }
    const double last = std::min(z[1], static_cast<double>(trial.frame_count));
    const std::size_t spf = trial.analog_samples_per_frame;
    return ZeroRange{(static_cast<std::size_t>(first) - 1) * spf, static_cast<std::size_t>(last) * spf};
}

}  // namespace gaitcmp::kinetics
