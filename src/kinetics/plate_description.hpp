#pragma once
// Reading and checking the FORCE_PLATFORM group (C3D user guide, "The FORCE_PLATFORM group").
#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "gaitcmp/trial.hpp"

namespace gaitcmp::kinetics {

struct PlateDescription {
    int number = 1;
    int type = 2;
    std::vector<std::size_t> channels;  // 0-based analog indices
    std::array<Eigen::Vector3d, 4> corners;
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // as stored
    std::optional<Eigen::MatrixXd> cal_matrix;          // channels x channels, when given for this plate
};

struct ZeroRange {
    std::size_t first_sample = 0, end_sample = 0;  // analog samples [first, end)
};

// Channels per plate of each supported type (guide: types 1, 2, 4 have 6; type 3 has 8).
int channel_count(int type);

// The plates whose description fits the trial; a warning for each one skipped and why.
std::vector<PlateDescription> read_plate_descriptions(const Trial& trial, std::vector<std::string>& warnings);

// The baseline range of FORCE_PLATFORM:ZERO (first and last 1-based frames of the trial), or
// nullopt when there is none (absent, 0 0, or last < first as Vicon Nexus writes 1 0).
std::optional<ZeroRange> zero_range(const Trial& trial, std::vector<std::string>& warnings);

}  // namespace gaitcmp::kinetics
