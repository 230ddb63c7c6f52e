// Option blocks shared by several commands (cli_options.hpp).
#include "cli_options.hpp"

#include <fmt/format.h>

#include <optional>
#include <string>
#include <utility>

#include "gaitcmp/compare.hpp"
#include "gaitcmp/error.hpp"
#include "gaitcmp/markerset.hpp"
#include "gaitcmp/model.hpp"

namespace gaitcmp::cli {

namespace {
// The whole of `v` as a number, or none.
std::optional<double> full_number(const std::string& v) {
    try {
        std::size_t used = 0;
        const double x = std::stod(v, &used);
        if (used == v.size()) return x;
    } catch (const std::exception&) {
    }
    return std::nullopt;
}
}  // namespace

CLI::Validator at_least(double min) {
    return CLI::Validator(
        [min](std::string& v) {
            const auto x = full_number(v);
            return x && *x >= min ? std::string() : fmt::format("'{}' is not a number of at least {:g}", v, min);
        },
        fmt::format("NUMBER >= {:g}", min));
}

CLI::Validator alpha_rate() {
    return CLI::Validator(
        [](std::string& v) {
            const auto x = full_number(v);
            return x && *x > 0.0 && *x < 0.5 ? std::string() : fmt::format("'{}' is not an error rate above 0 and below 0.5", v);
        },
        "0 < ALPHA < 0.5");
}

CLI::Validator parsed_by(std::function<void(const std::string&)> parse, std::string description) {
    return CLI::Validator(
        [parse = std::move(parse)](std::string& v) {
            try {
                parse(v);
                return std::string();
            } catch (const Error& e) {
                return e.problem();
            }
        },
        std::move(description));
}

CLI::Validator cycle_choice() {
    return parsed_by([](const std::string& v) { parse_cycle_choice(v); }, "middle|first|last|N|all");
}

CLI::Validator markerset_choice() {
    return parsed_by(
        [](const std::string& v) {
            if (!is_markerset_file(v)) markerset_preset_text(v);
        },
        "PRESET|FILE.toml");
}

CLI::Validator subject_setting() {
    return parsed_by(
        [](const std::string& v) {
            SubjectMeasurements m;
            apply_setting(m, v);
        },
        "NAME=VALUE");
}

void add_marker_processing_options(CLI::App* cmd, int& max_gap_frames, double& lowpass_hz) {
    cmd->add_option("--max-gap", max_gap_frames, "Fill marker gaps of at most this many frames by cubic spline (0: off); "
                                                 "with --model pig the default is 0 (as Vicon's model)")
        ->check(CLI::Range(0, kMaxGapFramesLimit))
        ->capture_default_str();
    cmd->add_option("--lowpass", lowpass_hz, "Zero-lag 4th-order Butterworth low-pass of the markers at HZ (default off)")
        ->check(CLI::Validator(
            [](std::string& v) {
                double hz = 0.0;
                try {
                    hz = std::stod(v);
                } catch (const std::exception&) {
                    return std::string("must be a frequency in Hz");
                }
                return hz > 0 && hz < 1e6 ? std::string() : std::string("must be a frequency above 0 Hz");
            },
            "HZ > 0"));
}

void refuse_angle_options_of_other_models(const CLI::App& cmd, const std::string& model) {
    if (model != "paper")
        refuse_given(cmd, {"--markerset", "--convention", "--lowpass"},
                     "applies to --model paper only (the two-vector angles of a marker set), not to Plug-in Gait's angles (pig, file)");
    if (model == "file")
        refuse_given(cmd, {"--max-gap"}, "fills the markers' gaps before the angles are computed (--model paper or pig), not "
                                         "the model outputs stored in the file (--model file)");
}

int model_max_gap(const CLI::App& cmd, int max_gap_frames) { return cmd.count("--max-gap") ? max_gap_frames : 0; }

void refuse_given(const CLI::App& cmd, std::initializer_list<const char*> names, const std::string& why) {
    for (const char* name : names)
        if (cmd.count(name)) throw CLI::ValidationError(name, why);
}

void refuse_method_without_detector(const CLI::App& cmd, const char* source_option, const std::string& source) {
    if (source == "file" || source == "forceplate")
        refuse_given(cmd, {"--method"}, fmt::format("chooses the kinematic detector: it needs {0} kinematic or auto, not {0} {1}",
                                                    source_option, source));
}

void refuse_flat_foot_without_static(const CLI::App& cmd, bool static_given, const std::string& static_options) {
    if (!static_given) refuse_given(cmd, {"--flat-foot"}, "is an option of the static calibration: give " + static_options);
}

}  // namespace gaitcmp::cli
