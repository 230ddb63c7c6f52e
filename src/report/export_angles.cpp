// The outputs of `gaitcmp angles`: CSV and JSON of a JointAngles.
#include <fmt/format.h>

#include <cmath>

#include "gaitcmp/export.hpp"

namespace gaitcmp {

std::string angles_to_csv(const JointAngles& a) {
    std::string s = "frame,time_s";
    for (const auto& nme : a.names) s += "," + csv_text(nme);
    s += "\n";
    for (std::size_t f = 0; f < a.frame_count; ++f) {
        s += fmt::format("{},{}", a.first_frame + static_cast<long long>(f), csv_number(a.time_s(f)));
        for (const auto& v : a.values_deg) {
            s += ',';
            s += csv_number(v[f]);
        }
        s += '\n';
    }
    return s;
}

std::string angles_to_json(const JointAngles& a, const std::vector<std::string>& reading_warnings) {
    std::string s = "{\n";
    s += fmt::format(" \"point_rate\": {},\n \"first_frame\": {},\n \"frames\": {},\n", a.rate_hz, a.first_frame, a.frame_count);
    s += fmt::format(" \"markerset\": {},\n \"convention\": {},\n", json_string(a.markerset), json_string(to_string(a.convention)));
    s += " \"angles\": {";
    for (std::size_t i = 0; i < a.names.size(); ++i) {
        s += i ? ",\n  " : "\n  ";
        s += json_string(a.names[i]) + ": [";
        for (std::size_t f = 0; f < a.frame_count; ++f) {
            if (f) s += ',';
            const double v = a.values_deg[i][f];
            s += std::isfinite(v) ? csv_number(v) : std::string("null");  // 9 significant digits, as the CSV
        }
        s += "]";
    }
    s += "\n },\n \"clinical_names\": [";
    for (std::size_t i = 0; i < a.clinical_names.size(); ++i) s += (i ? ", " : "") + json_string(a.clinical_names[i]);
    s += "],\n \"gap_fill\": [";
    for (std::size_t i = 0; i < a.gap_fill.size(); ++i) {
        const auto& g = a.gap_fill[i];
        s += fmt::format("{}{{\"marker\": {}, \"frames_filled\": {}, \"gaps_filled\": {}, \"gaps_left\": {}}}", i ? ", " : "",
                         json_string(g.label), g.frames_filled, g.gaps_filled, g.gaps_left);
    }
    s += "],\n \"notes\": [";
    for (std::size_t i = 0; i < a.notes.size(); ++i) s += (i ? ", " : "") + json_string(a.notes[i]);
    s += "],\n \"warnings\": [";
    std::size_t n = 0;
    for (const auto* list : {&reading_warnings, &a.warnings})
        for (const auto& w : *list) s += (n++ ? ", " : "") + json_string(w);
    s += "]\n}\n";
    return s;
}

}  // namespace gaitcmp
