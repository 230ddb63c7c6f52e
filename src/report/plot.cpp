// Figures over PLplot (gaitcmp/plot.hpp). Gotchas measured in notes/dependencies.md: check the
// driver exists before init (otherwise PLplot prints a device menu, reads stdin and exits), set
// colour 0 to white before init (the background is black otherwise), '#' is the text escape, and
// PLplot is not thread-safe (one global mutex).
#include "gaitcmp/plot.hpp"

#include <fmt/format.h>
#include <plplot/plstream.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <system_error>

#include "gaitcmp/angles.hpp"
#include "gaitcmp/error.hpp"

namespace gaitcmp {

std::string plplot_escape(const std::string& text) {
    std::string r;
    for (char c : text) {
        if (c == '#') r += '#';
        r += c;
    }
    return r;
}

namespace {

std::mutex& plplot_mutex() {
    static std::mutex m;
    return m;
}

bool driver_available(const std::string& dev) {
    constexpr int kMax = 256;
    const char* menu[kMax];
    const char* names[kMax];
    const char** pm = menu;
    const char** pn = names;
    int n = kMax;
    plgDevs(&pm, &pn, &n);  // in libplplot, linked with libplplotcxx (src/CMakeLists.txt)
    for (int i = 0; i < n; ++i)
        if (names[i] && dev == names[i]) return true;
    return false;
}

// Runs of finite points, so a NaN breaks a line.
template <class F>
void for_each_run(const std::vector<double>& x, const std::vector<double>& y, F&& f) {
    const std::size_t n = std::min(x.size(), y.size());
    std::size_t i = 0;
    while (i < n) {
        while (i < n && !(std::isfinite(x[i]) && std::isfinite(y[i]))) ++i;
        const std::size_t a = i;
        while (i < n && std::isfinite(x[i]) && std::isfinite(y[i])) ++i;
        if (i > a) f(a, i);
    }
}

void set_colour(plstream& pls, Rgb c, double alpha = 1.0) {
    pls.scol0a(15, c.r, c.g, c.b, alpha);
    pls.col0(15);
}

void draw_panel(plstream& pls, const Panel& p) {
    double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
    auto extend = [&](const std::vector<double>& x, const std::vector<double>& y) {
        for_each_run(x, y, [&](std::size_t a, std::size_t b) {
            for (std::size_t i = a; i < b; ++i) {
                xmin = std::min(xmin, x[i]);
                xmax = std::max(xmax, x[i]);
                ymin = std::min(ymin, y[i]);
                ymax = std::max(ymax, y[i]);
            }
        });
    };
    for (const auto& l : p.lines) extend(l.x, l.y);
    for (const auto& b : p.bands) {
        extend(b.x, b.lo);
        extend(b.x, b.hi);
    }
    if (!std::isfinite(xmin)) {
        xmin = 0;
        xmax = 1;
        ymin = 0;
        ymax = 1;
    }
    if (xmax <= xmin) xmax = xmin + 1;
    if (ymax <= ymin) {
        ymin -= 1;
        ymax += 1;
    }
    const double pad = 0.06 * (ymax - ymin);
    ymin -= pad;
    const bool marker_labels = std::any_of(p.markers.begin(), p.markers.end(), [](const auto& m) { return !m.label.empty(); });
    const double span = ymax - ymin;
    ymax += pad + (p.legend ? 0.12 * span : 0.0);  // room for the legend
    ymin -= marker_labels ? 0.14 * span : 0.0;     // room for two rows of event labels along the bottom

    pls.adv(0);
    pls.vsta();
    pls.wind(xmin, xmax, ymin, ymax);
    pls.col0(1);
    pls.width(1.0);
    pls.lsty(1);
    pls.box("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    pls.lab(plplot_escape(p.x_label).c_str(), plplot_escape(p.y_label).c_str(), plplot_escape(p.title).c_str());

    for (const auto& b : p.bands) {
        set_colour(pls, b.colour, b.alpha);
        const std::size_t n = std::min({b.x.size(), b.lo.size(), b.hi.size()});
        std::vector<double> px, py;
        std::size_t i = 0;
        while (i < n) {
            while (i < n && !(std::isfinite(b.x[i]) && std::isfinite(b.lo[i]) && std::isfinite(b.hi[i]))) ++i;
            const std::size_t a = i;
            while (i < n && std::isfinite(b.x[i]) && std::isfinite(b.lo[i]) && std::isfinite(b.hi[i])) ++i;
            if (i - a < 2) continue;
            px.clear();
            py.clear();
            for (std::size_t k = a; k < i; ++k) px.push_back(b.x[k]), py.push_back(b.hi[k]);
            for (std::size_t k = i; k-- > a;) px.push_back(b.x[k]), py.push_back(b.lo[k]);
            pls.fill(static_cast<PLINT>(px.size()), px.data(), py.data());
        }
    }
    for (const auto& l : p.lines) {
        set_colour(pls, l.colour);
        pls.width(l.width);
        pls.lsty(l.dashed ? 2 : 1);
        for_each_run(l.x, l.y, [&](std::size_t a, std::size_t b) {
            if (b - a >= 2) pls.line(static_cast<PLINT>(b - a), l.x.data() + a, l.y.data() + a);
        });
    }
    pls.lsty(1);
    pls.width(1.0);
    // Event labels go in two rows along the bottom: a label closer to the previous one in its row
    // than about its own width moves to the other row (a foot strike and the other foot's foot off
    // are often a tenth of a second apart).
    double row_end[2] = {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    for (const auto& m : p.markers) {
        if (!std::isfinite(m.x) || m.x < xmin || m.x > xmax) continue;
        set_colour(pls, m.colour);
        pls.lsty(m.dashed ? 3 : 1);
        pls.join(m.x, ymin, m.x, ymax);
        pls.lsty(1);
        if (!m.label.empty()) {
            // Horizontal, centred on its line, in the band kept free along the bottom.
            const double half = 0.008 * (xmax - xmin) * static_cast<double>(m.label.size());
            const int row = m.x - half > row_end[0] ? 0 : m.x - half > row_end[1] ? 1 : 0;
            row_end[row] = m.x + half;
            pls.schr(0, 0.7);
            pls.ptex(m.x, ymin + (0.025 + 0.055 * row) * (ymax - ymin), 1.0, 0.0, 0.5, plplot_escape(m.label).c_str());
            pls.schr(0, 0.8);
        }
    }
    // A hand-made legend along the top (pllegend's 30-argument call buys nothing here).
    if (p.legend) {
        std::vector<std::pair<Rgb, std::pair<bool, std::string>>> entries;
        for (const auto& l : p.lines)
            if (!l.label.empty()) entries.push_back({l.colour, {l.dashed, l.label}});
        for (const auto& b : p.bands)
            if (!b.label.empty()) entries.push_back({b.colour, {false, b.label}});
        const double w = (xmax - xmin) / static_cast<double>(std::max<std::size_t>(entries.size(), 1));
        const double y = ymax - 0.05 * (ymax - ymin);
        pls.schr(0, 0.65);
        for (std::size_t i = 0; i < entries.size(); ++i) {
            const double x0 = xmin + w * static_cast<double>(i) + 0.02 * (xmax - xmin);
            set_colour(pls, entries[i].first);
            pls.width(2.0);
            pls.lsty(entries[i].second.first ? 2 : 1);
            pls.join(x0, y, x0 + 0.06 * (xmax - xmin), y);
            pls.lsty(1);
            pls.width(1.0);
            pls.col0(1);
            pls.ptex(x0 + 0.075 * (xmax - xmin), y, 1.0, 0.0, 0.0, plplot_escape(entries[i].second.second).c_str());
        }
        pls.schr(0, 0.8);
    }
}

}  // namespace

void render_figure(const Figure& fig, const std::filesystem::path& path) {
    const std::string ext = path.extension().string();
    std::string dev;
    if (ext == ".png" || ext == ".PNG") dev = "pngcairo";
    else if (ext == ".svg" || ext == ".SVG") dev = "svgcairo";
    else if (ext == ".pdf" || ext == ".PDF") dev = "pdfcairo";
    else throw Error(path.string(), "unknown figure format (use .png, .svg or .pdf)");
    if (fig.rows == 0 || fig.cols == 0) throw Error(path.string(), "figure has no panel grid");

    std::lock_guard<std::mutex> lock(plplot_mutex());
    if (!driver_available(dev))
        throw Error(path.string(), fmt::format("PLplot driver '{}' is not installed (Debian package plplot-driver-cairo)", dev));
    const std::filesystem::path tmp = path.string() + ".tmp-plot" + ext;
    {
        plstream pls;
        pls.sdev(dev.c_str());
        pls.sfnam(tmp.string().c_str());
        pls.spage(0, 0, fig.width_px, fig.height_px, 0, 0);
        pls.scol0(0, 255, 255, 255);  // background: white, set before init
        pls.scol0(1, 0, 0, 0);        // axes and text: black
        pls.ssub(static_cast<PLINT>(fig.cols), static_cast<PLINT>(fig.rows));
        pls.setopt("quiet", "");
        pls.init();
        pls.schr(0, 0.8);
        for (std::size_t i = 0; i < fig.rows * fig.cols; ++i) {
            if (i < fig.panels.size()) {
                // The figure title heads the first panel (PLplot subpages have no common title area).
                if (i == 0 && !fig.title.empty()) {
                    Panel first = fig.panels[0];
                    first.title = fig.title + (first.title.empty() ? "" : ": " + first.title);
                    draw_panel(pls, first);
                } else {
                    draw_panel(pls, fig.panels[i]);
                }
            } else {
                pls.adv(0);
            }
        }
    }  // the destructor ends the stream and closes the file
    std::error_code ec;
    if (!std::filesystem::exists(tmp, ec) || std::filesystem::file_size(tmp, ec) == 0) {
        std::filesystem::remove(tmp, ec);
        throw Error(path.string(), "PLplot wrote no figure");
    }
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        throw Error(path.string(), "cannot write the figure: " + ec.message());
    }
}

void plot_angles(const JointAngles& a, const std::filesystem::path& path, const std::string& title) {
    Figure fig;
    fig.rows = 3;
    fig.cols = 1;
    fig.width_px = 1200;
    fig.height_px = 1400;
    fig.title = fmt::format("{} - {} ({})", title, a.markerset, to_string(a.convention));
    std::vector<double> t(a.frame_count);
    for (std::size_t f = 0; f < a.frame_count; ++f) t[f] = a.time_s(f);
    const Rgb left{200, 40, 40}, right{30, 90, 200};
    for (const char* joint : {"Hip", "Knee", "Ankle"}) {
        Panel p;
        p.title = joint;
        p.x_label = "time (s)";
        p.y_label = fmt::format("{} angle (°)", joint);
        for (const char* side : {"L", "R"}) {
            const std::string name = std::string(side) + joint;
            if (auto i = a.find(name)) {
                LineSeries s{t, a.values_deg[*i], side[0] == 'L' ? left : right, side[0] == 'R', 1.5, name};
                p.lines.push_back(std::move(s));
            }
        }
        fig.panels.push_back(std::move(p));
    }
    // Extra angles of a user marker set: one more panel with all of them.
    Panel extra;
    extra.title = "other angles";
    extra.x_label = "time (s)";
    extra.y_label = "angle (°)";
    for (std::size_t i = 0; i < a.names.size(); ++i) {
        const std::string& nm = a.names[i];
        bool std_name = false;
        for (const char* s : {"LHip", "LKnee", "LAnkle", "RHip", "RKnee", "RAnkle"}) std_name |= nm == s;
        if (!std_name) extra.lines.push_back(LineSeries{t, a.values_deg[i], Rgb{static_cast<unsigned char>(40 * (i % 6)), 140, 60}, false, 1.5, nm});
    }
    if (!extra.lines.empty()) {
        fig.rows = 4;
        fig.panels.push_back(std::move(extra));
    }
    render_figure(fig, path);
}

}  // namespace gaitcmp
