#pragma once
// Exporting a trial's data as JSON or CSV, and the text escaping every output shares. Labels and
// descriptions come from untrusted files: CSV cells are protected against formula injection and
// HTML text is escaped.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gaitcmp/trial.hpp"

namespace gaitcmp {

struct ExportOptions {
    std::vector<std::string> markers;  // empty: all markers
    bool analogs_in_csv = false;       // JSON always carries the analogs
};

// The JSON document of `gaitcmp export --format json` (README, "export"), streamed as text (a
// document object per sample would cost more than the reading itself).
std::string trial_to_json(const Trial& trial, const ExportOptions& options = {});
// A JSON string literal, escaped, with invalid UTF-8 replaced.
std::string json_string(std::string_view s);
// One row per frame: frame,time_s,LABEL_x,LABEL_y,LABEL_z,... with empty cells for invalid samples.
std::string trial_to_csv(const Trial& trial, const ExportOptions& options = {});
// The summary of `gaitcmp inspect`.
nlohmann::json trial_summary_json(const Trial& trial);
std::string trial_summary_text(const Trial& trial);

// A CSV cell holding text: quoted when needed, and prefixed with ' when it would start a formula.
std::string csv_text(std::string_view s);
// A number cell; empty when not finite.
std::string csv_number(double v);
std::string html_escape(std::string_view s);
// Replaces bytes that are not valid UTF-8 so the JSON library can always serialise the text.
std::string sanitize_utf8(std::string_view s);

// Writes `content` to `path` completely or not at all (temporary file, then rename).
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

}  // namespace gaitcmp
