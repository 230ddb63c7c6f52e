#pragma once
// Option blocks shared by several commands, so their checks cannot drift apart.
#include <CLI/CLI.hpp>

#include <functional>
#include <initializer_list>
#include <string>

namespace gaitcmp::cli {

// --max-gap N (0..100000 frames; 0: off) and --lowpass HZ (> 0; off by default): the marker
// processing of the paper's angles (`angles`, `compare`). --max-gap also fills the markers of
// --model pig, where its default is 0 (as Vicon's model: see model_max_gap).
void add_marker_processing_options(CLI::App* cmd, int& max_gap_frames, double& lowpass_hz);

// The options of the paper's angles that `model` (paper, pig or file) cannot take, refused:
// --markerset, --convention and --lowpass need paper; --max-gap needs paper or pig.
void refuse_angle_options_of_other_models(const CLI::App& cmd, const std::string& model);

// --max-gap for --model pig: the value given, or 0 (no gap filled, as Vicon's model) when not given.
int model_max_gap(const CLI::App& cmd, int max_gap_frames);

// A number at least `min` (CLI11's NonNegativeNumber prints the largest double in its message).
CLI::Validator at_least(double min);

// A value checked by a parser that throws gaitcmp::Error, while the command line is parsed: a bad
// value is then a command-line error (status 1, "see --help"), not one of the input file.
CLI::Validator parsed_by(std::function<void(const std::string&)> parse, std::string description);

// --alpha: a family-wise error rate above 0 and below 0.5 (SpmOptions::alpha).
CLI::Validator alpha_rate();

// --cycle: middle, first, last, all or N >= 1 (parse_cycle_choice).
CLI::Validator cycle_choice();

// --markerset: a preset name, or a file (gaitcmp::is_markerset_file; its problems are the input
// file's, status 2). An unknown preset name is a bad command line.
CLI::Validator markerset_choice();

// --set NAME=VALUE: a subject measurement (apply_setting), for `model` and `compare --model pig`.
CLI::Validator subject_setting();

// Options that have no effect in the form the command line asks for are refused (status 1), as a
// value out of range is: "--lowpass: applies to --model paper only (...)" rather than a run that
// silently ignores them. Throws CLI::ValidationError for the first of `names` given on `cmd`.
void refuse_given(const CLI::App& cmd, std::initializer_list<const char*> names, const std::string& why);

// --method chooses the kinematic detector: refused when `source_option` (--source, --events) is
// `source` "file" or "forceplate", where no detector runs.
void refuse_method_without_detector(const CLI::App& cmd, const char* source_option, const std::string& source);

// --flat-foot is an option of the static calibration: refused without one of `static_options`.
void refuse_flat_foot_without_static(const CLI::App& cmd, bool static_given, const std::string& static_options);

}  // namespace gaitcmp::cli
