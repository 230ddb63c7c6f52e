// The helen-hayes preset on the shared Helen Hayes walking trial (others/Gait.c3d): properties known
// from normal walking, not numbers read off the program.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "gaitcmp/angles.hpp"
#include "gaitcmp/c3d.hpp"
#include "gaitcmp/markerset.hpp"
#include "test_support.hpp"

namespace gaitcmp {
namespace {

struct Stats {
    double mean = 0, min = 1e9, max = -1e9;
    std::size_t n = 0;
};

Stats stats(const std::vector<double>& v) {
    Stats s;
    for (double x : v) {
        if (std::isnan(x)) continue;
        s.mean += x;
        s.min = std::min(s.min, x);
        s.max = std::max(s.max, x);
        ++s.n;
    }
    if (s.n) s.mean /= static_cast<double>(s.n);
    return s;
}

// Gait.c3d repeats RKNE/RANK/LKNE/LANK (lateral then medial markers); the preset must use the lateral
// ones (the first), which sit further from the body's midline.
TEST(HelenHayes, UsesTheLateralOfTheRepeatedKneeMarkers) {
    GAITCMP_REQUIRE_SHARED(path, "others/Gait.c3d");
    const Trial t = read_c3d(path);
    const auto first = *t.find_marker("RKNE");
    std::size_t second = first;
    for (std::size_t i = first + 1; i < t.point_count(); ++i)
        if (t.point_labels[i] == "RKNE") second = i;
    ASSERT_NE(first, second) << "the file repeats RKNE";
    const auto sacrum = t.marker("VSAC");
    std::size_t compared = 0;
    for (std::size_t f = 0; f < t.frame_count; ++f) {
        if (!t.marker(first).is_valid(f) || !t.marker(second).is_valid(f) || !sacrum.is_valid(f)) continue;
        const auto e = static_cast<Eigen::Index>(f);
        // The lab's y axis is lateral in this trial (walking along x): distance from the sacrum's y.
        EXPECT_GT(std::fabs(t.marker(first).xyz(1, e) - sacrum.xyz(1, e)), std::fabs(t.marker(second).xyz(1, e) - sacrum.xyz(1, e)));
        ++compared;
    }
    EXPECT_GT(compared, 50u);
}

// Walking is symmetric in a healthy subject: left and right hip, knee and ankle have similar means
// and ranges; the knee nears extension (interior > 160°) in stance and flexes past 40° (interior
// < 140°) in swing; the hip (pelvis vs thigh, ~90° with a vertical thigh) and ankle (~90° at
// neutral) stay within ±30° of 90°.
TEST(HelenHayes, AnglesAreSymmetricAndPhysiologicalOnGaitTrial) {
    GAITCMP_REQUIRE_SHARED(path, "others/Gait.c3d");
    const Trial t = read_c3d(path);
    const JointAngles a = compute_joint_angles(t, load_markerset("helen-hayes"));
    auto get = [&](const char* n) { return stats(a.values_deg[*a.find(n)]); };
    for (const char* joint : {"Hip", "Knee", "Ankle"}) {
        SCOPED_TRACE(joint);
        const Stats l = get((std::string("L") + joint).c_str()), r = get((std::string("R") + joint).c_str());
        ASSERT_GT(l.n, 100u);
        ASSERT_GT(r.n, 100u);
        EXPECT_NEAR(l.mean, r.mean, 5.0);
        EXPECT_NEAR(l.max - l.min, r.max - r.min, 10.0);
        if (std::string(joint) == "Knee") {
            EXPECT_GT(l.max, 160.0);
            EXPECT_LT(l.min, 140.0);
            EXPECT_GT(r.max, 160.0);
            EXPECT_LT(r.min, 140.0);
        } else {
            for (const Stats& s : {l, r}) {
                EXPECT_GT(s.min, 60.0);
                EXPECT_LT(s.max, 120.0);
            }
        }
    }
}

}  // namespace
}  // namespace gaitcmp
