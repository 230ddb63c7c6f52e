// `gaitcmp inspect` and `gaitcmp export`.
#include <memory>

#include "cli.hpp"
#include "gaitcmp/export.hpp"

namespace gaitcmp::cli {

void add_inspect(CLI::App& app) {
    struct Opts {
        std::string file;
        bool json = false;
        bool parameters = false;
    };
    auto o = std::make_shared<Opts>();
    auto* cmd = app.add_subcommand("inspect", "Summarise a C3D file: formats, rates, frames, labels, events");
    reads_file(cmd->add_option("FILE", o->file, "C3D file"))->required();
    cmd->add_flag("--json", o->json, "Print the summary as JSON");
    cmd->add_flag("--parameters", o->parameters, "Also list every parameter group and parameter (type, dimensions, values)");
    cmd->callback([o] {
        const Trial t = load(o->file);
        if (o->json) {
            nlohmann::json j = trial_summary_json(t);
            if (o->parameters) j["parameters"] = parameters_json(t.parameters);
            emit("", j.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
        } else {
            emit("", trial_summary_text(t) + (o->parameters ? "parameters\n" + parameters_text(t.parameters) : std::string()));
        }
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
    reads_file(cmd->add_option("FILE", o->file, "C3D file"))->required();
    cmd->add_option("--format", o->format, "json or csv")->check(CLI::IsMember({"json", "csv"}))->capture_default_str();
    cmd->add_option("--markers", o->markers, "Only these markers (comma-separated labels)")->delimiter(',');
    cmd->add_flag("--analogs", o->analogs, "Include analog channels in CSV (JSON always has them)");
    writes_file(cmd->add_option("-o,--output", o->out, "Output file (default: stdout)"));
    cmd->callback([o] {
        const Trial t = load(o->file);
        ExportOptions eo{o->markers, o->analogs};
        emit(o->out, o->format == "json" ? trial_to_json(t, eo) : trial_to_csv(t, eo));
    });
}

}  // namespace gaitcmp::cli
