// From a trial to the comparison's plain inputs: joint angles, events, the chosen cycles.
#include <fmt/format.h>

#include <chrono>

#include "gaitcmp/compare.hpp"
#include "gaitcmp/cycles.hpp"
#include "gaitcmp/error.hpp"
#include "gaitcmp/trial.hpp"

namespace gaitcmp {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

Recording prepare_recording(const Trial& trial, const MarkerSet& markerset, const RecordingOptions& options,
                            StageTimes* times) {
    Recording r;
    r.file = trial.source;
    auto t0 = std::chrono::steady_clock::now();
    r.angles = compute_joint_angles(trial, markerset, options.angles);
    if (times) times->angles_s += seconds_since(t0);
    for (const auto& w : r.angles.warnings) r.warnings.push_back(w);

    std::vector<Side> sides;
    if (!options.only_side || *options.only_side == Side::Left) sides.push_back(Side::Left);
    if (!options.only_side || *options.only_side == Side::Right) sides.push_back(Side::Right);

    t0 = std::chrono::steady_clock::now();
    GaitEvents events;
    try {
        events = gait_events(trial, options.events);
    } catch (const Error& e) {
        // With an explicit range the events only decorate the plots.
        if (!options.range) throw;
        r.warnings.push_back(fmt::format("no gait events ({}); plots show none", e.problem()));
    }
    r.events = events.events;
    r.events_source = events.source_used;
    for (const auto& w : events.warnings) r.warnings.push_back(w);

    if (options.range) {
        const auto [start, end] = *options.range;
        if (start < trial.first_frame || end > trial.last_frame())
            throw Error(trial.source, fmt::format("range {}:{} is not within the trial's frames {}-{}", start, end,
                                                  trial.first_frame, trial.last_frame()));
        r.explicit_range = true;
        for (Side s : sides) r.cycles.push_back({s, start, end});
    } else {
        const GaitCycles cycles = gait_cycles(trial, events);
        for (const auto& w : cycles.warnings) r.warnings.push_back(w);
        for (Side s : sides)
            for (const auto& c : select_cycles(cycles, s, options.cycle, trial.source))
                r.cycles.push_back({s, c.start_frame, c.end_frame});
    }
    if (times) times->events_s += seconds_since(t0);
    return r;
}

}  // namespace gaitcmp
