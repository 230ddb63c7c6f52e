// libFuzzer target: arbitrary bytes through the reader and then every layer that reads the trial's
// own parameters and markers: force plates (FORCE_PLATFORM, ANALOG), the plate and kinematic gait
// events, the cycles, the paper's joint angles and the Plug-in Gait model (PROCESSING). Each stage
// runs on the trial even when another stage refused it. Anything but a result or a gaitcmp::Error
// (a crash, a hang, a sanitizer report, another exception) is a bug.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>

#include "gaitcmp/angles.hpp"
#include "gaitcmp/c3d.hpp"
#include "gaitcmp/cycles.hpp"
#include "gaitcmp/error.hpp"
#include "gaitcmp/events.hpp"
#include "gaitcmp/forceplates.hpp"
#include "gaitcmp/markerset.hpp"
#include "gaitcmp/model.hpp"

namespace {

template <typename Stage>
void guarded(Stage&& stage) {
    try {
        stage();
    } catch (const gaitcmp::Error&) {
    }
}

void run_stages(const gaitcmp::Trial& t) {
    using namespace gaitcmp;
    guarded([&] { (void)force_plates_to_csv(force_plates(t)); });
    guarded([&] { (void)force_plate_events(t); });
    guarded([&] { (void)gait_cycles(t, gait_events(t)); });
    guarded([&] { (void)detect_gait_events(t, DetectionMethod::Velocity); });
    guarded([&] { (void)compute_joint_angles(t, load_markerset("paper")); });
    guarded([&] { (void)stored_joint_angles(t); });
    guarded([&] {
        // The file's own measurements, and plausible ones for those it lacks, so the model runs.
        SubjectMeasurements m = measurements_from_processing(t);
        for (const auto& [name, value] : {std::pair{"LegLength", 900.0}, {"KneeWidth", 100.0}, {"AnkleWidth", 70.0},
                                          {"StaticPlantFlex", 0.0}, {"StaticRotOff", 0.0}})
            for (const char* side : {"L", "R"})
                if (!m.value(std::string(side) + name)) m.set(std::string(side) + name, value, "fuzz");
        (void)pig_joint_angles(pig_dynamic(t, m));
        PigOptions fill;  // the model's gap filling (--max-gap) on whatever gaps the file has
        fill.max_gap_frames = 10;
        (void)pig_joint_angles(pig_dynamic(t, m, fill));
    });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        run_stages(gaitcmp::read_c3d(std::as_bytes(std::span(data, size)), "fuzz.c3d"));
    } catch (const gaitcmp::Error&) {
    }
    return 0;
}
