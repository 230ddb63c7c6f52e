// `gaitcmp compare A.c3d B.c3d`: the paper's comparison of two recordings, with its outputs.
#include <fmt/format.h>

#include <memory>

#include "cli.hpp"
#include "gaitcmp/compare.hpp"
#include "gaitcmp/error.hpp"
#include "gaitcmp/export.hpp"
#include "gaitcmp/markerset.hpp"
#include "gaitcmp/report.hpp"

namespace gaitcmp::cli {

namespace {


// --table-frames every:N | F1,F2,... (offsets in frames from the step start).
void parse_table_frames(const std::string& spec, CompareOptions& o) {
    auto to_int = [&](const std::string& s) {
        try {
            std::size_t used = 0;
            const int v = std::stoi(s, &used);
            if (used != s.size() || v < 0) throw std::invalid_argument(s);
            return v;
        } catch (const std::exception&) {
            throw Error("--table-frames", fmt::format("'{}' is not every:N or a list of frame offsets F1,F2,...", spec));
        }
    };
    if (spec.rfind("every:", 0) == 0) {
        o.table_every_frames = to_int(spec.substr(6));
        if (o.table_every_frames < 1) throw Error("--table-frames", "every:N needs N >= 1");
        return;
    }
    std::size_t start = 0;
    while (start <= spec.size()) {
        std::size_t comma = spec.find(',', start);
        if (comma == std::string::npos) comma = spec.size();
        o.table_offsets.push_back(to_int(spec.substr(start, comma - start)));
        start = comma + 1;
    }
}

void print_recording_warnings(const Recording& r) {
    for (const auto& w : r.warnings)
        fmt::print(stderr, "gaitcmp: warning: {}: {}\n", sanitize_utf8(r.file), sanitize_utf8(w));
}

std::string cycles_line(const char* role, const Recording& r) {
    std::string s = fmt::format("{}: {}", role, sanitize_utf8(r.file));
    for (Side side : {Side::Left, Side::Right}) {
        const auto cs = r.cycles_of(side);
        if (cs.empty()) continue;
        s += fmt::format("  {} ", side_word(side));
        for (std::size_t i = 0; i < cs.size(); ++i)
            s += fmt::format("{}{}-{}", i ? "," : "", cs[i].start_frame, cs[i].end_frame);
    }
    return s + "\n";
}

}  // namespace

void add_compare(CLI::App& app, const std::string& command_line) {
    struct Opts {
        std::string a, b, out, markerset = "paper", convention = "interior", side = "both", cycle = "middle";
        std::string range_a, range_b, time = "scale", table_frames = "every:30", format = "text", events = "auto";
        bool no_plots = false;
        int max_gap = 10;
        double lowpass_hz = 0.0;
    };
    auto o = std::make_shared<Opts>();
    auto* cmd = app.add_subcommand("compare", "Compare two gait recordings (Skublewska-Paszowska & Smołka 2014)");
    cmd->add_option("A", o->a, "First recording (C3D)")->required();
    cmd->add_option("B", o->b, "Second recording (C3D)")->required();
    cmd->add_option("-o,--output", o->out, "Write summary.json, differences.csv, tables, plots/ and report.html into DIR");
    cmd->add_option("--markerset", o->markerset, "Marker-set preset or TOML file")->capture_default_str();
    cmd->add_option("--convention", o->convention, "interior or clinical angles")
        ->check(CLI::IsMember({"interior", "clinical"}))->capture_default_str();
    cmd->add_option("--side", o->side, "left, right or both")->check(CLI::IsMember({"left", "right", "both"}))->capture_default_str();
    cmd->add_option("--cycle", o->cycle, "Cycle of each side: middle, first, last, N (1-based) or all")->capture_default_str();
    auto* ra = cmd->add_option("--range-a", o->range_a, "Explicit C3D frame range START:END of A (replaces --cycle)");
    auto* rb = cmd->add_option("--range-b", o->range_b, "Explicit C3D frame range START:END of B");
    ra->needs(rb);
    rb->needs(ra);
    cmd->add_option("--time", o->time, "scale (paper eqs. 4-5) or normalize (0-100 %, 101 points)")
        ->check(CLI::IsMember({"scale", "normalize"}))->capture_default_str();
    cmd->add_option("--table-frames", o->table_frames, "Table rows: every:N frames from the step start, or offsets F1,F2,...")
        ->capture_default_str();
    cmd->add_option("--format", o->format, "stdout: text or json")->check(CLI::IsMember({"text", "json"}))->capture_default_str();
    cmd->add_option("--events", o->events, "auto, file or kinematic")->check(CLI::IsMember({"auto", "file", "kinematic"}))
        ->capture_default_str();
    cmd->add_option("--max-gap", o->max_gap, "Fill marker gaps up to this many frames")->capture_default_str();
    cmd->add_option("--lowpass", o->lowpass_hz, "Low-pass the markers at HZ (off by default)");
    cmd->add_flag("--no-plots", o->no_plots, "Skip the figures (and their images in the report)");
    cmd->callback([o, command_line] {
        CompareOptions co;
        co.time = o->time == "scale" ? TimeMode::Scale : TimeMode::Normalize;
        parse_table_frames(o->table_frames, co);
        if (o->side != "both") co.only_side = o->side == "left" ? Side::Left : Side::Right;

        RecordingOptions ro;
        ro.angles.convention = o->convention == "clinical" ? Convention::Clinical : Convention::Interior;
        ro.angles.max_gap_frames = o->max_gap;
        if (o->lowpass_hz > 0) ro.angles.lowpass_hz = o->lowpass_hz;
        ro.events.source = o->events == "file" ? EventSource::File
                           : o->events == "kinematic" ? EventSource::Kinematic : EventSource::Auto;
        ro.cycle = o->cycle;
        ro.only_side = co.only_side;
        RecordingOptions ro_a = ro, ro_b = ro;
        if (!o->range_a.empty()) {
            ro_a.range = parse_frame_range(o->range_a, "--range-a");
            ro_b.range = parse_frame_range(o->range_b, "--range-b");
        }

        const MarkerSet ms = load_markerset(o->markerset);
        const Trial ta = load(o->a);
        const Trial tb = load(o->b);
        const Recording a = prepare_recording(ta, ms, ro_a);
        const Recording b = prepare_recording(tb, ms, ro_b);
        print_recording_warnings(a);
        print_recording_warnings(b);
        const Comparison cmp = compare_recordings(a, b, co);
        for (const auto& w : cmp.warnings) fmt::print(stderr, "gaitcmp: warning: {}\n", sanitize_utf8(w));

        ReportContext ctx;
        ctx.command_line = command_line;
        ctx.markerset = o->markerset;
        ctx.convention = o->convention;
        ctx.cycle = o->range_a.empty() ? o->cycle : "range";
        ctx.side = o->side;
        ctx.table_frames = o->table_frames;
        if (!o->out.empty()) write_compare_outputs(o->out, a, b, cmp, ctx, !o->no_plots);

        if (o->format == "json") {
            emit("", summary_json(a, b, cmp, ctx).dump(2) + "\n");
        } else {
            std::string text = cycles_line("A", a) + cycles_line("B", b) + metrics_text(cmp);
            if (!o->out.empty()) text += fmt::format("report: {}\n", sanitize_utf8((std::filesystem::path(o->out) / "report.html").string()));
            emit("", text);
        }
    });
}

}  // namespace gaitcmp::cli
