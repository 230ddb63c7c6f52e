// `gaitcmp synth`: writes a synthetic walking trial with known angles and contacts.
#include <fmt/format.h>

#include <memory>

#include "cli.hpp"
#include "cli_options.hpp"
#include "gaitcmp/error.hpp"
#include "gaitcmp/c3d.hpp"
#include "gaitcmp/synth.hpp"

namespace gaitcmp::cli {

void add_synth(CLI::App& app) {
    struct Opts {
        SynthOptions s;
        std::string out;
        bool integer = false;
    };
    auto o = std::make_shared<Opts>();
    auto* cmd = app.add_subcommand("synth", "Write a synthetic walking trial (Plug-in Gait markers, known angles and contacts)");
    writes_file(cmd->add_option("-o,--output", o->out, "Output C3D file"))->required();
    cmd->add_option("--cycles", o->s.cycles, "Gait cycles to record")->capture_default_str()->check(CLI::Range(1, 10000));
    cmd->add_option("--rate", o->s.rate_hz, "Point rate (Hz)")->capture_default_str();
    cmd->add_option("--speed", o->s.speed_m_s, "Mean walking speed (m/s)")->capture_default_str();
    cmd->add_option("--height", o->s.height_m, "Subject height (m); segment lengths scale with it")->capture_default_str();
    cmd->add_option("--seed", o->s.seed, "Random seed of the variation and noise")->capture_default_str();
    cmd->add_option("--variation", o->s.variation,
                    "Trial-to-trial variation: 0 = nominal model, 1 = typical (speed, amplitudes, 0.5 mm noise)")
        ->capture_default_str();
    cmd->add_option("--frames", o->s.frames, "Exactly this many frames (overrides --cycles)")->check(at_least(1.0));
    cmd->add_option("--markers", o->s.markers, "Total marker count; extra markers EXTRA001... are added");
    cmd->add_option("--start-phase", o->s.start_phase, "Left gait phase of frame 1 (0 = left foot strike)")->capture_default_str();
    cmd->add_flag("--integer", o->integer, "Store as Intel integer instead of float");
    cmd->callback([o] {
        // Every input of the generator is an option: a value it refuses (a rate of 0, a seed whose
        // foot passes through the floor) is a command-line error, status 1.
        SynthResult r;
        try {
            r = synthesize_gait(o->s);
        } catch (const Error& e) {
            throw CLI::ValidationError(e.problem());
        }
        WriteOptions wo;
        wo.storage = o->integer ? Storage::Integer : Storage::Float;
        write_c3d(r.trial, o->out, wo);
        print_warnings(r.trial);
        fmt::print("wrote {}: {} frames at {} Hz, {} markers, {} events; cycle {:.3f} s, stride {:.0f} mm, speed {:.2f} m/s\n",
                   o->out, r.trial.frame_count, r.trial.point_rate_hz, r.trial.point_count(), r.trial.events.size(),
                   r.cycle_duration_s, r.stride_length_mm, r.mean_speed_m_s);
    });
}

}  // namespace gaitcmp::cli
