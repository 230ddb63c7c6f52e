#pragma once
// Gait events (foot strike, foot off) from the file or detected from the markers.
//
// INTERFACE CONTRACT (shared by the gait and compare layers; extend, do not rename).
#include <string>
#include <string_view>
#include <vector>

#include "gaitcmp/trial.hpp"

namespace gaitcmp {

enum class Side { Left, Right };
enum class GaitEventType { FootStrike, FootOff };
enum class EventSource { Auto, File, Kinematic };
enum class DetectionMethod { Coordinate, Velocity };

std::string_view to_string(Side s) noexcept;
std::string_view to_string(GaitEventType t) noexcept;

struct GaitEvent {
    Side side = Side::Left;
    GaitEventType type = GaitEventType::FootStrike;
    int frame_number = 1;  // C3D frame number
    double time_s = 0.0;   // seconds from the file's time zero (frame 1 = 0 s)
    std::string source;    // "file" or "kinematic:coordinate" / "kinematic:velocity"
};

struct EventOptions {
    EventSource source = EventSource::Auto;
    DetectionMethod method = DetectionMethod::Coordinate;
};

struct GaitEvents {
    std::vector<GaitEvent> events;  // sorted by frame
    std::string source_used;        // "file" or "kinematic:..."
    std::vector<std::string> warnings;
};

GaitEvents gait_events(const Trial& trial, const EventOptions& options = {});

}  // namespace gaitcmp
