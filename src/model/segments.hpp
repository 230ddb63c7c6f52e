#pragma once
// The Plug-in Gait segments of one frame, shared by the dynamic model and the static calibration.
// Internal to src/model.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "gaitcmp/model.hpp"
#include "geometry.hpp"

namespace gaitcmp::pig {

enum Side : int { Left = 0, Right = 1 };

// One marker's samples, read in millimetres whatever the file's point units (the subject's
// measurements are in mm).
struct MarkerInput {
    const float* xyz = nullptr;  // null: a marker the model does not use (SACR beside LPSI and RPSI)
    const std::uint8_t* valid = nullptr;
    double mm_per_unit = 1.0;
    std::string_view label;  // the trial's label
    bool get(std::size_t f, Vec3& out) const {
        if (!valid[f]) return false;
        const float* p = xyz + f * 3;
        out = mm_per_unit * Vec3(p[0], p[1], p[2]);
        return true;
    }
};

// The samples of marker `index` of `t`.
MarkerInput marker_input(const Trial& t, std::size_t index);

struct LimbMarkers {
    MarkerInput thi, kne, tib, ank, toe, hee;
};

struct Markers {
    MarkerInput lasi, rasi, lpsi, rpsi, sacr;
    bool use_sacrum = false;  // SACR instead of the mean of LPSI and RPSI
    std::array<LimbMarkers, 2> limb;
};

// Looks up every marker the model needs; throws Error naming the trial and every one absent.
// `with_heels`: the static calibration also needs LHEE and RHEE.
Markers find_markers(const Trial& trial, bool with_heels);

// Every marker (find_markers) and required measurement (resolve_params) the model needs, checked
// together: one Error names all that is missing, markers and measurements, so one run tells the
// user everything to add.
void check_inputs(const Trial& trial, const SubjectMeasurements& subject, bool with_heels, bool need_offsets);

struct LimbParams {
    Vec3 hjc_pelvis = Vec3::Zero();  // hip joint centre in the pelvis frame (Davis 1991)
    double knee_delta = 0.0;         // knee width / 2 + marker radius
    double ankle_delta = 0.0;        // ankle width / 2 + marker radius
    // Rotation offsets of the knee and ankle chords (radians, chord_beta's sense): PiG's
    // ThighRotation and ShankRotation, negated on the left (pyCGM2's convention).
    double knee_beta = 0.0, ankle_beta = 0.0;
    // The knee's tibia is the ankle's turned about Z by this angle: -TibialTorsion on the left,
    // +TibialTorsion on the right (external torsion positive on both sides).
    double torsion_cos = 1.0, torsion_sin = 0.0;
    // Static offsets as rotations of the uncorrected foot frame (PiG guide, "Foot").
    double plant_cos = 1.0, plant_sin = 0.0, rot_cos = 1.0, rot_sin = 0.0;
};

struct ModelParams {
    std::array<LimbParams, 2> limb;
};

// The subject's measurements resolved into model parameters. `used` receives every value used, with
// its source (computed ones included). Throws Error naming `trial_name` and a missing measurement.
// `need_offsets`: the dynamic model needs the static offsets; the static calibration does not.
// `measured_iad`: the inter-ASIS distance measured on the trial, used when the subject has none.
ModelParams resolve_params(const SubjectMeasurements& subject, SubjectMeasurements& used, const std::string& trial_name,
                           bool need_offsets, double measured_iad);

struct LimbFrame {
    bool hip = false, knee = false, ankle = false, foot = false;
    // The markers were there but the chord has no solution (an offset longer than the marker's
    // distance to the proximal centre, or a rotation offset no point of the circle makes).
    bool knee_unsolved = false, ankle_unsolved = false;
    Vec3 hjc, kjc, ajc;
    Axes femur, tibia, tibia_knee, foot_uncorrected, foot_axes;  // tibia: the ankle's (ANK); tibia_knee: turned by the torsion
};

struct SegmentFrame {
    bool pelvis = false;
    Axes pelvis_axes;
    std::array<LimbFrame, 2> limb;
};

// Every segment of frame f (the foot with the static offsets of `p`).
void compute_segments(const Markers& m, const ModelParams& p, std::size_t f, SegmentFrame& out);

// Mean |LASI - RASI| over the frames with both markers; NaN when there is none.
double mean_asis_distance(const Markers& m, std::size_t frames);

}  // namespace gaitcmp::pig
