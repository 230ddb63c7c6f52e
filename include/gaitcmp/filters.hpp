#pragma once
// Marker-trajectory processing before the angles: gap filling by cubic spline and the zero-lag
// Butterworth low-pass filter of biomechanics (Winter, "Biomechanics and Motor Control of Human
// Movement", 4th ed., section 3.4.4).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace gaitcmp {

// A second-order IIR section, y[n] = b0 x[n] + b1 x[n-1] + b2 x[n-2] - a1 y[n-1] - a2 y[n-2].
struct Biquad {
    double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
};

// Second-order Butterworth low-pass by the bilinear transform with frequency pre-warping, so the
// digital filter is -3 dB exactly at cutoff_hz (Oppenheim & Schafer, "Discrete-Time Signal
// Processing", 3rd ed., section 7.2). Boost has no IIR design, so it is written here: it is three
// lines of algebra. Throws gaitcmp::Error unless 0 < cutoff_hz < rate_hz / 2.
Biquad butterworth_lowpass(double cutoff_hz, double rate_hz);

// Runs the section forward then backward over the samples (zero phase lag; the magnitude response
// is squared, so 4th order effective and -6 dB at the cutoff). The ends are padded by odd
// reflection and the filter starts in its steady state, as scipy.signal.filtfilt does, so a
// constant or a straight line passes unchanged.
void filtfilt(const Biquad& section, std::span<double> samples);

struct GapFill {
    std::size_t frames_filled = 0;
    std::size_t gaps_filled = 0;
    std::size_t gaps_left = 0;  // gaps not filled, the sum of the four below:
    std::size_t too_long = 0;    // longer than the limit
    std::size_t at_end = 0;      // at a trial end (nothing on one side to interpolate from)
    std::size_t no_context = 0;  // fewer than 2 valid samples next to it on a side
    std::size_t never_seen = 0;  // the marker has no valid sample at all
};

// Fills invalid runs of at most max_gap_frames frames between valid samples of one marker
// (xyz: frames x 3 interleaved, as Trial stores a marker) with a modified-Akima cubic spline
// (boost::math::interpolators::makima) through up to 8 valid samples on each side. Runs at the ends
// of the trial, longer runs and runs with fewer than 2 valid samples on a side stay invalid.
GapFill fill_gaps(std::span<float> xyz, std::span<std::uint8_t> valid, int max_gap_frames);
// A marker's samples copied, with their gaps filled (fill_gaps), and what was filled: for code that
// reads a trial it must not change (the angles, the Plug-in Gait model).
struct FilledSamples {
    std::vector<float> xyz;
    std::vector<std::uint8_t> valid;
    GapFill fill;
};
FilledSamples filled_copy(std::span<const float> xyz, std::span<const std::uint8_t> valid, int max_gap_frames);

// The largest max_gap_frames the command line and the Python module take (--max-gap, max_gap=).
inline constexpr int kMaxGapFramesLimit = 100000;

// Low-pass filters each coordinate of a marker over each run of valid samples separately (an
// invalid sample is never read). Runs shorter than 4 samples are left as they are.
void lowpass_marker(std::span<float> xyz, std::span<const std::uint8_t> valid, const Biquad& section);

}  // namespace gaitcmp
