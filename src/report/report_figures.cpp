// The comparison's figures, drawn with the shared figure API (gaitcmp/plot.hpp):
//  - trial_A / trial_B: the whole-trial angle curves with the events and the chosen cycles (paper Fig. 2);
//  - cycle_A / cycle_B: the chosen cycle of each side (Fig. 3);
//  - overlay_<joint>: A and B on the aligned cycle, and A - B (Figs. 4-8);
//  - summary_panel: hip / knee / ankle x left / right, left red and right green as clinicians expect,
//    A solid and B dashed, with mean +- SD bands when several cycles were compared.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <set>

#include "gaitcmp/error.hpp"
#include "gaitcmp/plot.hpp"
#include "gaitcmp/report.hpp"

namespace gaitcmp {

namespace fs = std::filesystem;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr Rgb kLeft{214, 39, 40};     // red
constexpr Rgb kRight{44, 160, 44};    // green
constexpr Rgb kA{31, 119, 180};       // blue
constexpr Rgb kB{255, 127, 14};       // orange
constexpr Rgb kDiff{90, 90, 90};

Rgb side_colour(Side s) { return s == Side::Left ? kLeft : kRight; }
// The joint without its side: "LKnee" -> "Knee"; names without a side stay as they are.
std::string base_name(const std::string& name) { return std::string(strip_side(name)); }

// A file name from a label of the file: only [A-Za-z0-9_-].
std::string file_stem(const std::string& s) {
    std::string out;
    for (char ch : s) out += (std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_') ? ch : '_';
    return out.empty() ? std::string("joint") : out;
}

std::vector<std::uint8_t> read_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) throw Error(p.string(), "cannot read the figure back");
    return bytes;
}

std::pair<double, double> finite_range(const std::vector<double>& v) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (double x : v)
        if (std::isfinite(x)) {
            lo = std::min(lo, x);
            hi = std::max(hi, x);
        }
    return {lo, hi};
}

// Rows of base joints (Hip, Knee, Ankle, then any other), in the marker set's order.
std::vector<std::string> base_rows(const JointAngles& ja) {
    std::vector<std::string> rows;
    for (const auto& n : ja.names) {
        const std::string b = base_name(n);
        if (std::find(rows.begin(), rows.end(), b) == rows.end()) rows.push_back(b);
    }
    return rows;
}

std::optional<std::size_t> find_angle(const JointAngles& ja, const std::string& base, std::optional<Side> side) {
    for (std::size_t i = 0; i < ja.names.size(); ++i)
        if (base_name(ja.names[i]) == base && name_side(ja.names[i]) == side) return i;
    return std::nullopt;
}

// Fig. 2: each base joint in a panel, left and right over the whole trial, with the events as
// vertical lines and each chosen cycle shaded.
Figure trial_figure(const Recording& r, const char* role) {
    const auto& ja = r.angles;
    Figure fig;
    const auto rows = base_rows(ja);
    fig.rows = rows.size();
    fig.cols = 1;
    fig.width_px = 1400;
    fig.height_px = static_cast<int>(300 + 330 * rows.size());
    fig.title = fmt::format("{}: {} - whole trial", role, fs::path(r.file).filename().string());
    std::vector<double> t(ja.frame_count);
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = ja.time_s(i);
    for (const auto& base : rows) {
        Panel p;
        p.title = base;
        p.x_label = "time [s] (0 at the trial's first frame)";
        p.y_label = "angle [°]";
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (std::optional<Side> side : {std::optional<Side>(Side::Left), std::optional<Side>(Side::Right), std::optional<Side>()}) {
            const auto idx = find_angle(ja, base, side);
            if (!idx) continue;
            LineSeries s;
            s.x = t;
            s.y = ja.values_deg[*idx];
            s.colour = side ? side_colour(*side) : kA;
            s.label = ja.names[*idx];
            const auto [l, h] = finite_range(s.y);
            lo = std::min(lo, l);
            hi = std::max(hi, h);
            p.lines.push_back(std::move(s));
        }
        if (hi >= lo) {
            for (const auto& c : r.cycles) {
                Band b;
                b.x = {(c.start_frame - ja.first_frame) / ja.rate_hz, (c.end_frame - ja.first_frame) / ja.rate_hz};
                b.lo = {lo, lo};
                b.hi = {hi, hi};
                b.colour = side_colour(c.side);
                b.alpha = 0.12;
                b.label = fmt::format("{} cycle {}-{}", side_word(c.side), c.start_frame, c.end_frame);
                p.bands.push_back(std::move(b));
            }
        }
        for (const auto& e : r.events) {
            MarkerLine m;
            m.x = (e.frame_number - ja.first_frame) / ja.rate_hz;
            m.colour = side_colour(e.side);
            m.dashed = e.type == GaitEventType::FootOff;
            m.label = fmt::format("{}{}", e.side == Side::Left ? "L" : "R", e.type == GaitEventType::FootStrike ? "FS" : "FO");
            p.markers.push_back(std::move(m));
        }
        fig.panels.push_back(std::move(p));
    }
    return fig;
}

// Fig. 3: the chosen cycle of each side, time from its foot strike.
Figure cycle_figure(const Recording& r, const char* role) {
    const auto& ja = r.angles;
    Figure fig;
    const auto rows = base_rows(ja);
    fig.rows = rows.size();
    fig.cols = 1;
    fig.width_px = 1000;
    fig.height_px = static_cast<int>(250 + 300 * rows.size());
    fig.title = fmt::format("{}: {} - chosen cycle", role, fs::path(r.file).filename().string());
    for (const auto& base : rows) {
        Panel p;
        p.title = base;
        p.x_label = "time from foot strike [s]";
        p.y_label = "angle [°]";
        for (std::optional<Side> side : {std::optional<Side>(Side::Left), std::optional<Side>(Side::Right), std::optional<Side>()}) {
            const auto idx = find_angle(ja, base, side);
            if (!idx) continue;
            const Side cs = side.value_or(r.cycles_of(Side::Left).empty() ? Side::Right : Side::Left);
            for (const auto& c : r.cycles_of(cs)) {
                LineSeries s;
                const long first = c.start_frame - ja.first_frame, last = c.end_frame - ja.first_frame;
                if (first < 0 || last >= static_cast<long>(ja.frame_count)) continue;
                for (long i = first; i <= last; ++i) {
                    s.x.push_back(static_cast<double>(i - first) / ja.rate_hz);
                    s.y.push_back(ja.values_deg[*idx][static_cast<std::size_t>(i)]);
                }
                s.colour = side ? side_colour(*side) : kA;
                s.label = fmt::format("{} {}-{}", ja.names[*idx], c.start_frame, c.end_frame);
                p.lines.push_back(std::move(s));
            }
        }
        fig.panels.push_back(std::move(p));
    }
    return fig;
}

// Mean +- SD over time-normalised cycles, on x = percent * scale.
void add_band(Panel& p, const std::vector<std::vector<double>>& cycles, double x_scale, Rgb colour, std::string label) {
    if (cycles.size() < 2) return;
    Band b;
    b.colour = colour;
    b.alpha = 0.18;
    b.label = std::move(label);
    for (std::size_t t = 0; t < cycles.front().size(); ++t) {
        double s = 0, s2 = 0;
        std::size_t n = 0;
        for (const auto& c : cycles)
            if (t < c.size() && std::isfinite(c[t])) {
                s += c[t];
                s2 += c[t] * c[t];
                ++n;
            }
        b.x.push_back(static_cast<double>(t) * x_scale);
        if (n < 2) {
            b.lo.push_back(kNaN);
            b.hi.push_back(kNaN);
            continue;
        }
        const double mean = s / static_cast<double>(n);
        const double sd = std::sqrt(std::max(0.0, (s2 - static_cast<double>(n) * mean * mean) / static_cast<double>(n - 1)));
        b.lo.push_back(mean - sd);
        b.hi.push_back(mean + sd);
    }
    p.bands.push_back(std::move(b));
}

bool scale_mode(const Comparison& cmp) { return cmp.options.time == TimeMode::Scale; }

const std::vector<double>& x_of(const JointComparison& jc, const Comparison& cmp) {
    return scale_mode(cmp) ? jc.aligned.time_s : jc.aligned.percent;
}

// Band x: percent 0..100 mapped onto the aligned x axis (time of the reference step, or percent).
double band_scale(const JointComparison& jc, const Comparison& cmp) {
    if (!scale_mode(cmp) || jc.aligned.time_s.empty()) return 1.0;
    return jc.aligned.time_s.back() / 100.0;
}

// Figs. 4-8: A and B on the aligned cycle, and A - B.
Figure overlay_figure(const JointComparison& jc, const Comparison& cmp) {
    Figure fig;
    fig.rows = 2;
    fig.cols = 1;
    fig.width_px = 1000;
    fig.height_px = 800;
    const auto& m = jc.metrics;
    fig.title = fmt::format("{} ({}): mean |A-B| {:.1f}°, RMSD {:.1f}°, r {:.3f}", jc.name, joint_display_name(jc.name),
                            m.mean_abs_diff_deg, m.rmsd_deg, m.pearson_r);
    const auto& x = x_of(jc, cmp);
    std::string xl = "gait cycle [%]";
    if (scale_mode(cmp) && cmp.several_cycles) xl = "time from foot strike [s] (every cycle scaled onto the longest)";
    else if (scale_mode(cmp))
        xl = fmt::format("time from foot strike [s] ({} scaled by k = {:.3f})", jc.aligned.reference == 'A' ? "B" : "A",
                         jc.aligned.k);
    Panel top;
    top.title = cmp.several_cycles ? "mean of the chosen cycles (bands: ± 1 SD)" : "aligned cycle";
    top.x_label = xl;
    top.y_label = "angle [°]";
    const double bs = band_scale(jc, cmp);
    add_band(top, jc.cycles_a_norm, bs, kA, "A ± SD");
    add_band(top, jc.cycles_b_norm, bs, kB, "B ± SD");
    top.lines.push_back({x, jc.aligned.a_deg, kA, false, 2.0, "A"});
    top.lines.push_back({x, jc.aligned.b_deg, kB, true, 2.0, "B"});
    Panel bottom;
    bottom.title = "difference A - B";
    bottom.x_label = xl;
    bottom.y_label = "A - B [°]";
    std::vector<double> d(jc.aligned.a_deg.size());
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = jc.aligned.a_deg[i] - jc.aligned.b_deg[i];
    bottom.lines.push_back({x, std::move(d), kDiff, false, 1.5, "A - B"});
    bottom.lines.push_back({{x.empty() ? 0.0 : x.front(), x.empty() ? 1.0 : x.back()}, {0.0, 0.0}, {160, 160, 160}, true, 1.0, ""});
    if (std::isfinite(m.max_abs_diff_at_pct) && !x.empty()) {
        MarkerLine ml;
        ml.x = scale_mode(cmp) ? m.max_abs_diff_at_pct / 100.0 * x.back() : m.max_abs_diff_at_pct;
        ml.label = fmt::format("max {:.1f}°", m.max_abs_diff_deg);
        ml.colour = kDiff;
        bottom.markers.push_back(ml);
    }
    fig.panels = {std::move(top), std::move(bottom)};
    return fig;
}

// The 3 x 2 clinical panel: hip / knee / ankle rows, left / right columns, % of the cycle.
Figure summary_figure(const Comparison& cmp) {
    Figure fig;
    fig.rows = 3;
    fig.cols = 2;
    fig.width_px = 1400;
    fig.height_px = 1300;
    fig.title.clear();  // the report's caption says what is drawn: a title here would run into the first panel's
    for (const char* base : {"Hip", "Knee", "Ankle"}) {
        for (Side side : {Side::Left, Side::Right}) {
            Panel p;
            p.title = fmt::format("{} {}", to_string(side), base);
            p.x_label = "gait cycle [%]";
            p.y_label = "angle [°]";
            for (const auto& jc : cmp.joints) {
                if (base_name(jc.name) != base || name_side(jc.name) != side) continue;
                const Rgb c = side_colour(side);
                const Rgb light{static_cast<unsigned char>((c.r + 255) / 2), static_cast<unsigned char>((c.g + 255) / 2),
                                static_cast<unsigned char>((c.b + 255) / 2)};
                add_band(p, jc.cycles_a_norm, 1.0, c, "A ± SD");
                add_band(p, jc.cycles_b_norm, 1.0, light, "B ± SD");
                std::vector<double> pct(101);
                for (std::size_t i = 0; i <= 100; ++i) pct[i] = static_cast<double>(i);
                auto mean_of = [](const std::vector<std::vector<double>>& cs) {
                    std::vector<double> m(101, kNaN);
                    for (std::size_t t = 0; t < 101; ++t) {
                        double s = 0;
                        std::size_t n = 0;
                        for (const auto& cyc : cs)
                            if (t < cyc.size() && std::isfinite(cyc[t])) {
                                s += cyc[t];
                                ++n;
                            }
                        if (n) m[t] = s / static_cast<double>(n);
                    }
                    return m;
                };
                p.lines.push_back({pct, mean_of(jc.cycles_a_norm), c, false, 2.0, "A"});
                p.lines.push_back({pct, mean_of(jc.cycles_b_norm), c, true, 2.0, "B"});
            }
            fig.panels.push_back(std::move(p));
        }
    }
    return fig;
}

}  // namespace

std::vector<FigureFile> write_figures(const fs::path& plots_dir, const Recording& a, const Recording& b,
                                      const Comparison& cmp) {
    std::vector<std::pair<FigureFile, Figure>> todo;
    auto add = [&](std::string name, std::string title, std::string caption, Figure fig) {
        todo.push_back({FigureFile{std::move(name), std::move(title), std::move(caption), {}}, std::move(fig)});
    };
    add("summary_panel", "Summary: hip, knee and ankle, left and right",
        "left red, right green; A solid, B dashed; 0-100 % of the cycle", summary_figure(cmp));
    std::set<std::string> used;
    for (const auto& jc : cmp.joints) {
        std::string stem = "overlay_" + file_stem(jc.name);
        for (int n = 2; used.contains(stem); ++n) stem = fmt::format("overlay_{}_{}", file_stem(jc.name), n);
        used.insert(stem);
        add(stem, fmt::format("{} ({}): A vs B", jc.name, joint_display_name(jc.name)),
            "the aligned cycle (paper Figs. 4-8) and the difference", overlay_figure(jc, cmp));
    }
    add("trial_A", "Recording A: whole trial", "angles, events (FS foot strike, FO foot off) and chosen cycles (shaded), as the paper's Fig. 2",
        trial_figure(a, "A"));
    add("trial_B", "Recording B: whole trial", "as for A", trial_figure(b, "B"));
    add("cycle_A", "Recording A: chosen cycle", "as the paper's Fig. 3", cycle_figure(a, "A"));
    add("cycle_B", "Recording B: chosen cycle", "as the paper's Fig. 3", cycle_figure(b, "B"));

    std::vector<FigureFile> out;
    for (auto& [file, fig] : todo) {
        const fs::path png = plots_dir / (file.name + ".png");
        render_figure(fig, png);
        render_figure(fig, plots_dir / (file.name + ".svg"));
        file.png = read_bytes(png);
        out.push_back(std::move(file));
    }
    return out;
}

}  // namespace gaitcmp
