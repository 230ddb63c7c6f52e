#pragma once
// Plug-in Gait (the Conventional Gait Model 1) lower-body kinematics, as Vicon Nexus computes it.
//
// Sources: Davis, Õunpuu, Tyburski & Gage (1991), "A gait analysis data collection and reduction
// technique", Human Movement Science 10:575-587 (hip joint centre); Kadaba, Ramakrishnan & Wootten
// (1990), "Measurement of lower extremity kinematics during level walking", J Orthop Res 8:383-392
// (segment frames, Euler angles); Vicon, "Plug-in Gait Reference Guide" (chord functions, static
// offsets, flat-foot option, output names and signs). docs/model.md states every convention and the
// measured agreement with Vicon's own outputs.
//
// Units: millimetres for lengths, degrees for the angle outputs, radians for the static offsets (as
// Nexus stores them in the PROCESSING group).
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "gaitcmp/angles.hpp"
#include "gaitcmp/trial.hpp"

namespace gaitcmp {

// One subject measurement and where its value came from: "PROCESSING" (the trial's group, where
// Nexus writes them), "vsk FILE", "--set", "static FILE" (computed by the static calibration),
// "computed" (a regression of the model, e.g. ASIS-trochanter distance from leg length) or
// "default" (the model's documented default, e.g. a 14 mm marker diameter).
struct Measurement {
    std::string name;  // Vicon's PROCESSING name: LLegLength, RKneeWidth, InterAsisDistance, ...
    double value = 0.0;
    std::string source;
};

class SubjectMeasurements {
public:
    // Sets (or replaces) a value.
    void set(std::string_view name, double value, std::string source);
    const Measurement* find(std::string_view name) const;  // case-insensitive
    std::optional<double> value(std::string_view name) const;
    const std::vector<Measurement>& all() const noexcept { return values_; }

private:
    std::vector<Measurement> values_;
    std::unordered_map<std::string, std::size_t> index_;  // upper-case name -> position in values_
};

// The measurements Nexus wrote in the trial's PROCESSING group (numbers only; for a name stored
// twice, the first, as the C3D reader keeps it). Empty when there is no such group.
SubjectMeasurements measurements_from_processing(const Trial& trial);
// Overrides `m` with the parameters of a Vicon subject file (.vsk, XML: <Parameter NAME= VALUE=>).
// Names spelt LeftLegLength / RightKneeWidth are stored as LLegLength / RKneeWidth. Throws Error
// naming the file when it cannot be read or parsed.
void merge_vsk(SubjectMeasurements& m, const std::filesystem::path& vsk);
// Applies one "NAME=VALUE" (NAME as in PROCESSING or as in a .vsk). Throws Error on a bad form.
void apply_setting(SubjectMeasurements& m, std::string_view name_equals_value);

struct PigOptions {
    bool flat_foot = false;  // static calibration: the foot's long axis is taken parallel to the floor
    // The dynamic model: each marker it reads has its invalid runs of at most this many frames filled
    // first, by the angles' cubic spline (fill_gaps, gaitcmp/filters.hpp). 0, the default, fills
    // nothing, as Vicon's model: no output where a marker is missing.
    int max_gap_frames = 0;
};

// What the static calibration computes (Vicon's names; the offsets in radians).
struct PigStatic {
    double LStaticPlantFlex = 0.0, LStaticRotOff = 0.0;
    double RStaticPlantFlex = 0.0, RStaticRotOff = 0.0;
    std::optional<double> InterAsisDistance;  // measured when the subject's value is absent or 0
    std::size_t frames_used = 0;              // frames with every marker the offsets need
    bool flat_foot = false;
    SubjectMeasurements subject;              // every value the calibration used, with its source
    std::vector<std::string> warnings;
};

// One output of the model: a value per frame, or none (valid = 0) where a marker it needs is
// missing. Angles: x sagittal, y frontal, z transverse, degrees. Points: lab coordinates, mm.
struct ModelOutput {
    std::string name;  // LHipAngles, RKneeAngles, ..., LHJC, RKJC, LAJC, ...
    bool is_angle = true;
    std::vector<std::array<double, 3>> values;  // meaningful only where valid[f]
    std::vector<std::uint8_t> valid;
};

struct PigResult {
    double point_rate_hz = 0.0;
    int first_frame = 1;
    std::size_t frames = 0;
    std::vector<ModelOutput> outputs;  // angles first (Pelvis, Hip, Knee, Ankle, FootProgress; L then R), then joint centres
    SubjectMeasurements subject;       // every value the model used, with its source
    // The walking direction the pelvis and foot progression angles are measured in: lab axis 0 (X),
    // 1 (Y) or 2 (Z), and its sign; and the lab's vertical (2, +1 in a Z-up lab such as Vicon's).
    int progression_axis = 0;
    int progression_sign = 1;
    int vertical_axis = 2;
    int vertical_sign = 1;
    int max_gap_frames = 0;               // PigOptions::max_gap_frames
    std::vector<MarkerGapFill> gap_fill;  // with max_gap_frames > 0: every marker the model read
    std::vector<std::string> warnings;

    const ModelOutput* find(std::string_view name) const;
};

// Computes the static offsets (and the inter-ASIS distance when the subject has none) from a static
// standing trial. Throws Error naming the trial and every measurement and marker missing, in one message.
PigStatic pig_static(const Trial& static_trial, const SubjectMeasurements& subject, const PigOptions& options = {});
// Puts the static results into the measurements (source "static FILE").
void apply_static(SubjectMeasurements& m, const PigStatic& s, const std::string& static_name);

// The dynamic model on every frame of `trial`. Required measurements: L/RLegLength, L/RKneeWidth,
// L/RAnkleWidth, L/RStaticPlantFlex, L/RStaticRotOff. Throws Error naming the trial and all that is
// missing (the measurements, and the markers absent from the file), in one message. Of `options`,
// only max_gap_frames applies (flat_foot is the static calibration's).
PigResult pig_dynamic(const Trial& trial, const SubjectMeasurements& subject, const PigOptions& options = {});
// The same into `out`, reusing its storage (for repeated runs on trials of similar length).
void pig_dynamic(const Trial& trial, const SubjectMeasurements& subject, PigResult& out, const PigOptions& options = {});

// What a whole model run takes besides the dynamic trial (`gaitcmp model`, `gaitcmp.model`).
struct PigInputs {
    const Trial* static_trial = nullptr;  // the static calibration, when there is one
    std::optional<std::filesystem::path> vsk;
    std::vector<std::string> settings;  // "NAME=VALUE", applied last: they override every other source
    PigOptions options;
};

struct PigRun {
    PigResult result;
    std::optional<PigStatic> calibration;  // with inputs.static_trial
    std::string static_source;             // its Trial::source
    // Every warning, in order: the dynamic trial's from reading it, the static trial's and the
    // calibration's (each prefixed "STATIC: "), then the model's.
    std::vector<std::string> warnings;
};

// The measurements in order of precedence: the dynamic trial's PROCESSING group, then the .vsk, then
// the settings; with a static trial, its offsets, and the settings once more so they still win.
// With `run`, the calibration, its source and the static trial's warnings go there. Throws Error as
// the steps do.
SubjectMeasurements pig_measurements(const Trial& dynamic, const PigInputs& inputs, PigRun* run = nullptr);
// pig_measurements, then the dynamic model.
PigRun run_pig(const Trial& dynamic, const PigInputs& inputs);

// The measurements the lower-body model reads (PROCESSING names: LLegLength, ..., MarkerDiameter,
// the static offsets, LSoleDelta for the flat-foot static). A "NAME=VALUE" setting whose name is
// not one of them (a misspelling such as MarkerDiamter, or Bodymass) changes nothing: one warning
// each, for `model --set` and `compare --set`.
const std::vector<std::string>& pig_measurement_names();
std::vector<std::string> unused_setting_warnings(const std::vector<std::string>& settings);

// The trial with every valid output added as a point (angles as x/y/z in degrees), named as Vicon
// names them; an output whose name the trial already has replaces that point's samples.
Trial trial_with_model_outputs(const Trial& trial, const PigResult& result);

// The names of the ten angle outputs, in output order.
const std::vector<std::string>& pig_angle_names();

// The ten angle outputs as 30 curves in the angles' form (JointAngles, convention Clinical), one per
// component, named like "LHipAngles.X" with a readable clinical name ("Left hip flexion/extension").
// `markerset` is "pig".
JointAngles pig_joint_angles(const PigResult& result);
// The same 30 curves from the model outputs already stored in a trial (Vicon's LHipAngles, ... or
// LHipAnglesV, ...; all-zero samples, which Nexus writes where it has no value, count as none);
// `markerset` is "file". An output the trial lacks is left out with a warning; a trial with none of
// them is an Error.
JointAngles stored_joint_angles(const Trial& trial);

}  // namespace gaitcmp
