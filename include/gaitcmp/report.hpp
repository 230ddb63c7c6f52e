#pragma once
// The outputs of `gaitcmp compare`: summary.json, differences.csv, the paper's Tables 1-3
// (tables.md, tables.csv), the figures (plots/*.png, *.svg), a self-contained report.html, and the
// text table printed on stdout. The output folder is complete or absent: it is built in a temporary
// sibling folder and renamed at the end.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gaitcmp/compare.hpp"

namespace gaitcmp {

// Everything the outputs state about how they were made.
struct ReportContext {
    std::string command_line;  // exactly as typed (arguments shell-quoted)
    std::string markerset;     // name or file
    std::string convention;    // interior|clinical
    std::string cycle;         // middle|first|last|N|all, or "range"
    std::string side;          // left|right|both
    std::string table_frames;  // every:30 or F1,F2,...
    std::string version = "gaitcmp 0.1.0";
};

nlohmann::json summary_json(const Recording& a, const Recording& b, const Comparison& cmp, const ReportContext& ctx);
// One row per aligned sample: time_s (scale) or percent (normalize), then per joint A, B, |A-B|.
std::string differences_csv(const Comparison& cmp);
// The paper's Tables 1-3, one per joint.
std::string tables_markdown(const Recording& a, const Recording& b, const Comparison& cmp);
std::string tables_csv(const Comparison& cmp);
// The compact aligned table of stdout, with the conclusion.
std::string metrics_text(const Comparison& cmp);

// A figure as written: name without extension (e.g. "overlay_LKnee"), title, and the PNG bytes.
struct FigureFile {
    std::string name;
    std::string title;
    std::string caption;
    std::vector<std::uint8_t> png;
};

// Draws every figure into `plots_dir` as NAME.png and NAME.svg and returns them (with the PNG bytes,
// for the HTML report): whole-trial curves with cycles and events (paper Fig. 2), one cycle (Fig. 3),
// an A/B overlay per joint (Figs. 4-8) and the 3x2 hip/knee/ankle x left/right summary panel.
std::vector<FigureFile> write_figures(const std::filesystem::path& plots_dir, const Recording& a, const Recording& b,
                                      const Comparison& cmp);

// The self-contained report page (images as data: URIs, no network, no external resources).
std::string report_html(const Recording& a, const Recording& b, const Comparison& cmp, const ReportContext& ctx,
                        const std::vector<FigureFile>& figures);

std::string base64_encode(std::span<const std::uint8_t> bytes);

// A folder built beside its destination (".NAME.tmp-PID-N") and renamed onto it by commit(); removed
// with everything in it when destroyed uncommitted. An existing destination is replaced only when it
// is empty or holds a previous compare output (a summary.json and only known entries); otherwise the
// constructor throws gaitcmp::Error naming it, as it does when the parent folder cannot be written.
class StagedDir {
public:
    explicit StagedDir(std::filesystem::path destination);
    ~StagedDir();
    StagedDir(const StagedDir&) = delete;
    StagedDir& operator=(const StagedDir&) = delete;

    const std::filesystem::path& path() const noexcept { return staging_; }
    const std::filesystem::path& destination() const noexcept { return destination_; }
    void commit();

private:
    std::filesystem::path destination_;
    std::filesystem::path staging_;
    bool committed_ = false;
};

struct ReportTimes {
    double tables_s = 0.0, plots_s = 0.0, html_s = 0.0;
};

// Writes every output into `dir` (complete or absent). Without plots there is no plots/ folder and
// the report has no figures.
void write_compare_outputs(const std::filesystem::path& dir, const Recording& a, const Recording& b,
                           const Comparison& cmp, const ReportContext& ctx, bool plots, ReportTimes* times = nullptr);

}  // namespace gaitcmp
