// `gaitcmp model`: Plug-in Gait kinematics of a dynamic trial (docs/model.md).
#include <fmt/format.h>

#include <cmath>
#include <memory>

#include "cli.hpp"
#include "cli_options.hpp"
#include "gaitcmp/c3d.hpp"
#include "gaitcmp/export.hpp"
#include "gaitcmp/model.hpp"

namespace gaitcmp::cli {

void add_model(CLI::App& app) {
    struct Opts {
        std::string file, static_file, subject, format = "json", out, write_c3d;
        std::vector<std::string> settings;
        bool flat_foot = false;
        int max_gap = 0;
    };
    auto o = std::make_shared<Opts>();
    auto* cmd = app.add_subcommand("model", "Plug-in Gait (Conventional Gait Model) kinematics, as Vicon Nexus computes them");
    reads_file(cmd->add_option("DYNAMIC", o->file, "Dynamic (walking) C3D trial"))->required();
    reads_file(cmd->add_option("--static", o->static_file, "Static calibration trial: computes the foot offsets (and inter-ASIS distance)"));
    reads_file(cmd->add_option("--subject", o->subject, "Vicon subject file (.vsk): overrides the trial's PROCESSING values"));
    cmd->add_option("--set", o->settings, "NAME=VALUE subject measurement, e.g. MarkerDiameter=16 (repeatable; overrides all)")
        ->check(subject_setting());
    cmd->add_flag("--flat-foot", o->flat_foot, "Static calibration with the flat-foot option");
    cmd->add_option("--max-gap", o->max_gap, "Fill the model's marker gaps of at most this many frames by cubic spline first "
                                             "(0: none, as Vicon's model)")
        ->check(CLI::Range(0, kMaxGapFramesLimit))
        ->capture_default_str();
    cmd->add_option("--format", o->format, "json or csv")->check(CLI::IsMember({"json", "csv"}))->capture_default_str();
    writes_file(cmd->add_option("-o,--output", o->out, "Output file (default: stdout)"));
    writes_file(cmd->add_option("--write-c3d", o->write_c3d, "Write the trial with the model outputs as points"));
    cmd->callback([o, cmd] {
        refuse_flat_foot_without_static(*cmd, !o->static_file.empty(), "--static");
        const Trial t = load(o->file);
        std::optional<Trial> s;
        if (!o->static_file.empty()) s = load(o->static_file);
        PigInputs in;
        in.static_trial = s ? &*s : nullptr;
        if (!o->subject.empty()) in.vsk = o->subject;
        in.settings = o->settings;
        in.options.flat_foot = o->flat_foot;
        in.options.max_gap_frames = o->max_gap;
        const PigRun run = run_pig(t, in);
        if (run.calibration) warn(s->source, run.calibration->warnings);
        warn(t.source, run.result.warnings);
        OutputFiles files;
        if (!o->write_c3d.empty()) files.write(o->write_c3d, [&](const auto& where) { write_c3d(trial_with_model_outputs(t, run.result), where); });
        emit_with(files, o->out, o->format == "json" ? model_json(run).dump() + "\n" : model_csv(run.result));
    });
}

}  // namespace gaitcmp::cli
