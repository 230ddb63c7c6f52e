#pragma once
// Figures over PLplot: a grid of panels with line series, shaded bands and
// vertical marker lines, rendered to .png (pngcairo), .svg (svgcairo) or .pdf (pdfcairo) chosen by
// the extension. The file appears complete or not at all. PLplot is not thread-safe: every render
// holds one process-wide mutex.
#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace gaitcmp {

struct Rgb {
    unsigned char r = 0, g = 0, b = 0;
};

struct LineSeries {
    std::vector<double> x, y;  // NaN in y (or x) breaks the line
    Rgb colour{31, 119, 180};
    bool dashed = false;
    double width = 1.5;
    std::string label;  // legend entry; empty = not in the legend
};

struct Band {
    std::vector<double> x, lo, hi;  // NaN breaks the band
    Rgb colour{31, 119, 180};
    double alpha = 0.25;
    std::string label;
};

struct MarkerLine {
    double x = 0.0;
    Rgb colour{120, 120, 120};
    std::string label;  // written at the top of the line
    bool dashed = true;
};

struct Panel {
    std::string title, x_label, y_label;
    std::vector<Band> bands;        // drawn first
    std::vector<LineSeries> lines;  // then the lines
    std::vector<MarkerLine> markers;
    bool legend = true;
    // Named positions along x (a bar chart's categories): written under the axis instead of numbers.
    std::vector<std::pair<double, std::string>> x_ticks;
};

struct Figure {
    std::size_t rows = 1, cols = 1;
    std::vector<Panel> panels;  // row-major, rows * cols (missing panels are left blank)
    int width_px = 1400, height_px = 1000;
    std::string title;  // optional figure title above the grid
};

// Renders to `path` (.png, .svg or .pdf). Throws gaitcmp::Error when the extension is unknown, the
// PLplot driver is missing, or the file cannot be written.
void render_figure(const Figure& figure, const std::filesystem::path& path);
// Whether a figure can be written at `path`: its extension is .png, .svg or .pdf (either case).
bool is_figure_path(const std::filesystem::path& path);

struct JointAngles;
// The whole-trial angle curves as the paper's Fig. 2: one panel per joint (hip, knee, ankle), left
// and right overlaid, angle against time.
void plot_angles(const JointAngles& angles, const std::filesystem::path& path, const std::string& title);

}  // namespace gaitcmp
