// JSON and CSV forms of the force plates (docs/forceplates.md, "Output").
#include <fmt/format.h>

#include <cmath>

#include "gaitcmp/forceplates.hpp"
#include "gaitcmp/text.hpp"

namespace gaitcmp {

namespace {

// 1e-4 of a newton or a millimetre is far below any plate's resolution; it keeps the text short.
double rounded(double v) { return std::round(v * 1e4) / 1e4; }

nlohmann::json vector_json(const Eigen::Vector3d& v) {
    if (!v.allFinite()) return nullptr;
    return nlohmann::json::array({rounded(v.x()), rounded(v.y()), rounded(v.z())});
}

nlohmann::json series_json(const Eigen::Matrix3Xd& m) {
    nlohmann::json a = nlohmann::json::array();
    for (Eigen::Index s = 0; s < m.cols(); ++s) a.push_back(vector_json(m.col(s)));
    return a;
}

nlohmann::json plate_json(const ForcePlate& p) {
    nlohmann::json corners = nlohmann::json::array();
    for (const auto& c : p.corners) corners.push_back(vector_json(c));
    nlohmann::json channels = nlohmann::json::array();
    for (std::size_t c : p.channels) channels.push_back(c + 1);
    return {{"number", p.number},
            {"type", p.type},
            {"channels", channels},
            {"corners", corners},
            {"centre", vector_json(p.centre)},
            {"cal_matrix_applied", p.cal_matrix_applied},
            {"baseline_subtracted", p.baseline_subtracted},
            {"reversed", p.reversed},
            {"force", series_json(p.force)},
            {"moment", series_json(p.moment)},
            {"cop", series_json(p.cop)},
            {"free_moment", series_json(p.free_moment)}};
}

}  // namespace

nlohmann::json force_plates_to_json(const ForcePlates& plates) {
    nlohmann::json j;
    j["analog_rate"] = plates.analog_rate_hz;
    j["length_unit"] = sanitize_utf8(plates.length_unit);
    j["plates"] = nlohmann::json::array();
    for (const auto& p : plates.plates) j["plates"].push_back(plate_json(p));
    nlohmann::json warnings = nlohmann::json::array();
    for (const auto& w : plates.warnings) warnings.push_back(sanitize_utf8(w));
    j["warnings"] = warnings;
    return j;
}

std::string force_plates_to_csv(const ForcePlates& plates) {
    std::string out = "sample,time_s";
    static constexpr const char* kColumns[] = {"Fx", "Fy", "Fz", "Mx", "My", "Mz", "COPx", "COPy", "COPz", "Tx", "Ty", "Tz"};
    for (const auto& p : plates.plates)
        for (const char* c : kColumns) out += fmt::format(",FP{}_{}", p.number, c);
    out += '\n';
    const std::size_t n = plates.plates.empty() ? 0 : plates.plates.front().sample_count();
    for (std::size_t s = 0; s < n; ++s) {
        const double t = plates.analog_rate_hz > 0 ? static_cast<double>(s) / plates.analog_rate_hz : 0.0;
        out += fmt::format("{},{}", s, csv_number(t));
        const auto col = static_cast<Eigen::Index>(s);
        for (const auto& p : plates.plates)
            for (const Eigen::Matrix3Xd* m : {&p.force, &p.moment, &p.cop, &p.free_moment})
                for (Eigen::Index a = 0; a < 3; ++a) {
                    const double v = (*m)(a, col);
                    out += ',';
                    if (std::isfinite(v)) out += csv_number(rounded(v));
                }
        out += '\n';
    }
    return out;
}

}  // namespace gaitcmp
