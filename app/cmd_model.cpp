// `gaitcmp model`: Plug-in Gait kinematics of a dynamic trial (docs/model.md).
#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "gaitcmp/c3d.hpp"
#include "gaitcmp/model.hpp"
#include "gaitcmp/text.hpp"

namespace gaitcmp::cli {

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
        outs[o.name] = std::move(arr);
    }
    return outs;
}

std::string model_json(const PigResult& r, const std::optional<PigStatic>& st, const std::string& static_path,
                       const std::vector<std::string>& warnings) {
    ojson j;
    j["model"] = "pig";
    j["point_rate"] = r.point_rate_hz;
    j["first_frame"] = r.first_frame;
    j["frames"] = r.frames;
    j["outputs"] = outputs_json(r);
    ojson subject = ojson::object();
    for (const auto& m : r.subject.all()) subject[sanitize_utf8(m.name)] = {{"value", m.value}, {"source", sanitize_utf8(m.source)}};
    j["subject"] = std::move(subject);
    if (st) {
        ojson s;
        s["file"] = sanitize_utf8(static_path);
        s["flat_foot"] = st->flat_foot;
        s["frames_used"] = st->frames_used;
        s["LStaticPlantFlex"] = st->LStaticPlantFlex;
        s["LStaticRotOff"] = st->LStaticRotOff;
        s["RStaticPlantFlex"] = st->RStaticPlantFlex;
        s["RStaticRotOff"] = st->RStaticRotOff;
        s["InterAsisDistance"] = st->InterAsisDistance ? ojson(*st->InterAsisDistance) : ojson(nullptr);
        j["static"] = std::move(s);
    } else {
        j["static"] = nullptr;
    }
    ojson w = ojson::array();
    for (const auto& s : warnings) w.push_back(sanitize_utf8(s));
    j["warnings"] = std::move(w);
    return j.dump() + "\n";
}

std::string model_csv(const PigResult& r) {
    std::string s = "frame,time_s";
    for (const auto& o : r.outputs)
        for (const char* c : {"_X", "_Y", "_Z"}) s += "," + o.name + c;
    s += "\n";
    for (std::size_t f = 0; f < r.frames; ++f) {
        s += fmt::format("{},{}", r.first_frame + static_cast<int>(f), csv_number(r.point_rate_hz > 0 ? static_cast<double>(f) / r.point_rate_hz : 0.0));
        for (const auto& o : r.outputs)
            for (int k = 0; k < 3; ++k) s += "," + (o.valid[f] ? csv_number(rounded(o.values[f][k])) : std::string());
        s += "\n";
    }
    return s;
}

std::string check_setting(const std::string& s) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) return fmt::format("'{}' is not NAME=VALUE", s);
    try {
        std::size_t used = 0;
        const double v = std::stod(s.substr(eq + 1), &used);
        if (used != s.size() - eq - 1 || !std::isfinite(v)) throw std::invalid_argument("");
    } catch (const std::exception&) {
        return fmt::format("'{}': the value is not a number", s);
    }
    return {};
}

}  // namespace

void add_model(CLI::App& app) {
    struct Opts {
        std::string file, static_file, subject, format = "json", out, write_c3d;
        std::vector<std::string> settings;
        bool flat_foot = false;
    };
    auto o = std::make_shared<Opts>();
    auto* cmd = app.add_subcommand("model", "Plug-in Gait (Conventional Gait Model) kinematics, as Vicon Nexus computes them");
    cmd->add_option("DYNAMIC", o->file, "Dynamic (walking) C3D trial")->required();
    cmd->add_option("--static", o->static_file, "Static calibration trial: computes the foot offsets (and inter-ASIS distance)");
    cmd->add_option("--subject", o->subject, "Vicon subject file (.vsk): overrides the trial's PROCESSING values");
    cmd->add_option("--set", o->settings, "NAME=VALUE subject measurement, e.g. MarkerDiameter=16 (repeatable; overrides all)")
        ->check(CLI::Validator(check_setting, "NAME=VALUE"));
    cmd->add_flag("--flat-foot", o->flat_foot, "Static calibration with the flat-foot option");
    cmd->add_option("--format", o->format, "json or csv")->check(CLI::IsMember({"json", "csv"}))->capture_default_str();
    cmd->add_option("-o,--output", o->out, "Output file (default: stdout)");
    cmd->add_option("--write-c3d", o->write_c3d, "Write the trial with the model outputs as points");
    cmd->callback([o] {
        const Trial t = load(o->file);
        SubjectMeasurements subject = measurements_from_processing(t);
        if (!o->subject.empty()) merge_vsk(subject, o->subject);
        for (const auto& s : o->settings) apply_setting(subject, s);
        std::optional<PigStatic> st;
        std::vector<std::string> warnings = t.warnings;
        if (!o->static_file.empty()) {
            const Trial s = load(o->static_file);
            for (const auto& w : s.warnings) warnings.push_back(o->static_file + ": " + w);
            st = pig_static(s, subject, PigOptions{o->flat_foot});
            apply_static(subject, *st, o->static_file);
            for (const auto& s2 : o->settings) apply_setting(subject, s2);  // --set still wins
            for (const auto& w : st->warnings) {
                warnings.push_back(o->static_file + ": " + w);
                fmt::print(stderr, "gaitcmp: warning: {}: {}\n", sanitize_utf8(o->static_file), sanitize_utf8(w));
            }
        }
        const PigResult r = pig_dynamic(t, subject);
        for (const auto& w : r.warnings) warnings.push_back(w);
        for (const auto& w : r.warnings) fmt::print(stderr, "gaitcmp: warning: {}: {}\n", sanitize_utf8(t.source), sanitize_utf8(w));
        if (!o->write_c3d.empty()) write_c3d(trial_with_model_outputs(t, r), o->write_c3d);
        emit(o->out, o->format == "json" ? model_json(r, st, o->static_file, warnings) : model_csv(r));
    });
}

}  // namespace gaitcmp::cli
