#pragma once
// Exporting a trial's data, and the joint angles, as JSON or CSV. Text from the file goes through
// gaitcmp/text.hpp (UTF-8 repair, CSV formula protection).
#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gaitcmp/angles.hpp"
#include "gaitcmp/cycles.hpp"
#include "gaitcmp/events.hpp"
#include "gaitcmp/forceplates.hpp"
#include "gaitcmp/model.hpp"
#include "gaitcmp/text.hpp"
#include "gaitcmp/trial.hpp"

namespace gaitcmp {

struct ExportOptions {
    std::vector<std::string> markers;  // empty: all markers
    bool analogs_in_csv = false;       // JSON always carries the analogs
};

// The JSON document of `gaitcmp export --format json` (docs/c3d.md, "export"), streamed as text (a
// document object per sample would cost more than the reading itself).
std::string trial_to_json(const Trial& trial, const ExportOptions& options = {});
// One row per frame: frame,time_s,LABEL_x,LABEL_y,LABEL_z,... with empty cells for invalid samples.
std::string trial_to_csv(const Trial& trial, const ExportOptions& options = {});
// The summary of `gaitcmp inspect`.
nlohmann::json trial_summary_json(const Trial& trial);
std::string trial_summary_text(const Trial& trial);
// Every group and parameter with type, dimensions, values and description (`inspect --parameters`,
// like btkdump or ezc3d's print). Text is repaired to valid UTF-8; long values are cut in the text form.
nlohmann::json parameters_json(const ParameterTree& tree);
std::string parameters_text(const ParameterTree& tree);

// Outputs of `gaitcmp angles` (docs/angles.md, "Angles"): CSV frame,time_s,NAME... with empty cells for
// NaN, and JSON {point_rate, first_frame, frames, markerset, convention, angles, notes, ...}.
// The JSON's warnings are `reading_warnings` (the trial's, Trial::warnings) followed by the angles'.
std::string angles_to_csv(const JointAngles& angles);
std::string angles_to_json(const JointAngles& angles, const std::vector<std::string>& reading_warnings);

// `doc` with the trial's reading warnings (Trial::warnings: what reading the file repaired or
// left out) at the front of its "warnings" array: every JSON document of a command carries what
// that command printed on stderr, so a pipeline that reads only the JSON learns it too.
nlohmann::json with_reading_warnings(const Trial& trial, nlohmann::json doc);

// `gaitcmp forceplates --format json` (docs/forceplates.md): force_plates_to_json's document with
// the trial's reading warnings first.
nlohmann::json force_plates_json(const Trial& trial, const ForcePlates& plates);

// `gaitcmp events --format json`: file, point_rate_hz, source, events [{side, event, frame, time_s,
// source}], warnings (the trial's reading warnings, then the events').
nlohmann::json events_json(const Trial& trial, const GaitEvents& events);

// The cycles `gaitcmp cycles --cycle WHICH` lists for the sides asked: every cycle of the side with
// "all", else the chosen complete ones; each numbered 1.. among the side's complete cycles (0 for
// fragments). A side without a complete cycle is a note in missing_sides while another side has a
// complete cycle (with "all", its fragments are still listed); with no complete cycle on any side
// asked, gaitcmp::Error naming the file. A bad WHICH is an Error too.
struct CycleRow {
    GaitCycle cycle;
    int number = 0;
};
struct CycleRows {
    std::vector<CycleRow> rows;
    std::vector<std::string> missing_sides;
};
CycleRows cycle_rows(const GaitCycles& cycles, const std::vector<Side>& sides, const std::string& which, const std::string& file);
// `gaitcmp cycles --format json`: file, events_source, floor_speed_m_s, cycles [...], warnings (the
// trial's reading warnings, the events', then the cycles').
nlohmann::json cycles_json(const Trial& trial, const GaitEvents& events, const GaitCycles& cycles, const CycleRows& rows);

// `gaitcmp model --format json` (docs/model.md): model, point_rate, first_frame, frames, outputs
// {name: [[x, y, z] or null per frame], rounded to 1e-6}, subject {name: {value, source}}, static
// (the calibration's offsets, or null), warnings. Without outputs, "outputs" is an empty object (the
// Python module fills it with arrays).
nlohmann::ordered_json model_json(const PigRun& run, bool with_outputs = true);
// `gaitcmp model --format csv`: frame, time_s, then NAME_X, NAME_Y, NAME_Z per output; empty where
// an output has no value.
std::string model_csv(const PigResult& result);

}  // namespace gaitcmp
