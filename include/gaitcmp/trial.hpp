#pragma once
// A motion-capture trial: marker trajectories, analog channels, events and the parameter tree.
//
// Conventions (docs/c3d.md, "Conventions"):
//  - frame_index is the 0-based position in the trial; frame_number = first_frame + frame_index is the
//    C3D frame number.
//  - Event times are seconds from the file's time zero, where C3D frame 1 is at 0 s, so an event at
//    time t is at frame_number round(t * point_rate_hz) + 1.
//  - Marker data is stored marker-major: one contiguous 3 x frames block of floats per marker, with a
//    per-sample validity flag, residual and camera mask beside it.
#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gaitcmp/parameters.hpp"
#include "gaitcmp/sample_array.hpp"

namespace gaitcmp {

enum class Processor : std::uint8_t { Intel = 84, Dec = 85, Mips = 86 };
enum class Storage : std::uint8_t { Integer, Float };

std::string_view to_string(Processor p) noexcept;
std::string_view to_string(Storage s) noexcept;

struct Event {
    std::string context;      // "Left", "Right", "General", ... (empty for header events)
    std::string label;        // "Foot Strike", ...
    std::string description;
    std::string subject;
    double time_s = 0.0;      // from the file's time zero (frame 1 at 0 s)
    int frame_number = 1;     // round(time_s * point_rate_hz) + 1
    int icon_id = 0;
    bool in_header = false;   // found in the header event table
    bool in_group = false;    // found in the EVENT parameter group
    bool header_display = false;
};

struct MarkerView {
    std::string_view label;
    Eigen::Map<const Eigen::Matrix3Xf> xyz;    // 3 x frames, in the file's POINT:UNITS
    std::span<const std::uint8_t> valid;        // 1 = valid sample
    std::span<const float> residual;            // C3D residual (>= 0 valid, -1 invalid)
    std::span<const std::uint8_t> camera_mask;  // bit i = camera i+1 contributed

    bool is_valid(std::size_t frame_index) const { return valid[frame_index] != 0; }
};

struct Trial {
    std::string source;  // path or name the trial came from
    Processor processor = Processor::Intel;
    Storage storage = Storage::Float;

    double point_rate_hz = 0.0;
    int first_frame = 1;
    std::size_t frame_count = 0;
    float point_scale = -1.0f;  // POINT:SCALE as read (negative for float storage)

    std::vector<std::string> point_labels;
    std::vector<std::string> point_descriptions;
    // 1 when the label is stored in the file; 0 for a name made up for a point the file does not
    // label (POINT:LABELS shorter than the point count, or no parameter section at all).
    std::vector<std::uint8_t> point_label_stored;
    std::string point_units;

    // Marker-major: xyz[(m * frame_count + f) * 3 + axis]; valid/residual/camera_mask[m * frame_count + f].
    SampleArray<float> xyz;
    SampleArray<std::uint8_t> valid;
    SampleArray<float> residual;
    SampleArray<std::uint8_t> camera_mask;

    double analog_rate_hz = 0.0;
    std::size_t analog_samples_per_frame = 0;  // analog samples per channel per point frame
    std::vector<std::string> analog_labels;
    std::vector<std::string> analog_descriptions;
    std::vector<std::string> analog_units;
    // Channel-major real values: analog[c * analog_sample_count() + s].
    SampleArray<float> analog;

    std::vector<Event> events;
    ParameterTree parameters;
    std::vector<std::string> warnings;  // recoverable problems met while reading

    std::size_t point_count() const noexcept { return point_labels.size(); }
    std::size_t analog_count() const noexcept { return analog_labels.size(); }
    std::size_t analog_sample_count() const noexcept { return frame_count * analog_samples_per_frame; }
    int last_frame() const noexcept { return first_frame + static_cast<int>(frame_count) - 1; }
    double duration_s() const noexcept {
        return point_rate_hz > 0 ? static_cast<double>(frame_count) / point_rate_hz : 0.0;
    }
    // Millimetres per point unit (POINT:UNITS): 1000 for "m", 10 for "cm", 1 for "mm" or none.
    double mm_per_point_unit() const noexcept;
    // Seconds from time zero (frame 1 = 0 s) of a C3D frame number.
    double file_time_s(int frame_number) const noexcept {
        return point_rate_hz > 0 ? (frame_number - 1) / point_rate_hz : 0.0;
    }

    // The one rule every layer finds a marker by: the label matched exactly first, then ignoring
    // case and surrounding blanks, then ignoring a subject prefix ("Daphnee:LASI") on either side;
    // nullopt when absent.
    std::optional<std::size_t> find_marker(std::string_view label) const;
    // Alternatives in order of preference (spellings of one landmark): the first present that has
    // at least one valid sample; when none has, the first present; nullopt when none is present.
    // So a marker that exists but was never seen (a SACR with no valid frame) falls back to the next.
    std::optional<std::size_t> find_preferred_marker(std::span<const std::string_view> alternatives) const;
    std::optional<std::size_t> find_preferred_marker(std::span<const std::string> alternatives) const;
    bool has_valid_sample(std::size_t marker) const;
    std::optional<std::size_t> find_analog(std::string_view label) const;
    MarkerView marker(std::size_t index) const;
    MarkerView marker(std::string_view label) const;  // throws Error when absent
    std::span<const float> analog_channel(std::size_t index) const;

    // Resizes the sample storage for point_labels.size() markers and frame_count frames, all invalid.
    void allocate_points();
    // Appends a marker (all frames invalid) and returns its index. Reallocates the marker storage.
    std::size_t add_marker(std::string label, std::string description = {});
    // Writes one sample: valid with the given residual (camera mask 0) when every coordinate is
    // finite, invalid otherwise.
    void set_point(std::size_t marker, std::size_t frame, float x, float y, float z, float residual = 0.0f);
    void set_invalid(std::size_t marker, std::size_t frame);
};

int event_frame_number(double time_s, double rate_hz) noexcept;

// Millimetres per unit of a length unit's text ("mm", "cm", "m", "meters", "mete" as POINT:UNITS
// cut to four characters; case, blanks and punctuation ignored), or nullopt for a text that names
// no length unit.
std::optional<double> mm_per_length_unit(std::string_view unit) noexcept;

}  // namespace gaitcmp
