#pragma once
// Helpers shared by the files of src/gait (private to the layer).
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gaitcmp/events.hpp"

namespace gaitcmp::gait_detail {

// Lower case, letters and digits only: "Foot Strike", "foot_strike" and "FOOT-STRIKE" compare equal.
std::string squash(std::string_view s);

// The median (mean of the middle two for an even count; Boost.Math's); NaN when empty. Reorders v
// in place (a by-value copy trips GCC 12's -Wfree-nonheap-object false positive).
double median(std::vector<double>& v);

// The median of the values of `samples` (key, value) over its lowest tenth by key (the frames where
// a marker is lowest: its foot on the floor); `fallback` with fewer than 10 samples. Reorders
// samples in place.
double median_where_lowest(std::vector<std::pair<double, double>>& samples, double fallback);

// A foot's length as its markers give it: the median heel-to-toe marker distance over the frames
// with both (file units); NaN when no frame has both.
double foot_length(const Trial& t, std::size_t heel, std::size_t toe);

// A marker's samples (frames x 3, file units) with its gaps of at most max_gap_s filled by cubic
// spline (fill_gaps), as the kinematic detector reads them (DetectionOptions::max_gap_s).
struct FilledMarker {
    std::vector<float> xyz;
    std::vector<std::uint8_t> valid;
    std::size_t gaps_filled = 0, frames_filled = 0;
    int max_gap_frames = 0;
};
FilledMarker short_gaps_filled(const Trial& t, std::size_t marker, double max_gap_s);

// Sorts by frame, then left before right, then foot strike before foot off.
void sort_events(std::vector<GaitEvent>& events);


}  // namespace gaitcmp::gait_detail
