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

}  // namespace gaitcmp
