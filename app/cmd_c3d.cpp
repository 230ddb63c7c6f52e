// `gaitcmp inspect` and `gaitcmp export`.
#include <memory>

#include "cli.hpp"
#include "gaitcmp/export.hpp"

namespace gaitcmp::cli {

void add_inspect(CLI::App& app) {
    struct Opts {
        std::string file;
        bool json = false;
    };
    auto o = std::make_shared<Opts>();
    auto* cmd = app.add_subcommand("inspect", "Summarise a C3D file: formats, rates, frames, labels, events");
    cmd->add_option("FILE", o->file, "C3D file")->required();
    cmd->add_flag("--json", o->json, "Print the summary as JSON");
    cmd->callback([o] {
        const Trial t = load(o->file);
        emit("", o->json ? trial_summary_json(t).dump(1) + "\n" : trial_summary_text(t));
    });
}

void add_export(CLI::App& app) {
    struct Opts {
        std::string file, format = "json", out;
        std::vector<std::string> markers;
        bool analogs = false;
    };
    auto o = std::make_shared<Opts>();
    auto* cmd = app.add_subcommand("export", "Export marker (and analog) data as JSON or CSV");
    cmd->add_option("FILE", o->file, "C3D file")->required();
    cmd->add_option("--format", o->format, "json or csv")->check(CLI::IsMember({"json", "csv"}))->capture_default_str();
    cmd->add_option("--markers", o->markers, "Only these markers (comma-separated labels)")->delimiter(',');
    cmd->add_flag("--analogs", o->analogs, "Include analog channels in CSV (JSON always has them)");
    cmd->add_option("-o,--output", o->out, "Output file (default: stdout)");
    cmd->callback([o] {
        const Trial t = load(o->file);
        ExportOptions eo{o->markers, o->analogs};
        emit(o->out, o->format == "json" ? trial_to_json(t, eo) : trial_to_csv(t, eo));
    });
}

}  // namespace gaitcmp::cli
