#pragma once
// Shared by compare.cpp and sets.cpp: the comparison of two sets of recordings (the two-file form is
// the case of one recording each), and the GPS of both conditions.
#include <span>

#include "gaitcmp/compare.hpp"

namespace gaitcmp {

Comparison compare_sets(std::span<const Recording* const> a, std::span<const Recording* const> b,
                        const CompareOptions& options);
// Sets cmp.gps (or cmp.gps_notes) from cmp.options.normative and the joints' cycles.
void add_gps(Comparison& cmp);
// One warning per cycle with frames without a value in some variables (JointComparison::
// incomplete_cycles), naming its file, frames and variables and what leaves them out: for `sets`,
// SPM (and the GPS) take whole cycles; for two recordings, the differences and metrics leave those
// frames out (and the GPS, with normative data, the cycle).
void warn_incomplete_cycles(Comparison& cmp, bool sets);

}  // namespace gaitcmp
