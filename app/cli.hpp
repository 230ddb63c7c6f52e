#pragma once
// The gaitcmp command line: each subcommand registers itself on the CLI11 app; main() catches
// gaitcmp::Error once and turns it into "gaitcmp: error: FILE: what" and exit status 2.
#include <CLI/CLI.hpp>

#include <string>
#include <string_view>
#include <vector>

#include "gaitcmp/trial.hpp"
#include "outputs.hpp"

namespace gaitcmp::cli {

// Prints "gaitcmp: warning: FILE: MESSAGE" on stderr (both as valid UTF-8; without "FILE: " when
// file is empty).
void warn(std::string_view file, std::string_view message);
void warn(std::string_view file, const std::vector<std::string>& messages);
// Prints the trial's warnings on stderr, one line each, naming the file.
void print_warnings(const Trial& trial);
// Writes text to OUT (atomically) or stdout when OUT is empty or "-".
void emit(const std::string& out_path, const std::string& text);
// The same as the last output of a command that also wrote `files`: OUT is staged with them, and
// all are committed together before anything goes to stdout.
void emit_with(OutputFiles& files, const std::string& out_path, const std::string& text);
// Reads a C3D file and prints its warnings.
Trial load(const std::string& path);
// The command line as the process received it, each argument shell-quoted when it needs to be, so
// it can be pasted back into a shell.
std::string shell_command_line(int argc, const char* const* argv);

void add_inspect(CLI::App& app);
void add_export(CLI::App& app);
// command_line: the invocation, shell-quoted (shell_command_line), recorded in the report.
void add_compare(CLI::App& app, const std::string& command_line);  // cmd_compare.cpp
void add_events(CLI::App& app);  // gaitcmp events
void add_cycles(CLI::App& app);  // gaitcmp cycles
void add_angles(CLI::App& app);      // cmd_angles.cpp
void add_markersets(CLI::App& app);  // cmd_angles.cpp
void add_synth(CLI::App& app);       // cmd_synth.cpp
void add_batch(CLI::App& app);       // cmd_batch.cpp
void add_forceplates(CLI::App& app);  // cmd_forceplates.cpp
void add_spm(CLI::App& app);         // cmd_spm.cpp
void add_model(CLI::App& app);       // cmd_model.cpp

}  // namespace gaitcmp::cli
