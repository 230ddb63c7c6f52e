#pragma once
// Comparing two gait recordings (Skublewska-Paszowska & Smołka 2014, "A method for human gait
// comparison", section 3): both steps are shifted to t = 0, the shorter step's sample times are
// scaled by k = t1 / t2 and it is resampled at the longer step's sample times (eqs. 4-5); or, as in
// clinical practice, both cycles are normalised to 0-100 % in 101 points. Then per-joint metrics,
// the coefficient of multiple correlation (Kadaba et al. 1989) and a ranking with a conclusion.
//
// The core takes plain inputs (angle curves with their rate and first frame, cycle frame ranges), so
// it can be tested without files; `prepare_recording` builds those inputs from a Trial.
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gaitcmp/angles.hpp"
#include "gaitcmp/events.hpp"

namespace gaitcmp {

struct MarkerSet;
struct Trial;

enum class TimeMode { Scale, Normalize };
std::string_view to_string(TimeMode m) noexcept;

// ---------------------------------------------------------------------------------------------
// Alignment maths (paper eqs. 4-5)

// k = t1 / t2: the factor that stretches the shorter step (duration t2) onto the longer (t1).
double scale_factor(double longer_duration_s, double shorter_duration_s);

// Interpolates a curve sampled at t_i = i / rate_hz (the paper's t_i = i / f, 0 at the first sample)
// at the times `at_s`, with Boost.Math's modified Akima interpolator over the finite samples.
// A result is NaN outside [0, t_last], or when a sample next to it is NaN, or with fewer than
// 4 finite samples. At a sample time the result is that sample exactly.
std::vector<double> resample_curve(std::span<const double> values_deg, double rate_hz,
                                   std::span<const double> at_s);

// One joint's curves from A and B on a common grid.
struct AlignedCurves {
    std::vector<double> time_s;   // scale: t_i = i / f of the reference (longer) step; normalize: empty
    std::vector<double> percent;  // position in the cycle, 0-100, for every sample
    std::vector<double> a_deg, b_deg;
    char reference = 'A';     // the recording whose step is the longer one (its samples are exact)
    double k = 1.0;           // t_longer / t_shorter (1 with normalize, or with several cycles: see k_a/k_b)
    double reference_rate_hz = 0.0;
};

// Aligns one cycle of A with one cycle of B (each a vector of samples at its rate, first sample at
// the foot strike, last at the next foot strike).
AlignedCurves align_cycles(std::span<const double> a_deg, double rate_a_hz, std::span<const double> b_deg,
                           double rate_b_hz, TimeMode mode);

// 101-point time normalisation of one cycle (0, 1, ..., 100 %).
std::vector<double> normalize_cycle(std::span<const double> values_deg, double rate_hz);

// ---------------------------------------------------------------------------------------------
// Metrics over two aligned curves (pairs with a NaN are left out)

struct JointMetrics {
    std::size_t samples = 0;            // finite pairs compared
    double mean_abs_diff_deg = 0.0;     // mean |A - B|
    double max_abs_diff_deg = 0.0;      // max |A - B| ...
    double max_abs_diff_at_pct = 0.0;   // ... and where it occurs, % of the cycle
    double rmsd_deg = 0.0;              // sqrt(mean (A - B)^2)
    double mean_signed_diff_deg = 0.0;  // mean (A - B): the offset of A over B
    double pearson_r = 0.0;             // NaN when a curve is constant
    double rom_a_deg = 0.0, rom_b_deg = 0.0;  // max - min over the aligned cycle
    double rom_diff_deg = 0.0;                // rom_a - rom_b
    // --cycle all only (NaN otherwise)
    double cmc = 0.0;                   // Kadaba CMC between recordings (all cycles of A and B pooled)
    double cmc_within_a = 0.0, cmc_within_b = 0.0;
    double mean_sd_a_deg = 0.0, mean_sd_b_deg = 0.0;  // mean over the cycle of the SD across cycles
};

// Every field from the two curves; `percent` gives the position of each sample. Fields are NaN when
// no pair is finite. The CMC fields are set to NaN (see kadaba_cmc).
JointMetrics curve_metrics(std::span<const double> a_deg, std::span<const double> b_deg,
                           std::span<const double> percent);

// Pearson's correlation coefficient over the finite pairs; NaN when undefined.
double pearson_r(std::span<const double> a, std::span<const double> b);

// The coefficient of multiple correlation of Kadaba et al. (1989), J Orthop Res 7:849-860, over N
// curves of T points each (time-normalised cycles):
//   CMC = sqrt(1 - [sum_n sum_t (Y_nt - Ybar_t)^2 / (T (N - 1))] / [sum_n sum_t (Y_nt - Ybar)^2 / (N T - 1)])
// Ybar_t is the mean over curves at point t and Ybar the grand mean. Over the cycles of one recording
// this is Kadaba's within-day CMC; over the cycles of A and B pooled, the between-day one. NaN when
// N < 2, when the curves are constant, or when the ratio exceeds 1 (Ferrari et al. 2010: the CMC is
// then a complex number and the curves are not similar).
double kadaba_cmc(std::span<const std::vector<double>> curves);
// Mean over the points of the sample standard deviation (n - 1) across curves; NaN when N < 2.
double mean_sd(std::span<const std::vector<double>> curves);

// ---------------------------------------------------------------------------------------------
// Recordings and the whole comparison

struct CycleRange {
    Side side = Side::Left;
    int start_frame = 0;  // C3D frame number (foot strike, or --range START)
    int end_frame = 0;    // C3D frame number (next foot strike of the same foot, or --range END)
    int frame_count() const { return end_frame - start_frame + 1; }
};

// One recording as the comparison needs it.
struct Recording {
    std::string file;
    JointAngles angles;             // whole-trial curves
    std::vector<GaitEvent> events;  // for the whole-trial plots; may be empty
    std::string events_source;
    std::vector<CycleRange> cycles;  // the chosen cycles (or the --range), both sides, in time order
    bool explicit_range = false;     // from --range-a/--range-b
    std::vector<std::string> warnings;

    std::vector<CycleRange> cycles_of(Side side) const;
};

struct TableRow {
    int offset_frames = 0;          // from the step start, in the reference (longer) step's frames
    double percent = 0.0;
    std::optional<double> frame_a;  // C3D frame number in A (fractional when A was resampled); none for means
    std::optional<double> frame_b;
    double angle_a_deg = 0.0, angle_b_deg = 0.0, abs_diff_deg = 0.0;
};

struct JointComparison {
    std::string name;  // as in the marker set, e.g. LKnee
    Side side = Side::Left;
    AlignedCurves aligned;  // of the single cycles, or of the per-recording mean curves with --cycle all
    std::vector<std::vector<double>> cycles_a_norm, cycles_b_norm;  // 101-point cycles (CMC, bands)
    std::vector<double> k_a, k_b;  // per cycle: t_reference / t_cycle (scale mode)
    JointMetrics metrics;
    std::vector<TableRow> table;
};

struct RankEntry {
    std::string joint;
    double mean_abs_diff_deg = 0.0;
};

struct CompareOptions {
    TimeMode time = TimeMode::Scale;
    int table_every_frames = 30;      // rows every N frames from the step start ...
    std::vector<int> table_offsets;   // ... or at these offsets (frames from the step start)
    std::optional<Side> only_side;    // --side left|right (both when empty)
};

struct Comparison {
    CompareOptions options;
    std::vector<JointComparison> joints;
    std::vector<RankEntry> ranking;  // most to least different (mean |A - B|); joints without data last
    std::string conclusion;
    std::vector<std::string> warnings;
    bool several_cycles = false;  // --cycle all (or more than one chosen cycle)
};

// The side a joint belongs to from its name: "L..." / "Left..." left, "R..." / "Right..." right;
// nullopt for joints without a side (they use the left cycles, else the right).
// "LKnee" -> "left knee"; other names unchanged.
std::string joint_display_name(std::string_view joint_name);

// Compares every joint A and B share. Throws gaitcmp::Error when the marker sets differ (different
// angle names), when a side has no cycle in one recording, or when a cycle lies outside the trial.
Comparison compare_recordings(const Recording& a, const Recording& b, const CompareOptions& options = {});

// "The left ankle differs most (mean 6.1°), the right hip least (1.2°)."
std::string make_conclusion(const std::vector<RankEntry>& ranking, const std::vector<JointComparison>& joints);

// ---------------------------------------------------------------------------------------------
// From a trial to a Recording (reading is the caller's: gaitcmp::read_c3d)

struct RecordingOptions {
    AngleOptions angles;
    EventOptions events;
    std::string cycle = "middle";     // middle|first|last|N|all, per side
    std::optional<std::pair<int, int>> range;  // explicit C3D frame range, replaces the cycles
    std::optional<Side> only_side;             // cycles of this side only (both when empty)
};

struct StageTimes {
    double angles_s = 0.0, events_s = 0.0;
};

// Joint angles, events and the chosen cycles of each side. Throws gaitcmp::Error naming the file when
// a side has no complete cycle or the range lies outside the trial.
Recording prepare_recording(const Trial& trial, const MarkerSet& markerset, const RecordingOptions& options,
                            StageTimes* times = nullptr);

// Parses "START:END" (C3D frame numbers, START < END). Throws gaitcmp::Error naming `what`.
std::pair<int, int> parse_frame_range(std::string_view text, const std::string& what);

}  // namespace gaitcmp
