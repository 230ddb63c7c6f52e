#pragma once
// The geometric pieces of Plug-in Gait: segment frames, the chord function and the YXZ Euler
// decomposition. Internal to src/model.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>

namespace gaitcmp::pig {

using Vec3 = Eigen::Vector3d;
// A segment's orientation: columns are its X (anterior), Y (left) and Z (proximal / up) unit axes in
// lab coordinates (Kadaba 1990; the Plug-in Gait guide keeps the same directions for both sides).
using Axes = Eigen::Matrix3d;

// v / |v| with one division (Eigen's normalized() divides each component).
inline Vec3 unit(const Vec3& v) { return v * (1.0 / std::sqrt(v.squaredNorm())); }

inline Axes axes_from(const Vec3& x, const Vec3& y, const Vec3& z) {
    Axes a;
    a.col(0) = x;
    a.col(1) = y;
    a.col(2) = z;
    return a;
}

// The frame whose Z is along `z` and whose Y is `y_hint` made perpendicular to Z (Gram-Schmidt);
// X = Y x Z completes a right-handed frame.
inline Axes frame_zy(const Vec3& z_dir, const Vec3& y_hint) {
    const Vec3 z = unit(z_dir);
    const Vec3 y = unit(y_hint - y_hint.dot(z) * z);
    return axes_from(y.cross(z), y, z);
}

// The Plug-in Gait chord function (PiG guide, "Chord function"; Davis 1991 for the knee and ankle):
// the joint centre J lies in the plane of the wand marker `wand`, the proximal joint centre
// `proximal` and the joint marker `marker`, at `delta` (half the joint width plus the marker
// radius) from the marker, with (J - marker) perpendicular to (proximal - J). J is on the circle of
// diameter marker-proximal (Thales), reached by turning (proximal - marker) by 2 acos(delta / |d|)
// about the plane's normal. NaN when delta exceeds the marker-to-proximal distance.
inline Vec3 chord(const Vec3& wand, const Vec3& proximal, const Vec3& marker, double delta) {
    const Vec3 v2 = proximal - marker;
    const Vec3 n = unit((wand - marker).cross(v2));
    const double c = delta / v2.norm();  // cos(theta)
    // cos(2 theta), sin(2 theta) without trigonometric calls.
    const double cos2 = 2.0 * c * c - 1.0;
    const double sin2 = 2.0 * c * std::sqrt(1.0 - c * c);  // NaN when c > 1
    // Rodrigues' rotation of v2 about n (n is perpendicular to v2, so r keeps |v2|): from the
    // circle's centre, half of it reaches the circle.
    const Vec3 r = v2 * cos2 + n.cross(v2) * sin2;
    return 0.5 * (proximal + marker + r);
}

// The YXZ Euler angles (radians) of the distal frame in the proximal one, R = P^T D = Ry(a) Rx(b)
// Rz(c): a about Y (the flexion axis), b about the floating X, c about the distal Z (Kadaba 1990's
// flexion, ab/adduction, rotation order; PiG guide, "Angle definitions").
struct Euler {
    double a, b, c;
};
inline Euler yxz(const Axes& p, const Axes& d) {
    const double r02 = p.col(0).dot(d.col(2));
    const double r22 = p.col(2).dot(d.col(2));
    const double r12 = p.col(1).dot(d.col(2));
    const double r10 = p.col(1).dot(d.col(0));
    const double r11 = p.col(1).dot(d.col(1));
    return {std::atan2(r02, r22), std::atan2(-r12, std::sqrt(r02 * r02 + r22 * r22)), std::atan2(r10, r11)};
}

}  // namespace gaitcmp::pig
