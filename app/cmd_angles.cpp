// `gaitcmp angles` and `gaitcmp markersets`.
#include <fmt/format.h>

#include <memory>

#include "cli.hpp"
#include "cli_options.hpp"
#include "gaitcmp/angles.hpp"
#include "gaitcmp/c3d.hpp"
#include "gaitcmp/export.hpp"
#include "gaitcmp/markerset.hpp"
#include "gaitcmp/model.hpp"
#include "gaitcmp/plot.hpp"

namespace gaitcmp::cli {

void add_angles(CLI::App& app) {
    struct Opts {
        std::string file, markerset = "paper", convention = "interior", format = "csv", out, plot, write_c3d, model = "paper";
        int max_gap = 10;
        double lowpass_hz = 0.0;
    };
    auto o = std::make_shared<Opts>();
    auto* cmd = app.add_subcommand("angles", "Joint angles by the paper's two-vector method");
    reads_file(cmd->add_option("FILE", o->file, "C3D file"))->required();
    reads_file(cmd->add_option("--markerset", o->markerset, "Preset name (paper, pig-sagittal, helen-hayes) or a .toml file"))->check(markerset_choice())->capture_default_str();
    cmd->add_option("--convention", o->convention, "interior (the paper's angles) or clinical (flexion-style)")
        ->check(CLI::IsMember({"interior", "clinical"}))
        ->capture_default_str();
    cmd->add_option("--format", o->format, "csv or json")->check(CLI::IsMember({"csv", "json"}))->capture_default_str();
    writes_file(cmd->add_option("-o,--output", o->out, "Output file (default: stdout)"));
    add_marker_processing_options(cmd, o->max_gap, o->lowpass_hz);
    cmd->add_option("--model", o->model,
                    "paper (two-vector angles of --markerset), pig (Plug-in Gait from the file's markers and PROCESSING "
                    "values; see gaitcmp model) or file (model outputs stored in the C3D, e.g. Vicon's)")
        ->check(CLI::IsMember({"paper", "pig", "file"}))
        ->capture_default_str();
    writes_file(cmd->add_option("--plot", o->plot, "Draw the whole-trial curves to OUT.png, OUT.svg or OUT.pdf"))
        ->check(CLI::Validator([](std::string& v) { return is_figure_path(v) ? std::string() : std::string("must end in .png, .svg or .pdf"); },
                               "OUT.png|.svg|.pdf"));
    writes_file(cmd->add_option("--write-c3d", o->write_c3d, "Write the trial with each angle as a point (x = angle, y = z = 0)"));
    cmd->callback([o, cmd] {
        refuse_angle_options_of_other_models(*cmd, o->model);
        const Trial t = load(o->file);
        JointAngles a;
        if (o->model == "pig") {
            PigOptions po;
            po.max_gap_frames = model_max_gap(*cmd, o->max_gap);
            a = pig_joint_angles(pig_dynamic(t, measurements_from_processing(t), po));  // docs/model.md
        } else if (o->model == "file") {
            a = stored_joint_angles(t);
        } else {
            const MarkerSet ms = load_markerset(o->markerset);
            AngleOptions ao;
            ao.convention = *parse_convention(o->convention);
            ao.max_gap_frames = o->max_gap;
            if (o->lowpass_hz > 0) ao.lowpass_hz = o->lowpass_hz;
            a = compute_joint_angles(t, ms, ao);
        }
        require_an_angle_value(a, t.source);
        warn(t.source, a.warnings);
        OutputFiles files;
        if (!o->plot.empty()) files.write(o->plot, [&](const auto& where) { plot_angles(a, where, t.source); });
        if (!o->write_c3d.empty()) files.write(o->write_c3d, [&](const auto& where) { write_c3d(trial_with_angle_points(t, a), where); });
        emit_with(files, o->out, o->format == "json" ? angles_to_json(a, t.warnings) : angles_to_csv(a));
    });
}

void add_markersets(CLI::App& app) {
    auto name = std::make_shared<std::string>();
    auto* cmd = app.add_subcommand("markersets", "List the marker-set presets, or print one");
    auto* show = cmd->add_subcommand("show", "Print a preset's TOML file");
    show->add_option("NAME", *name, "Preset name")
        ->required()
        ->check(parsed_by([](const std::string& n) { (void)markerset_preset_text(n); }, "PRESET"));
    show->callback([name] { emit("", std::string(markerset_preset_text(*name))); });
    cmd->callback([cmd, show] {
        if (show->parsed()) return;
        std::string s;
        for (const auto& p : markerset_presets()) s += fmt::format("{:<14} {}\n", p.name, p.description);
        emit("", s);
    });
}

}  // namespace gaitcmp::cli
