#pragma once
// The lab's axes as the markers show them: which lab axis is vertical, and along which one a
// subject walks. One rule for the model (the progression frame) and the event detector.
#include <Eigen/Core>

namespace gaitcmp {

// A lab axis with its sign: axis 0 (X), 1 (Y) or 2 (Z).
struct LabAxis {
    int axis = 2;
    int sign = 1;
    Eigen::Vector3d unit() const {
        Eigen::Vector3d v = Eigen::Vector3d::Zero();
        v[axis] = sign;
        return v;
    }
};

// The lab axis nearest `direction`, with its sign (the component of largest magnitude; the lower
// axis on a tie). `fallback` when the direction is zero or not finite.
LabAxis nearest_lab_axis(const Eigen::Vector3d& direction, LabAxis fallback = {});

// The same among the two axes perpendicular to `vertical` (a horizontal direction snapped to the
// lab's floor axes).
LabAxis nearest_horizontal_axis(const Eigen::Vector3d& direction, const LabAxis& vertical);

}  // namespace gaitcmp
