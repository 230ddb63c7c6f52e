// The documents of `gaitcmp model` (JSON and CSV), shared by the CLI and the Python module.
#include <fmt/format.h>

#include <cmath>

#include "gaitcmp/export.hpp"

namespace gaitcmp {

namespace {

using ojson = nlohmann::ordered_json;

// 1e-6 of a degree or a millimetre: far below any model's accuracy, and short to print.
double rounded(double v) { return std::round(v * 1e6) / 1e6; }

ojson outputs_json(const PigResult& r) {
    ojson outs = ojson::object();
    for (const auto& o : r.outputs) {
        ojson arr = ojson::array();
        for (std::size_t f = 0; f < r.frames; ++f) {
            if (!o.valid[f]) {
                arr.push_back(nullptr);
                continue;
            }
            arr.push_back({rounded(o.values[f][0]), rounded(o.values[f][1]), rounded(o.values[f][2])});
        }
        outs[sanitize_utf8(o.name)] = std::move(arr);
    }
    return outs;
}

ojson static_json(const PigStatic& st, const std::string& file) {
    ojson s;
    s["file"] = sanitize_utf8(file);
    s["flat_foot"] = st.flat_foot;
    s["frames_used"] = st.frames_used;
    s["LStaticPlantFlex"] = st.LStaticPlantFlex;
    s["LStaticRotOff"] = st.LStaticRotOff;
    s["RStaticPlantFlex"] = st.RStaticPlantFlex;
    s["RStaticRotOff"] = st.RStaticRotOff;
    s["InterAsisDistance"] = st.InterAsisDistance ? ojson(*st.InterAsisDistance) : ojson(nullptr);
    return s;
}

}  // namespace

ojson model_json(const PigRun& run, bool with_outputs) {
    const PigResult& r = run.result;
    ojson j;
    j["model"] = "pig";
    j["point_rate"] = r.point_rate_hz;
    j["first_frame"] = r.first_frame;
    j["frames"] = r.frames;
    auto axis = [](int a, int sign) { return fmt::format("{}{}", sign < 0 ? '-' : '+', "XYZ"[a]); };
    j["lab"] = {{"vertical", axis(r.vertical_axis, r.vertical_sign)}, {"progression", axis(r.progression_axis, r.progression_sign)}};
    j["outputs"] = with_outputs ? outputs_json(r) : ojson::object();
    ojson subject = ojson::object();
    for (const auto& m : r.subject.all()) subject[sanitize_utf8(m.name)] = {{"value", m.value}, {"source", sanitize_utf8(m.source)}};
    j["subject"] = std::move(subject);
    j["static"] = run.calibration ? static_json(*run.calibration, run.static_source) : ojson(nullptr);
    j["max_gap"] = r.max_gap_frames;
    ojson fills = ojson::array();
    for (const auto& g : r.gap_fill)
        fills.push_back({{"marker", sanitize_utf8(g.label)}, {"frames_filled", g.frames_filled}, {"gaps_filled", g.gaps_filled},
                         {"gaps_left", g.gaps_left}});
    j["gap_fill"] = std::move(fills);
    ojson w = ojson::array();
    for (const auto& s : run.warnings) w.push_back(sanitize_utf8(s));
    j["warnings"] = std::move(w);
    return j;
}

std::string model_csv(const PigResult& r) {
    std::string s = "frame,time_s";
    for (const auto& o : r.outputs)
        for (const char* c : {"_X", "_Y", "_Z"}) s += "," + csv_text(o.name + c);
    s += "\n";
    for (std::size_t f = 0; f < r.frames; ++f) {
        s += fmt::format("{},{}", r.first_frame + static_cast<int>(f), csv_number(r.point_rate_hz > 0 ? static_cast<double>(f) / r.point_rate_hz : 0.0));
        for (const auto& o : r.outputs)
            for (int k = 0; k < 3; ++k) s += "," + (o.valid[f] ? csv_number(rounded(o.values[f][k])) : std::string());
        s += "\n";
    }
    return s;
}

}  // namespace gaitcmp
