#pragma once
// The geometric pieces of Plug-in Gait: segment frames, the chord function and the YXZ Euler
// decomposition. Internal to src/model.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>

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

// The angle, about the bone axis (proximal - j), from the plane through that axis holding `wand` to
// the one holding `marker`: 0 when the four points are coplanar as the chord function places them,
// positive when ((wand - j) x (marker - j)) . (proximal - j) > 0, both projected across the axis
// (the rotation offset of Vicon's chord function, as pyCGM2's chord measures it).
inline double chord_beta(const Vec3& j, const Vec3& wand, const Vec3& proximal, const Vec3& marker) {
    const Vec3 b = unit(proximal - j);
    const Vec3 pw = (wand - j) - (wand - j).dot(b) * b;
    const Vec3 pm = (marker - j) - (marker - j).dot(b) * b;
    return std::atan2(pw.cross(pm).dot(b), pw.dot(pm));
}

// The chord function with a rotation offset `beta` (radians; PiG's thigh and shank rotation offsets,
// which a knee alignment device or a misplaced wand calls for): the joint centre stays on the
// chord's circle (at `delta` from the marker, seen from the proximal centre at a right angle) and
// is turned about the marker-proximal axis until chord_beta is `beta`. The angle is not linear in
// the turn: it is solved by the secant method, and when that does not converge, by bisection
// between the plain chord and the first turn (in steps of 0.05 rad, up to half a turn) past `beta`.
// `beta` is taken modulo a full turn. NaN when no point of the circle makes that angle (a wand
// nearer the axis than the circle's radius limits it).
inline Vec3 chord(const Vec3& wand, const Vec3& proximal, const Vec3& marker, double delta, double beta) {
    const Vec3 j0 = chord(wand, proximal, marker, delta);
    beta = std::remainder(beta, 2 * std::numbers::pi);
    if (beta == 0.0 || !j0.allFinite() || !std::isfinite(beta)) return std::isfinite(beta) ? j0 : Vec3::Constant(std::nan(""));
    const Vec3 e = unit(proximal - marker);
    const Vec3 centre = marker + (j0 - marker).dot(e) * e;
    const Vec3 u = j0 - centre, w = e.cross(u);
    const auto at = [&](double phi) { return Vec3(centre + std::cos(phi) * u + std::sin(phi) * w); };
    const auto miss = [&](double phi) { return std::remainder(chord_beta(at(phi), wand, proximal, marker) - beta, 2 * std::numbers::pi); };
    constexpr double kTol = 1e-12;
    double x0 = 0.0, f0 = miss(x0), x1 = beta, f1 = miss(x1);
    for (int step = 0; step < 30 && std::abs(f1) > kTol && f1 != f0; ++step) {
        const double x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
        x0 = x1;
        f0 = f1;
        x1 = x2;
        f1 = miss(x1);
    }
    if (std::abs(f1) <= kTol && std::abs(x1) < std::numbers::pi) return at(x1);
    // Bracket: walk from the plain chord (miss = -beta) the way the angle grows towards beta.
    const double grow = (miss(1e-3) - miss(0.0)) * beta > 0 ? 1.0 : -1.0;
    double lo = 0.0, flo = miss(0.0);
    for (int k = 1; k <= 63; ++k) {  // 63 * 0.05 > pi
        const double phi = std::min(0.05 * k, std::numbers::pi);
        const double f = miss(grow * phi);
        if ((f > 0) != (flo > 0) && std::abs(f - flo) < 1.0) {  // a crossing, not the wrap at pi
            double hi = grow * phi;
            for (int step = 0; step < 100 && std::abs(hi - lo) > 1e-15; ++step) {
                const double mid = 0.5 * (lo + hi), fm = miss(mid);
                if ((fm > 0) == (flo > 0)) {
                    lo = mid;
                    flo = fm;
                } else {
                    hi = mid;
                }
            }
            return at(0.5 * (lo + hi));
        }
        lo = grow * phi;
        flo = f;
    }
    return Vec3::Constant(std::nan(""));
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
