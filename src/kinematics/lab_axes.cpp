// The lab's axes from a direction the markers give (include/gaitcmp/lab_axes.hpp).
#include "gaitcmp/lab_axes.hpp"

#include <cmath>

namespace gaitcmp {

LabAxis nearest_lab_axis(const Eigen::Vector3d& direction, LabAxis fallback) {
    if (!direction.allFinite() || !(direction.norm() > 0.0)) return fallback;
    LabAxis a;
    direction.cwiseAbs().maxCoeff(&a.axis);
    a.sign = direction[a.axis] < 0 ? -1 : 1;
    return a;
}

LabAxis nearest_horizontal_axis(const Eigen::Vector3d& direction, const LabAxis& vertical) {
    Eigen::Vector3d d = direction.allFinite() ? direction : Eigen::Vector3d::Zero();
    d[vertical.axis] = 0.0;
    return nearest_lab_axis(d, LabAxis{vertical.axis == 0 ? 1 : 0, 1});
}

}  // namespace gaitcmp
