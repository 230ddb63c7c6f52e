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
#include "gaitcmp/version.hpp"

namespace gaitcmp {

// Everything the outputs state about how they were made.
struct ReportContext {
    std::string command_line;  // exactly as typed (arguments shell-quoted)
    std::string markerset;     // name or file
    std::string convention;    // interior|clinical
    std::string cycle;         // middle|first|last|N|all, or "range"
    std::string side;          // left|right|both
    std::string table_frames;  // every:30 or F1,F2,...
    std::string model = "paper";  // paper|pig|file
    std::string version = kVersionString;
};

// The recordings of condition A and of condition B (one each for the two-file comparison).
struct Conditions {
    std::span<const Recording> a, b;
    Conditions(std::span<const Recording> a_, std::span<const Recording> b_) : a(a_), b(b_) {}
    Conditions(const Recording& a_, const Recording& b_) : a(&a_, 1), b(&b_, 1) {}
};

nlohmann::json summary_json(const Conditions& in, const Comparison& cmp, const ReportContext& ctx);
inline nlohmann::json summary_json(const Recording& a, const Recording& b, const Comparison& cmp, const ReportContext& ctx) {
    return summary_json(Conditions(a, b), cmp, ctx);
}
// One row per aligned sample: time_s (scale) or percent (normalize), then per joint A, B, |A-B|.
std::string differences_csv(const Comparison& cmp);
// The paper's Tables 1-3, one per joint.
std::string tables_markdown(const Conditions& in, const Comparison& cmp);
inline std::string tables_markdown(const Recording& a, const Recording& b, const Comparison& cmp) {
    return tables_markdown(Conditions(a, b), cmp);
}
std::string tables_csv(const Comparison& cmp);
// The compact aligned table of stdout, with the conclusion (and, for sets, the SPM sentences and the GPS).
std::string metrics_text(const Comparison& cmp);

// A figure as written: name without extension (e.g. "overlay_LKnee"), title, the report section it
// belongs to, and the PNG bytes.
struct FigureFile {
    std::string name;
    std::string title;
    std::string caption;
    std::vector<std::uint8_t> png;
    enum class Section : std::uint8_t { Plots, Spm, Gps } section = Section::Plots;
};

// Draws every figure into `plots_dir` as NAME.png and NAME.svg and returns them (with the PNG bytes,
// for the HTML report). Two recordings: whole-trial curves with cycles and events (paper Fig. 2), one
// cycle (Fig. 3), an A/B overlay per joint (Figs. 4-8) and the summary panel (hip/knee/ankle x
// left/right, or the clinical 5 x 3 grid of the Plug-in Gait variables). Sets: the summary panel,
// spm_<variable> (condition means +- SD; SPM{t} with its threshold and clusters) and, with a GPS,
// map (the Movement Analysis Profile). Normative data are drawn as grey mean +- 1 SD bands.
std::vector<FigureFile> write_figures(const std::filesystem::path& plots_dir, const Conditions& in, const Comparison& cmp);
inline std::vector<FigureFile> write_figures(const std::filesystem::path& plots_dir, const Recording& a, const Recording& b,
                                             const Comparison& cmp) {
    return write_figures(plots_dir, Conditions(a, b), cmp);
}

// The self-contained report page (images as data: URIs, no network, no external resources).
std::string report_html(const Conditions& in, const Comparison& cmp, const ReportContext& ctx,
                        const std::vector<FigureFile>& figures);
inline std::string report_html(const Recording& a, const Recording& b, const Comparison& cmp, const ReportContext& ctx,
                               const std::vector<FigureFile>& figures) {
    return report_html(Conditions(a, b), cmp, ctx, figures);
}

// Writes every output into `dir` (complete or absent: built in a sibling folder and renamed; an
// existing `dir` is replaced only when it is empty or a previous compare output). Without plots
// there is no plots/ folder and the report has no figures.
void write_compare_outputs(const std::filesystem::path& dir, const Conditions& in, const Comparison& cmp,
                           const ReportContext& ctx, bool plots);
inline void write_compare_outputs(const std::filesystem::path& dir, const Recording& a, const Recording& b,
                                  const Comparison& cmp, const ReportContext& ctx, bool plots) {
    write_compare_outputs(dir, Conditions(a, b), cmp, ctx, plots);
}

}  // namespace gaitcmp
