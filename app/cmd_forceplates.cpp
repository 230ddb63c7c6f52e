// `gaitcmp forceplates` (docs/forceplates.md): each plate's ground reaction force, moment, centre of
// pressure and free moment per analog sample, in the lab frame.
#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "cli.hpp"
#include "cli_options.hpp"
#include "gaitcmp/error.hpp"
#include "gaitcmp/export.hpp"
#include "gaitcmp/forceplates.hpp"
#include "gaitcmp/text.hpp"

namespace gaitcmp::cli {

void add_forceplates(CLI::App& app) {
    struct Opts {
        std::string file, format = "json", out;
        double cop_min_force_n = ForcePlateOptions{}.cop_min_force_n;
        bool no_zero = false;
    };
    auto o = std::make_shared<Opts>();
    auto* cmd = app.add_subcommand("forceplates", "Ground reaction force, moment, centre of pressure and free moment of each force plate");
    reads_file(cmd->add_option("FILE", o->file, "C3D file"))->required();
    cmd->add_option("--format", o->format, "json or csv")->check(CLI::IsMember({"json", "csv"}))->capture_default_str();
    cmd->add_option("--cop-threshold", o->cop_min_force_n, "No centre of pressure below this normal force (N)")
        ->check(at_least(0.0))
        ->capture_default_str();
    cmd->add_flag("--no-zero", o->no_zero, "Do not subtract the FORCE_PLATFORM:ZERO baseline");
    writes_file(cmd->add_option("-o,--output", o->out, "Output file (default: stdout)"));
    cmd->callback([o] {
        const Trial t = load(o->file);
        ForcePlateOptions options;
        options.cop_min_force_n = o->cop_min_force_n;
        options.subtract_zero_baseline = !o->no_zero;
        const ForcePlates plates = force_plates(t, options);
        for (const auto& w : plates.warnings)
            warn(t.source, w);
        if (plates.plates.empty()) throw Error(t.source, "no usable force plate (FORCE_PLATFORM group absent, empty or unusable)");
        emit(o->out, o->format == "json" ? force_plates_json(t, plates).dump() + "\n" : force_plates_to_csv(plates));
    });
}

}  // namespace gaitcmp::cli
