#pragma once
// Signal helpers of the event detectors (private to src/gait).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace gaitcmp::gait_detail {

// Zero-lag low-pass: the kinematics layer's 2nd-order Butterworth run forwards then backwards
// (gaitcmp/filters.hpp: butterworth_lowpass, filtfilt), so the phase cancels and event timing is not
// shifted. The cutoff is raised by 1/0.802 so that the two passes together have their -3 dB point at
// cutoff_hz (Winter, "Biomechanics and Motor Control of Human Movement", 4th ed., section 3.4.4.3).
// Does nothing when the raised cutoff is not below 0.45 x the sampling rate.
void lowpass_zero_lag(std::span<double> x, double cutoff_hz, double rate_hz);

struct Peak {
    std::size_t index = 0;  // frame index
    double value = 0.0;
    double prominence = 0.0;
};

// Local maxima of x inside the valid runs, never at a run's first or last sample (a maximum there is
// an edge of the data, not a turning point of the movement). Prominence as in topography (and SciPy's
// find_peaks): the height of the peak above the higher of the lowest points on either side before
// the signal rises above the peak again or the run ends; a side that reaches the run's end without
// rising above the peak is ignored (the data stops, not the movement). When both sides reach the
// run's ends, the deeper side counts if the shallower one falls by at least min_edge_drop; if it does
// not, a side that rises again by at least min_edge_drop beyond its lowest point (a known valley)
// counts as though a higher peak bounded it. Peaks with prominence below min_prominence are dropped; then, strongest prominence first, a peak closer than min_distance
// frames to one already kept is dropped. Returned in time order.
// When `eligible` is not empty, peaks at samples where it is 0 are dropped before the distance rule
// (their prominence still shapes the others').
std::vector<Peak> find_peaks(std::span<const double> x, std::span<const std::uint8_t> valid, double min_prominence,
                             std::size_t min_distance, double min_edge_drop,
                             std::span<const std::uint8_t> eligible = {});

// The 5th-95th percentile range of the valid samples (0 when there are none): the signal's typical
// excursion, robust to a few outliers.
double robust_range(std::span<const double> x, std::span<const std::uint8_t> valid);

}  // namespace gaitcmp::gait_detail
