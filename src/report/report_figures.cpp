// The comparison's figures, drawn with the shared figure API (gaitcmp/plot.hpp):
//  - trial_A / trial_B: the whole-trial angle curves with the events and the chosen cycles (paper Fig. 2);
//  - cycle_A / cycle_B: the chosen cycle of each side (Fig. 3);
//  - overlay_<joint>: A and B on the aligned cycle, and A - B (Figs. 4-8);
//  - summary_panel: hip / knee / ankle x left / right, or, for the Plug-in Gait variables, the
//    clinical 5 x 3 grid (pelvis, hip, knee, ankle, foot progression x sagittal, frontal,
//    transverse); left red and right green as clinicians expect, A solid and B dashed, with mean +- SD
//    bands when several cycles were compared and the normative mean +- 1 SD in grey;
//  - sets of trials: spm_<variable> (the condition means +- SD, and SPM{t} with its threshold and
//    clusters) and map (the Movement Analysis Profile: GVS per variable and the GPS, Baker 2009).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <set>

#include "gaitcmp/error.hpp"
#include "gaitcmp/gps.hpp"
#include "gaitcmp/plot.hpp"
#include "gaitcmp/report.hpp"
#include "gaitcmp/spm.hpp"

namespace gaitcmp {

namespace fs = std::filesystem;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr Rgb kLeft{214, 39, 40};     // red
constexpr Rgb kRight{44, 160, 44};    // green
constexpr Rgb kA{31, 119, 180};       // blue
constexpr Rgb kB{255, 127, 14};       // orange
constexpr Rgb kDiff{90, 90, 90};
constexpr Rgb kNorm{150, 150, 150};  // normative band: grey

Rgb side_colour(Side s) { return s == Side::Left ? kLeft : kRight; }
// The joint without its side: "LKnee" -> "Knee"; names without a side stay as they are.
std::string base_name(const std::string& name) { return std::string(strip_side(name)); }

// A file name from a label of the file: only [A-Za-z0-9_.-] (after a prefix, so never a dot file),
// at most 100 bytes (a file system takes 255 per name; unique_stem tells apart those cut alike).
std::string file_stem(const std::string& s) {
    std::string out;
    for (char ch : s.substr(0, 100))
        out += (std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.') ? ch : '_';
    return out.empty() ? std::string("joint") : out;
}

std::vector<std::uint8_t> read_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) throw Error(p.string(), "cannot read the figure back");
    return bytes;
}

Rgb lighter(Rgb c) {
    return {static_cast<unsigned char>((c.r + 255) / 2), static_cast<unsigned char>((c.g + 255) / 2),
            static_cast<unsigned char>((c.b + 255) / 2)};
}

std::vector<double> percent_axis() {
    std::vector<double> pct(101);
    for (std::size_t i = 0; i <= 100; ++i) pct[i] = static_cast<double>(i);
    return pct;
}

// The normative band of a Plug-in Gait variable ("LKneeAngles.X"), or none.
const NormativeBand* normative_band(const Comparison& cmp, const std::string& name) {
    if (!cmp.options.normative || name.find('.') == std::string::npos || !name_side(name)) return nullptr;
    const auto it = cmp.options.normative->bands.find(normative_key(name));
    return it == cmp.options.normative->bands.end() ? nullptr : &it->second;
}

// The grey normative mean +- 1 SD, on x = percent * x_scale.
void add_normative_band(Panel& p, const Comparison& cmp, const std::string& name, double x_scale, bool label) {
    const NormativeBand* nb = normative_band(cmp, name);
    if (!nb) return;
    Band b;
    b.colour = kNorm;
    b.alpha = 0.3;
    if (label) b.label = "normative ± 1 SD";
    for (std::size_t i = 0; i < nb->percent.size() && i < nb->mean.size() && i < nb->sd.size(); ++i) {
        b.x.push_back(nb->percent[i] * x_scale);
        b.lo.push_back(nb->mean[i] - nb->sd[i]);
        b.hi.push_back(nb->mean[i] + nb->sd[i]);
    }
    p.bands.insert(p.bands.begin(), std::move(b));  // under everything else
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
            const auto [l, h] = finite_min_max(s.y);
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
    const PointwiseStats st = pointwise_mean_sd(cycles);
    Band b;
    b.colour = colour;
    b.alpha = 0.18;
    b.label = std::move(label);
    for (std::size_t t = 0; t < st.mean.size(); ++t) {
        b.x.push_back(static_cast<double>(t) * x_scale);
        b.lo.push_back(st.mean[t] - st.sd[t]);  // NaN where fewer than 2 cycles have a value
        b.hi.push_back(st.mean[t] + st.sd[t]);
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
    fig.title = fmt::format("{} ({}): mean |A-B| {:.1f}°, RMSD {:.1f}°, r {:.3f}", jc.name, jc.label,
                            m.mean_abs_diff_deg, m.rmsd_deg, m.pearson_r);
    const auto& x = x_of(jc, cmp);
    std::string xl = "gait cycle [%]";
    if (scale_mode(cmp) && cmp.several_cycles) xl = "time from foot strike [s] (every cycle scaled onto the longest)";
    else if (scale_mode(cmp))
        xl = fmt::format("time from foot strike [s] ({} scaled by k = {:.3f})",
                         jc.aligned.reference == Role::A ? "B" : "A", jc.aligned.k);
    Panel top;
    top.title = cmp.several_cycles ? "mean of the chosen cycles (bands: ± 1 SD)" : "aligned cycle";
    top.x_label = xl;
    top.y_label = "angle [°]";
    const double bs = band_scale(jc, cmp);
    add_normative_band(top, cmp, jc.name, bs, true);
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

// One variable of the summary: A and B (mean +- SD bands when several cycles). The legend (first
// panel only) names the lines in short: "L A" = left, condition A.
void add_summary_curves(Panel& p, const JointComparison& jc, bool labels) {
    const Rgb c = side_colour(jc.side);
    const std::string side(1, side_letter(jc.side));
    add_band(p, jc.cycles_a_norm, 1.0, c, "");
    add_band(p, jc.cycles_b_norm, 1.0, lighter(c), "");
    p.lines.push_back({percent_axis(), pointwise_mean_sd(jc.cycles_a_norm).mean, c, false, 2.0, labels ? side + " A" : ""});
    p.lines.push_back({percent_axis(), pointwise_mean_sd(jc.cycles_b_norm).mean, c, true, 2.0, labels ? side + " B" : ""});
}

// The 3 x 2 panel of the paper's angles: hip / knee / ankle rows, left / right columns, % of the cycle.
Figure paper_summary_figure(const Comparison& cmp) {
    Figure fig;
    fig.rows = 3;
    fig.cols = 2;
    fig.width_px = 1400;
    fig.height_px = 1300;
    for (const char* base : {"Hip", "Knee", "Ankle"}) {
        for (Side side : {Side::Left, Side::Right}) {
            Panel p;
            p.title = fmt::format("{} {}", to_string(side), base);
            p.x_label = "gait cycle [%]";
            p.y_label = "angle [°]";
            for (const auto& jc : cmp.joints) {
                if (base_name(jc.name) != base || name_side(jc.name) != side) continue;
                const Rgb c = side_colour(side);
                add_band(p, jc.cycles_a_norm, 1.0, c, "A ± SD");
                add_band(p, jc.cycles_b_norm, 1.0, lighter(c), "B ± SD");
                p.lines.push_back({percent_axis(), pointwise_mean_sd(jc.cycles_a_norm).mean, c, false, 2.0, "A"});
                p.lines.push_back({percent_axis(), pointwise_mean_sd(jc.cycles_b_norm).mean, c, true, 2.0, "B"});
            }
            fig.panels.push_back(std::move(p));
        }
    }
    return fig;
}

// The rows and columns of the clinical grid (Vicon Polygon's layout).
constexpr std::array<std::pair<const char*, const char*>, 5> kGridRows = {
    {{"PelvisAngles", "Pelvis"}, {"HipAngles", "Hip"}, {"KneeAngles", "Knee"}, {"AnkleAngles", "Ankle"},
     {"FootProgressAngles", "Foot progression"}}};
constexpr std::array<std::pair<char, const char*>, 3> kGridCols = {{{'X', "sagittal"}, {'Y', "frontal"}, {'Z', "transverse"}}};

bool is_model_comparison(const Comparison& cmp) {
    return std::any_of(cmp.joints.begin(), cmp.joints.end(),
                       [](const JointComparison& j) { return j.name.find("Angles.") != std::string::npos; });
}

// The clinical 5 x 3 grid of the Plug-in Gait variables, left and right in each panel.
Figure model_summary_figure(const Comparison& cmp) {
    Figure fig;
    fig.rows = kGridRows.size();
    fig.cols = kGridCols.size();
    fig.width_px = 1500;
    fig.height_px = 1900;
    for (const auto& [output, row_title] : kGridRows) {
        for (const auto& [axis, col_title] : kGridCols) {
            Panel p;
            p.title = fmt::format("{} ({})", row_title, col_title);
            p.x_label = "gait cycle [%]";
            p.y_label = "angle [°]";
            const bool first = p.title.rfind("Pelvis (sagittal", 0) == 0;
            p.legend = first;
            const std::string variable = fmt::format("{}.{}", output, axis);
            add_normative_band(p, cmp, "L" + variable, 1.0, false);
            if (first && normative_band(cmp, "L" + variable)) p.bands.front().label = "norm";
            for (const auto& jc : cmp.joints)
                if (std::string(strip_side(jc.name)) == variable) add_summary_curves(p, jc, first);
            fig.panels.push_back(std::move(p));
        }
    }
    return fig;
}

Figure summary_figure(const Comparison& cmp) {
    return is_model_comparison(cmp) ? model_summary_figure(cmp) : paper_summary_figure(cmp);
}

// spm_<variable>: the condition means +- SD (and the normative band), then SPM{t} with the
// +- critical threshold and the supra-threshold clusters shaded.
Figure spm_figure(const JointComparison& jc, const Comparison& cmp) {
    const SpmResult& r = *jc.spm;
    Figure fig;
    fig.rows = 2;
    fig.cols = 1;
    fig.width_px = 1000;
    fig.height_px = 800;
    fig.title = fmt::format("{} ({})", jc.name, jc.label);
    Panel top;
    top.title = fmt::format("condition means ± 1 SD (A {} cycles, B {})", r.n_a, r.n_b);
    top.x_label = "gait cycle [%]";
    top.y_label = "angle [°]";
    add_normative_band(top, cmp, jc.name, 1.0, true);
    add_band(top, jc.cycles_a_norm, 1.0, kA, "A ± SD");
    add_band(top, jc.cycles_b_norm, 1.0, kB, "B ± SD");
    top.lines.push_back({percent_axis(), pointwise_mean_sd(jc.cycles_a_norm).mean, kA, false, 2.0, "A"});
    top.lines.push_back({percent_axis(), pointwise_mean_sd(jc.cycles_b_norm).mean, kB, true, 2.0, "B"});
    Panel bottom;
    bottom.title = fmt::format("SPM{{t}} (A > B positive), df {:.1f}, FWHM {:.1f}%, alpha {}", r.df,
                               100.0 * r.fwhm / std::max(1, r.nodes - 1), r.alpha);
    bottom.x_label = "gait cycle [%]";
    bottom.y_label = "t";
    const double q = std::max(1, r.nodes - 1);
    std::vector<double> x(static_cast<std::size_t>(r.nodes)), t(static_cast<std::size_t>(r.nodes));
    double tmax = r.t_critical;
    for (int i = 0; i < r.nodes; ++i) {
        x[static_cast<std::size_t>(i)] = 100.0 * i / q;
        t[static_cast<std::size_t>(i)] = r.t(i);
        tmax = std::max(tmax, std::abs(r.t(i)));
    }
    for (const auto& c : r.clusters) {
        Band b;
        b.x = {100.0 * c.start / q, 100.0 * c.end / q};
        b.lo = {-tmax, -tmax};
        b.hi = {tmax, tmax};
        b.colour = {255, 165, 0};
        b.alpha = 0.25;
        b.label = bottom.bands.empty() ? "supra-threshold cluster" : "";
        bottom.bands.push_back(std::move(b));
    }
    bottom.lines.push_back({x, t, {0, 0, 0}, false, 2.0, "t"});
    const Rgb red{200, 30, 30};
    bottom.lines.push_back({{0.0, 100.0}, {r.t_critical, r.t_critical}, red, true, 1.2, fmt::format("± t* = {:.2f}", r.t_critical)});
    if (r.two_tailed) bottom.lines.push_back({{0.0, 100.0}, {-r.t_critical, -r.t_critical}, red, true, 1.2, ""});
    bottom.lines.push_back({{0.0, 100.0}, {0.0, 0.0}, {160, 160, 160}, false, 1.0, ""});
    fig.panels = {std::move(top), std::move(bottom)};
    return fig;
}

// The Movement Analysis Profile (Baker et al. 2009, Fig. 2): the GVS of the nine variables, left
// and right, A and B side by side, then the side GPS and the overall GPS.
Figure map_figure(const GpsComparison& g) {
    static constexpr std::array<const char*, 9> kShort = {"Pel tilt", "Pel obl", "Pel rot", "Hip flex", "Hip abd",
                                                          "Hip rot",  "Knee flex", "Ank dors", "Foot prog"};
    Figure fig;
    fig.width_px = 1400;
    fig.height_px = 700;
    Panel p;
    p.title = fmt::format("Movement Analysis Profile: GPS A {:.1f}°, B {:.1f}° (B - A {:+.1f}°; MCID 1.6°)", g.a.gps_deg,
                          g.b.gps_deg, g.difference_deg);
    p.y_label = "GVS / GPS [°]";
    auto bar = [&](double x0, double value, Rgb colour, double alpha, std::string label) {
        if (!std::isfinite(value)) return;
        p.bands.push_back({{x0, x0 + 1.0}, {0.0, 0.0}, {value, value}, colour, alpha, std::move(label)});
    };
    auto gvs = [](const GpsResult& r, const std::string& key) {
        const auto it = r.gvs_deg.find(key);
        return it == r.gvs_deg.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
    };
    for (std::size_t v = 0; v <= kGpsVariables.size(); ++v) {
        const double x = 5.0 * static_cast<double>(v);
        const bool gps = v == kGpsVariables.size();
        const std::string var = gps ? "" : std::string(kGpsVariables[v]);
        const bool first = v == 0;
        bar(x + 0.5, gps ? g.a.left_gps_deg : gvs(g.a, "L" + var), kLeft, 0.9, first ? "A left" : "");
        bar(x + 1.5, gps ? g.a.right_gps_deg : gvs(g.a, "R" + var), kRight, 0.9, first ? "A right" : "");
        bar(x + 2.5, gps ? g.b.left_gps_deg : gvs(g.b, "L" + var), lighter(kLeft), 0.9, first ? "B left" : "");
        bar(x + 3.5, gps ? g.b.right_gps_deg : gvs(g.b, "R" + var), lighter(kRight), 0.9, first ? "B right" : "");
        p.x_ticks.push_back({x + 2.5, gps ? "GPS L/R" : kShort[v]});
    }
    const double x = 5.0 * static_cast<double>(kGpsVariables.size() + 1);
    bar(x + 1.0, g.a.gps_deg, kDiff, 0.9, "GPS A");
    bar(x + 2.5, g.b.gps_deg, lighter(kDiff), 0.9, "GPS B");
    p.x_ticks.push_back({x + 2.25, "GPS"});
    p.lines.push_back({{0.0, x + 5.0}, {0.0, 0.0}, {0, 0, 0}, false, 1.0, ""});
    fig.panels.push_back(std::move(p));
    return fig;
}

}  // namespace

namespace {
using FigureList = std::vector<std::pair<FigureFile, Figure>>;

void add_figure(FigureList& todo, std::string name, std::string title, std::string caption, Figure fig,
                FigureFile::Section section = FigureFile::Section::Plots) {
    FigureFile file{std::move(name), std::move(title), std::move(caption), {}, section};
    todo.push_back({std::move(file), std::move(fig)});
}

std::string unique_stem(std::set<std::string>& used, const std::string& prefix, const std::string& name) {
    std::string stem = prefix + file_stem(name);
    for (int n = 2; used.contains(stem); ++n) stem = fmt::format("{}{}_{}", prefix, file_stem(name), n);
    used.insert(stem);
    return stem;
}

// The two-recording figures: the overlays per joint, then each recording's trial and cycle.
void add_recording_figures(FigureList& todo, const Conditions& in, const Comparison& cmp) {
    std::set<std::string> used;
    for (const auto& jc : cmp.joints)
        add_figure(todo, unique_stem(used, "overlay_", jc.name), fmt::format("{} ({}): A vs B", jc.name, jc.label),
                   "the aligned cycle (paper Figs. 4-8) and the difference", overlay_figure(jc, cmp));
    add_figure(todo, "trial_A", "Recording A: whole trial",
               "angles, events (FS foot strike, FO foot off) and chosen cycles (shaded), as the paper's Fig. 2",
               trial_figure(in.a.front(), "A"));
    add_figure(todo, "trial_B", "Recording B: whole trial", "as for A", trial_figure(in.b.front(), "B"));
    add_figure(todo, "cycle_A", "Recording A: chosen cycle", "as the paper's Fig. 3", cycle_figure(in.a.front(), "A"));
    add_figure(todo, "cycle_B", "Recording B: chosen cycle", "as the paper's Fig. 3", cycle_figure(in.b.front(), "B"));
}

void add_set_figures(FigureList& todo, const Comparison& cmp) {
    std::set<std::string> used;
    for (const auto& jc : cmp.joints) {
        if (!jc.spm) continue;
        add_figure(todo, unique_stem(used, "spm_", jc.name), fmt::format("{} ({}): SPM{{t}}", jc.name, jc.label),
                   "condition means ± 1 SD; SPM{t} of A - B, the critical threshold ± t* and the clusters (shaded)",
                   spm_figure(jc, cmp), FigureFile::Section::Spm);
    }
}
}  // namespace

std::vector<FigureFile> write_figures(const fs::path& plots_dir, const Conditions& in, const Comparison& cmp) {
    FigureList todo;
    const bool model = is_model_comparison(cmp);
    add_figure(todo, "summary_panel",
               model ? "Summary: pelvis, hip, knee, ankle and foot progression in three planes"
                     : "Summary: hip, knee and ankle, left and right",
               std::string("left red, right green; A solid, B dashed; 0-100 % of the cycle") +
                   (cmp.several_cycles ? "; bands ± 1 SD" : "") + (cmp.options.normative ? "; grey: normative ± 1 SD" : ""),
               summary_figure(cmp));
    if (cmp.sets) add_set_figures(todo, cmp);
    else add_recording_figures(todo, in, cmp);
    if (cmp.gps)
        add_figure(todo, "map", "Movement Analysis Profile and GPS (Baker et al. 2009)",
                   "GVS per variable, left red and right green, A dark and B light; then the side GPS and the overall GPS",
                   map_figure(*cmp.gps), FigureFile::Section::Gps);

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
