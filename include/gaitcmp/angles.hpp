#pragma once
// Joint angles by the paper's two-vector method (Skublewska-Paszowska & Smołka 2014, eq. 1):
// beta = arccos(v1/|v1| . v2/|v2|), in degrees, with v1 = marker1 -> marker2, v2 = marker3 -> marker4.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gaitcmp/filters.hpp"
#include "gaitcmp/trial.hpp"

namespace gaitcmp {

struct MarkerSet;  // gaitcmp/markerset.hpp

enum class Convention { Interior, Clinical };
std::string_view to_string(Convention c) noexcept;

// Parses "interior" / "clinical"; nullopt otherwise.
std::optional<Convention> parse_convention(std::string_view s) noexcept;

struct AngleOptions {
    Convention convention = Convention::Interior;
    int max_gap_frames = 10;           // gaps up to this many frames are filled by cubic spline
    std::optional<double> lowpass_hz;  // zero-lag 4th-order Butterworth; off by default (as the paper)
};

// Gap filling of one marker the angles (or the Plug-in Gait model) read: fill_gaps' counts.
struct MarkerGapFill : GapFill {
    std::string label;
};

// The note every output carries about gap filling: "gap filling: off", or the method, the limit and
// the frames filled per marker (the angles' and the Plug-in Gait model's --max-gap).
std::string gap_fill_note(int max_gap_frames, const std::vector<MarkerGapFill>& gap_fill);
// Why the gaps of `gap_fill` that were not filled stayed so: "3 longer than 10 frames, 1 at a trial
// end, 128 with fewer than 2 valid samples next to them on a side, 1 marker never seen".
std::string unfilled_gap_reasons(int max_gap_frames, const std::vector<MarkerGapFill>& gap_fill);
// The warning for `left` gaps not filled: "5 marker gaps could not be filled (REASONS); their frames
// have no OUTPUT" ("angle", "output"), or "... (gap filling is off) ..." with max_gap_frames 0.
std::string unfilled_gaps_warning(std::size_t left, int max_gap_frames, const std::vector<MarkerGapFill>& gap_fill,
                                  std::string_view output);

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
    std::vector<MarkerGapFill> gap_fill;      // every marker the angles read, in first-use order
    std::vector<std::string> clinical_names;  // per angle, e.g. "knee flexion" (from the marker set)

    // Index of an angle by name; nullopt when absent.
    std::optional<std::size_t> find(std::string_view name) const;
    // Time of a frame index: t = frame_index / rate (the paper's t_i = i / f), 0 at first_frame.
    double time_s(std::size_t frame_index) const { return rate_hz > 0 ? static_cast<double>(frame_index) / rate_hz : 0.0; }
};

// Throws gaitcmp::Error naming `file` when no angle has a value in any frame (the markers are in the
// file but never seen, say), with the angles' warnings as the reason: columns without a value are
// no result (`gaitcmp angles`, batch --angles, Python's angles). A comparison leaves such a trial
// out of each angle instead, with its warning.
void require_an_angle_value(const JointAngles& angles, const std::string& file);

// Computes every angle of the marker set on the trial (after optional gap filling and filtering
// of the markers). An angle one of whose markers the file does not have has no value (NaN in every
// frame) and a warning naming it and the missing label; gaitcmp::Error, the same message, only when
// no angle of the set can be computed.
JointAngles compute_joint_angles(const Trial& trial, const MarkerSet& markerset, const AngleOptions& options = {});

// The trial with one extra point per angle, as Plug-in Gait stores angles (x = angle in degrees,
// y = z = 0, invalid where the angle is NaN), labelled with the angle name (LKnee, ...; Vicon's own
// are LKneeAngles, so both can sit in one file); an existing point of that label is replaced. The
// labels are listed in POINT:ANGLES, as Vicon does.
Trial trial_with_angle_points(const Trial& trial, const JointAngles& angles);

}  // namespace gaitcmp
