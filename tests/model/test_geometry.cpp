// The Plug-in Gait geometry on its own, against analytic truth: the chord function's defining
// properties, and the YXZ Euler angles of rotations built from known angles.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "../../src/model/geometry.hpp"

namespace gaitcmp::pig {
namespace {

TEST(PigGeometry, ChordCentreIsCoplanarAtDeltaAndAtARightAngle) {
    std::mt19937 rng(20261216);
    std::uniform_real_distribution<double> u(-400.0, 400.0);
    for (int i = 0; i < 1000; ++i) {
        const Vec3 wand(u(rng), u(rng), u(rng)), proximal(u(rng), u(rng), u(rng) + 800.0), marker(u(rng), u(rng), u(rng));
        const double dist = (proximal - marker).norm();
        const double delta = 0.05 * dist + 0.9 * dist * std::abs(std::sin(i * 0.37));
        const Vec3 j = chord(wand, proximal, marker, delta);
        EXPECT_NEAR((j - marker).norm(), delta, 1e-9 * dist) << i;
        EXPECT_NEAR((j - marker).dot(proximal - j), 0.0, 1e-9 * dist * dist) << i;  // right angle at J
        const Vec3 n = (wand - marker).cross(proximal - marker).normalized();
        EXPECT_NEAR((j - marker).dot(n), 0.0, 1e-9 * dist) << i;  // in the plane of the three points
        // J and the wand are on opposite sides of the marker-proximal line (the knee centre lies medial
        // of the KNE-HJC line, the thigh wand lateral of it), whichever side the wand is on.
        const Vec3 line = proximal - marker;
        EXPECT_LT(line.cross(wand - marker).dot(line.cross(j - marker)), 0.0) << i;
    }
    // No solution when the offset exceeds the marker-to-proximal distance: NaN, never a value.
    EXPECT_FALSE(chord(Vec3(1, 0, 0), Vec3(0, 0, 10), Vec3::Zero(), 11.0).allFinite());
}

// With a rotation offset the centre stays on the chord's circle (at delta from the marker, at a
// right angle seen from the proximal centre) and the planes through the bone axis that hold the
// wand and the marker are beta apart, in chord_beta's sense; beta 0 is the plain chord. The
// segments are a limb's: the proximal centre 350-450 mm from the marker, the wand 60-150 mm off the
// axis, delta 40-70 mm, offsets up to 34 deg.
TEST(PigGeometry, ChordWithARotationOffsetTurnsTheCentreOnItsCircleByThatAngle) {
    std::mt19937 rng(20261218);
    std::uniform_real_distribution<double> u(-1.0, 1.0), len(350.0, 450.0), off(60.0, 150.0), along(50.0, 250.0),
        half(40.0, 70.0), b(-0.6, 0.6);
    for (int i = 0; i < 1000; ++i) {
        const Vec3 marker(400 * u(rng), 400 * u(rng), 400 * u(rng));
        const Vec3 axis = Vec3(u(rng), u(rng), u(rng) + 2.0).normalized();
        const Vec3 side = axis.cross(Vec3(u(rng), u(rng), u(rng))).normalized();
        const Vec3 proximal = marker + len(rng) * axis, wand = marker + along(rng) * axis + off(rng) * side;
        const double delta = half(rng), beta = b(rng), dist = (proximal - marker).norm();
        const Vec3 j = chord(wand, proximal, marker, delta, beta);
        ASSERT_TRUE(j.allFinite()) << i;
        EXPECT_NEAR((j - marker).norm(), delta, 1e-9 * dist) << i;
        EXPECT_NEAR((j - marker).dot(proximal - j), 0.0, 1e-9 * dist * dist) << i;
        EXPECT_NEAR(chord_beta(j, wand, proximal, marker), beta, 1e-9) << i;
        const Vec3 j0 = chord(wand, proximal, marker, delta);
        EXPECT_NEAR(chord_beta(j0, wand, proximal, marker), 0.0, 1e-9) << i;
        EXPECT_EQ(chord(wand, proximal, marker, delta, 0.0), j0) << i;
    }
    // A wand 41 mm off a 1.1 m axis with a 204 mm offset reaches 0.22 rad at most: no centre, NaN.
    const Vec3 marker = Vec3::Zero(), proximal(0, 0, 1098.35), wand(41.46, 0, 86.34);
    EXPECT_TRUE(chord(wand, proximal, marker, 203.6, 0.2).allFinite());
    EXPECT_FALSE(chord(wand, proximal, marker, 203.6, 0.566).allFinite());
    // The offset is an angle: a whole turn more is the same offset; not finite is no centre.
    const Vec3 limb_marker = Vec3::Zero(), limb_proximal(0, 0, 400), limb_wand(80, 0, 150);
    const Vec3 once = chord(limb_wand, limb_proximal, limb_marker, 55.0, 0.3);
    EXPECT_LT((chord(limb_wand, limb_proximal, limb_marker, 55.0, 0.3 + 2 * std::numbers::pi) - once).norm(), 1e-9);
    EXPECT_LT((chord(limb_wand, limb_proximal, limb_marker, 55.0, 0.3 - 4 * std::numbers::pi) - once).norm(), 1e-9);
    EXPECT_FALSE(chord(limb_wand, limb_proximal, limb_marker, 55.0, std::nan("")).allFinite());
    EXPECT_FALSE(chord(limb_wand, limb_proximal, limb_marker, 55.0, INFINITY).allFinite());
}

Eigen::Matrix3d rot(int axis, double a) {
    return Eigen::AngleAxisd(a, axis == 0 ? Vec3::UnitX() : axis == 1 ? Vec3::UnitY() : Vec3::UnitZ()).toRotationMatrix();
}

TEST(PigGeometry, YxzRecoversTheAnglesOfAKnownRotation) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> ua(-3.0, 3.0), ub(-1.5, 1.5);
    for (int i = 0; i < 1000; ++i) {
        const double a = ua(rng), b = ub(rng), c = ua(rng);
        const Axes p = rot(2, ua(rng)) * rot(0, ub(rng)) * rot(1, ua(rng));  // any proximal frame
        const Axes d = p * (rot(1, a) * rot(0, b) * rot(2, c));
        const Euler e = yxz(p, d);
        EXPECT_NEAR(e.a, a, 1e-9);
        EXPECT_NEAR(e.b, b, 1e-9);
        EXPECT_NEAR(e.c, c, 1e-9);
    }
}

TEST(PigGeometry, FrameZyIsRightHandedWithZAlongTheGivenAxis) {
    const Axes f = frame_zy(Vec3(0, 0, 5), Vec3(0.3, 2, 1));
    EXPECT_NEAR((f.transpose() * f - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(f.determinant(), 1.0, 1e-12);
    EXPECT_NEAR((f.col(2) - Vec3::UnitZ()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(f.col(1).dot(Vec3(0.3, 2, 0).normalized()), 1.0, 1e-12);
}

}  // namespace
}  // namespace gaitcmp::pig
