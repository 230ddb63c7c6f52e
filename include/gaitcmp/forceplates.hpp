#pragma once
// Force plates: the ground reaction force, moment, centre of pressure and free moment of every plate
// described in the FORCE_PLATFORM group, per analog sample, in the lab frame (docs/forceplates.md).
//
// Conventions:
//  - Force in newtons, lengths in the file's POINT:UNITS (mm for nearly every file), moments in
//    newton x that length unit (N.mm).
//  - The force is the one the plate exerts on the subject: its component along the plate's upward
//    normal is positive while someone stands on it.
//  - The centre of pressure is where the wrench's central axis meets the working surface (Shimba
//    1984, as BTK's GroundReactionWrenchFilter); the free moment is the moment about that point (it
//    is parallel to the force). Both are NaN (null in JSON) where the normal force is below
//    ForcePlateOptions::cop_min_force_n.
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "gaitcmp/trial.hpp"

namespace gaitcmp {

struct ForcePlateOptions {
    // Below this normal force (N) the COP is not defined: a 0.5 N.m moment noise moves it by 5 cm at
    // 10 N. The same order as the usual 5-20 N plate thresholds (BTK's example uses 5 N).
    double cop_min_force_n = 10.0;
    // Subtract the mean of each channel over the FORCE_PLATFORM:ZERO frames (C3D guide).
    bool subtract_zero_baseline = true;
};

struct ForcePlate {
    int number = 1;  // 1-based position in the FORCE_PLATFORM group
    int type = 2;    // C3D type 1-4
    std::vector<std::size_t> channels;       // analog channel indices (0-based), in the type's order
    std::array<Eigen::Vector3d, 4> corners;  // lab frame, as stored (corner 1 = +x+y of the plate)
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // sensor origin -> surface centre, plate frame, as used
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // columns: the plate's axes in the lab
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();         // working-surface centre, lab
    bool cal_matrix_applied = false;
    bool baseline_subtracted = false;
    bool reversed = false;  // the stored channels gave the force on the plate; reported as the reaction

    // 3 x samples, lab frame.
    Eigen::Matrix3Xd force;        // N, on the subject
    Eigen::Matrix3Xd moment;       // about the working-surface centre
    Eigen::Matrix3Xd cop;          // NaN where the normal force is too small
    Eigen::Matrix3Xd free_moment;  // about the COP; NaN where there is no COP

    // The plate's upward normal in the lab (its z axis points into the plate, C3D guide).
    Eigen::Vector3d up() const { return -rotation.col(2); }
    double normal_force(std::size_t sample) const { return force.col(static_cast<Eigen::Index>(sample)).dot(up()); }
    std::size_t sample_count() const { return static_cast<std::size_t>(force.cols()); }
};

struct ForcePlates {
    double analog_rate_hz = 0.0;
    std::string length_unit;  // POINT:UNITS
    std::vector<ForcePlate> plates;
    std::vector<std::string> warnings;  // plates skipped or corrected, and why
};

// Every usable plate of the trial. A plate whose description does not fit the trial (missing
// channels, corners, an unsupported type) is skipped with a warning; a trial without a
// FORCE_PLATFORM group gives no plates. Never throws for bad parameters.
ForcePlates force_plates(const Trial& trial, const ForcePlateOptions& options = {});

// The corners (lab frame, POINT units, as stored) of every plate force_plates would use, without
// computing a wrench: for what needs only where the plates are, such as the floor under the feet.
std::vector<std::array<Eigen::Vector3d, 4>> force_plate_corners(const Trial& trial);

// {"analog_rate", "length_unit", "plates": [{"number", "type", "corners", "force", "moment", "cop",
// "free_moment"}], "warnings"}: per-sample arrays of [x, y, z], null for NaN (cop, free_moment).
// This is the value `export --format json` carries under "force_plates".
nlohmann::json force_plates_to_json(const ForcePlates& plates);
// One row per analog sample: sample,time_s,FP1_Fx,...,FP1_COPx,...; empty cells for NaN.
std::string force_plates_to_csv(const ForcePlates& plates);

}  // namespace gaitcmp
