// report.html: one self-contained page. Images are data: URIs and styles are inline; a
// Content-Security-Policy forbids any other source and every script, so the page never touches the
// network and runs nothing.
#include <fmt/format.h>

#include <cmath>

#include "gaitcmp/export.hpp"
#include "gaitcmp/report.hpp"

namespace gaitcmp {

std::string base64_encode(std::span<const std::uint8_t> bytes) {
    static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    std::size_t i = 0;
    for (; i + 3 <= bytes.size(); i += 3) {
        const std::uint32_t v = (std::uint32_t{bytes[i]} << 16) | (std::uint32_t{bytes[i + 1]} << 8) | bytes[i + 2];
        out += kAlphabet[(v >> 18) & 63];
        out += kAlphabet[(v >> 12) & 63];
        out += kAlphabet[(v >> 6) & 63];
        out += kAlphabet[v & 63];
    }
    const std::size_t rest = bytes.size() - i;
    if (rest > 0) {
        std::uint32_t v = std::uint32_t{bytes[i]} << 16;
        if (rest == 2) v |= std::uint32_t{bytes[i + 1]} << 8;
        out += kAlphabet[(v >> 18) & 63];
        out += kAlphabet[(v >> 12) & 63];
        out += rest == 2 ? kAlphabet[(v >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

namespace {
std::string esc(std::string_view s) { return html_escape(sanitize_utf8(s)); }
std::string f(double v, int d) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, d) : std::string("–"); }

std::string frame_cell(const std::optional<double>& fr) {
    if (!fr) return "mean";
    const double r = std::round(*fr);
    return std::abs(*fr - r) < 1e-9 ? fmt::format("{}", static_cast<long>(r)) : fmt::format("{:.2f}", *fr);
}

constexpr std::string_view kStyle = R"(
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:2em auto;max-width:1200px;padding:0 1em;color:#222}
h1{font-size:1.6em;margin-bottom:.2em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.6em}
table{border-collapse:collapse;margin:.6em 0;font-size:.92em}th,td{border:1px solid #ccc;padding:.25em .6em;text-align:right}
th{background:#f2f2f2}td.l,th.l{text-align:left}.conclusion{font-size:1.15em;background:#eef6ee;border-left:4px solid #3a3;padding:.6em 1em}
figure{margin:1em 0}figure img{max-width:100%;height:auto;border:1px solid #ddd}figcaption{color:#555;font-size:.9em}
pre{background:#f6f6f6;padding:.6em;overflow-x:auto;white-space:pre-wrap;word-break:break-all}.small{color:#666;font-size:.85em}
details{margin:.4em 0}
)";

// Records, in the page itself, how many images decoded and their sizes: a headless browser's
// --dump-dom then shows whether the images really rendered.
}  // namespace

std::string report_html(const Recording& a, const Recording& b, const Comparison& cmp, const ReportContext& ctx,
                        const std::vector<FigureFile>& figures) {
    std::string h;
    h.reserve(4096 + figures.size() * 200000);
    h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
    h += "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data:; "
         "style-src 'unsafe-inline'; script-src 'none'\">\n";
    h += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
    h += fmt::format("<title>Gait comparison: {} vs {}</title>\n", esc(a.file), esc(b.file));
    h += "<style>" + std::string(kStyle) + "</style>\n</head>\n<body>\n";
    h += "<h1>Gait comparison</h1>\n";
    h += fmt::format("<p class=\"small\">{} · method of Skublewska-Paszowska &amp; Smołka (2014), time {} · "
                     "marker set {} · convention {}</p>\n",
                     esc(ctx.version), esc(to_string(cmp.options.time)), esc(ctx.markerset), esc(ctx.convention));

    h += "<h2 id=\"conclusion\">Conclusion</h2>\n";
    h += "<p class=\"conclusion\" id=\"conclusion-text\">" + esc(cmp.conclusion) + "</p>\n";

    h += "<h2 id=\"inputs\">Inputs</h2>\n<table><tr><th class=\"l\">role</th><th class=\"l\">file</th><th>frames</th>"
         "<th>rate [Hz]</th><th class=\"l\">marker set</th><th class=\"l\">events</th></tr>\n";
    for (const auto& [role, r] : {std::pair<const char*, const Recording*>{"A", &a}, {"B", &b}}) {
        h += fmt::format("<tr><td class=\"l\">{}</td><td class=\"l\">{}</td><td>{}-{} ({})</td><td>{}</td>"
                         "<td class=\"l\">{}</td><td class=\"l\">{} ({})</td></tr>\n",
                         role, esc(r->file), r->angles.first_frame,
                         r->angles.first_frame + static_cast<long>(r->angles.frame_count) - 1, r->angles.frame_count,
                         f(r->angles.rate_hz, 0), esc(r->angles.markerset), r->events.size(),
                         esc(r->events_source.empty() ? "none" : r->events_source));
    }
    h += "</table>\n";

    h += "<h2 id=\"cycles\">Chosen cycles</h2>\n<table><tr><th class=\"l\">role</th><th class=\"l\">side</th>"
         "<th>start frame</th><th>end frame</th><th>frames</th><th>duration [s]</th></tr>\n";
    for (const auto& [role, r] : {std::pair<const char*, const Recording*>{"A", &a}, {"B", &b}}) {
        for (const auto& c : r->cycles) {
            h += fmt::format("<tr><td class=\"l\">{}</td><td class=\"l\">{}{}</td><td>{}</td><td>{}</td><td>{}</td>"
                             "<td>{}</td></tr>\n",
                             role, side_word(c.side), r->explicit_range ? " (range)" : "", c.start_frame, c.end_frame,
                             c.frame_count(), f((c.end_frame - c.start_frame) / r->angles.rate_hz, 2));
        }
    }
    h += "</table>\n";

    h += "<h2 id=\"summary\">Summary</h2>\n<table id=\"summary-table\"><tr><th class=\"l\">joint</th><th>mean |A−B| [°]</th>"
         "<th>max |A−B| [°]</th><th>at [% cycle]</th><th>RMSD [°]</th><th>mean A−B [°]</th><th>Pearson r</th>"
         "<th>ROM A [°]</th><th>ROM B [°]</th><th>ROM A−B [°]</th>";
    if (cmp.several_cycles) h += "<th>CMC A,B</th><th>CMC A</th><th>CMC B</th><th>mean SD A [°]</th><th>mean SD B [°]</th>";
    h += "<th>reference</th><th>k</th></tr>\n";
    for (const auto& jc : cmp.joints) {
        const auto& m = jc.metrics;
        h += fmt::format("<tr><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
                         "<td>{}</td><td>{}</td><td>{}</td>",
                         esc(jc.name), f(m.mean_abs_diff_deg, 2), f(m.max_abs_diff_deg, 2), f(m.max_abs_diff_at_pct, 0),
                         f(m.rmsd_deg, 2), f(m.mean_signed_diff_deg, 2), f(m.pearson_r, 3), f(m.rom_a_deg, 1),
                         f(m.rom_b_deg, 1), f(m.rom_diff_deg, 1));
        if (cmp.several_cycles)
            h += fmt::format("<td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>", f(m.cmc, 3), f(m.cmc_within_a, 3),
                             f(m.cmc_within_b, 3), f(m.mean_sd_a_deg, 2), f(m.mean_sd_b_deg, 2));
        h += fmt::format("<td>{}</td><td>{}</td></tr>\n", jc.aligned.reference, f(jc.aligned.k, 4));
    }
    h += "</table>\n<p class=\"small\">Ranking, most to least different:";
    for (std::size_t i = 0; i < cmp.ranking.size(); ++i)
        h += fmt::format(" {}. {} ({}°)", i + 1, esc(cmp.ranking[i].joint), f(cmp.ranking[i].mean_abs_diff_deg, 2));
    h += "</p>\n";

    h += "<h2 id=\"plots\">Plots</h2>\n";
    if (figures.empty()) h += "<p>No plots (--no-plots).</p>\n";
    int fig = 1;
    for (const auto& fg : figures) {
        h += fmt::format("<figure><img id=\"fig-{}\" class=\"plot\" alt=\"{}\" src=\"data:image/png;base64,", esc(fg.name),
                         esc(fg.title));
        h += base64_encode(fg.png);
        h += fmt::format("\"><figcaption>Figure {}. {}{}{} (plots/{}.png, plots/{}.svg)</figcaption></figure>\n", fig++,
                         esc(fg.title), fg.caption.empty() ? "" : ": ", esc(fg.caption), esc(fg.name), esc(fg.name));
    }

    h += "<h2 id=\"tables\">Tables</h2>\n";
    h += cmp.several_cycles ? "<p>Mean curves of the chosen cycles, every row an offset from the foot strike.</p>\n"
                            : "<p>As the paper's Tables 1–3: each row is a sample of the aligned step, with its frame "
                              "number in A and in B (fractional where that step was scaled and resampled).</p>\n";
    int tab = 1;
    for (const auto& jc : cmp.joints) {
        h += fmt::format("<details{}><summary>Table {}. {} ({})</summary>\n", tab == 1 ? " open" : "", tab, esc(jc.name),
                         esc(joint_display_name(jc.name)));
        h += "<table><tr><th>offset</th><th>% cycle</th><th>frame A</th><th>angle A [°]</th><th>frame B</th>"
             "<th>angle B [°]</th><th>|A−B| [°]</th></tr>\n";
        for (const auto& r : jc.table) {
            h += fmt::format("<tr><td>{}</td><td>{:.1f}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                             r.offset_frames, r.percent, frame_cell(r.frame_a), f(r.angle_a_deg, 2),
                             frame_cell(r.frame_b), f(r.angle_b_deg, 2), f(r.abs_diff_deg, 2));
        }
        h += "</table></details>\n";
        ++tab;
    }

    std::vector<std::string> notes;
    for (const auto* r : {&a, &b}) {
        for (const auto& n : r->angles.notes) notes.push_back(r->file + ": " + n);
        for (const auto& w : r->warnings) notes.push_back(r->file + ": warning: " + w);
    }
    for (const auto& w : cmp.warnings) notes.push_back("warning: " + w);
    if (!notes.empty()) {
        h += "<h2 id=\"notes\">Notes and warnings</h2>\n<ul>\n";
        for (const auto& n : notes) h += "<li>" + esc(n) + "</li>\n";
        h += "</ul>\n";
    }
    h += "<h2 id=\"command\">Command line</h2>\n<pre id=\"command-line\">" + esc(ctx.command_line) + "</pre>\n";
    h += "</body>\n</html>\n";
    return h;
}

}  // namespace gaitcmp
