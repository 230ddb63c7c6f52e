#pragma once
// Helpers shared by the files of src/gait (private to the layer).
#include <string>
#include <string_view>
#include <vector>

#include "gaitcmp/events.hpp"

namespace gaitcmp::gait_detail {

// Lower case, letters and digits only: "Foot Strike", "foot_strike" and "FOOT-STRIKE" compare equal.
std::string squash(std::string_view s);

// The median (mean of the middle two for an even count); NaN when empty. Sorts v in place (a by-value
// copy trips GCC 12's -Wfree-nonheap-object false positive).
double median(std::vector<double>& v);

// A foot's length as its markers give it: the median heel-to-toe marker distance over the frames
// with both (file units); NaN when no frame has both.
double foot_length(const Trial& t, std::size_t heel, std::size_t toe);

// Sorts by frame, then left before right, then foot strike before foot off.
void sort_events(std::vector<GaitEvent>& events);

// The labels of one side's landmark, for Trial::find_preferred_marker: each body ("HEE", "HEEL") after the side
// letter or word, joined directly or by a blank, '_', '-' or '.': "LHEE", "L HEEL", "Left_Heel", ...
// (Trial::find_marker already ignores case and subject prefixes).
std::vector<std::string> side_labels(Side side, const std::vector<std::string_view>& bodies);

// Spellings of the heel landmark (after the side prefix).
inline const std::vector<std::string_view> kHeelBodies{"HEE", "HEEL", "HEL"};
// Spellings of the forefoot landmark: Plug-in Gait's toe marker sits on the second metatarsal head,
// other sets call it a metatarsal marker ("r met" in the c3d.org-style lowercase sets).
inline const std::vector<std::string_view> kToeBodies{"TOE", "MET", "MT2", "META", "MH2"};

}  // namespace gaitcmp::gait_detail
