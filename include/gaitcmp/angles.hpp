#pragma once
// Joint angles by the paper's two-vector method (Skublewska-Paszowska & Smołka 2014, eq. 1):
// beta = arccos(v1/|v1| . v2/|v2|), in degrees, with v1 = marker1 -> marker2, v2 = marker3 -> marker4.
//
// INTERFACE CONTRACT (shared by the kinematics, gait and compare layers; extend, do not rename).
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gaitcmp/trial.hpp"

namespace gaitcmp {

struct MarkerSet;  // gaitcmp/markerset.hpp

enum class Convention { Interior, Clinical };
std::string_view to_string(Convention c) noexcept;

struct AngleOptions {
    Convention convention = Convention::Interior;
    int max_gap_frames = 10;           // gaps up to this many frames are filled by cubic spline
    std::optional<double> lowpass_hz;  // zero-lag 4th-order Butterworth; off by default (as the paper)
};

// Angle curves of one trial: names x frames, NaN where an angle is not defined (a marker invalid).
struct JointAngles {
    std::string markerset;  // name of the marker set used
    Convention convention = Convention::Interior;
    double rate_hz = 0.0;
    int first_frame = 1;  // C3D frame number of frame index 0
    std::size_t frame_count = 0;
    std::vector<std::string> names;               // e.g. LHip LKnee LAnkle RHip RKnee RAnkle
    std::vector<std::vector<double>> values_deg;  // [angle][frame_index]; NaN = no angle
    std::vector<std::string> notes;               // processing stated in every output (gap fill, filter)
    std::vector<std::string> warnings;

    // Index of an angle by name; nullopt when absent.
    std::optional<std::size_t> find(std::string_view name) const;
    // Time of a frame index: t = frame_index / rate (the paper's t_i = i / f), 0 at first_frame.
    double time_s(std::size_t frame_index) const { return rate_hz > 0 ? static_cast<double>(frame_index) / rate_hz : 0.0; }
};

// Computes every angle of the marker set on the trial (after optional gap filling and filtering
// of the markers). Throws gaitcmp::Error naming the angle and the missing label when a marker set
// entry cannot be resolved.
JointAngles compute_joint_angles(const Trial& trial, const MarkerSet& markerset, const AngleOptions& options = {});

}  // namespace gaitcmp
