// Plug-in Gait outputs (computed, or stored in a C3D) as JointAngles curves, so the angles,
// compare and report code can use them like the paper's angles.
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <limits>

#include "gaitcmp/error.hpp"
#include "gaitcmp/model.hpp"

namespace gaitcmp {

namespace {

// Readable names of each output's three components (PiG guide, "Angle definitions").
std::array<const char*, 3> component_names(std::string_view output) {
    if (output.find("Pelvis") != std::string_view::npos) return {"pelvic tilt", "pelvic obliquity", "pelvic rotation"};
    if (output.find("Hip") != std::string_view::npos) return {"hip flexion/extension", "hip ab/adduction", "hip rotation"};
    if (output.find("Knee") != std::string_view::npos) return {"knee flexion/extension", "knee varus/valgus", "knee rotation"};
    if (output.find("Ankle") != std::string_view::npos)
        return {"ankle dorsi/plantar flexion", "ankle inversion/eversion", "ankle rotation"};
    return {"foot tilt", "foot obliquity", "foot progression"};
}

void add_curves(JointAngles& a, const std::string& output) {
    const auto names = component_names(output);
    const char* side = output[0] == 'L' ? "Left" : "Right";
    for (int k = 0; k < 3; ++k) {
        a.names.push_back(output + "." + "XYZ"[k]);
        a.clinical_names.push_back(fmt::format("{} {}", side, names[k]));
        a.values_deg.emplace_back(a.frame_count, std::numeric_limits<double>::quiet_NaN());
    }
}

JointAngles empty(const std::string& source, double rate, int first, std::size_t frames) {
    JointAngles a;
    a.markerset = source;
    a.convention = Convention::Clinical;
    a.rate_hz = rate;
    a.first_frame = first;
    a.frame_count = frames;
    return a;
}

}  // namespace

JointAngles pig_joint_angles(const PigResult& r) {
    JointAngles a = empty("pig", r.point_rate_hz, r.first_frame, r.frames);
    a.notes.push_back("Plug-in Gait (Conventional Gait Model 1) angles computed by gaitcmp (docs/model.md)");
    a.notes.push_back(gap_fill_note(r.max_gap_frames, r.gap_fill) + (r.max_gap_frames > 0 ? "" : " (as Vicon's model)"));
    a.gap_fill = r.gap_fill;
    a.warnings = r.warnings;
    for (const auto& name : pig_angle_names()) {
        const ModelOutput* o = r.find(name);
        const std::size_t first = a.names.size();
        add_curves(a, name);
        for (std::size_t f = 0; f < r.frames; ++f)
            if (o->valid[f])
                for (int k = 0; k < 3; ++k) a.values_deg[first + k][f] = o->values[f][k];
    }
    return a;
}

JointAngles stored_joint_angles(const Trial& t) {
    JointAngles a = empty("file", t.point_rate_hz, t.first_frame, t.frame_count);
    a.notes.push_back("model outputs stored in the file (e.g. Vicon Nexus's Plug-in Gait)");
    for (const auto& name : pig_angle_names()) {
        auto idx = t.find_marker(name);
        if (!idx) idx = t.find_marker(name + "V");  // some Nexus exports suffix the outputs with V
        if (!idx) {
            a.warnings.push_back(fmt::format("the file stores no {}", name));
            continue;
        }
        const MarkerView v = t.marker(*idx);
        const std::size_t first = a.names.size();
        add_curves(a, name);
        for (std::size_t f = 0; f < t.frame_count; ++f) {
            if (!v.is_valid(f) || (v.xyz(0, f) == 0 && v.xyz(1, f) == 0 && v.xyz(2, f) == 0)) continue;
            for (int k = 0; k < 3; ++k) a.values_deg[first + k][f] = v.xyz(k, f);
        }
    }
    if (a.names.empty()) throw Error(t.source, "the file stores no model outputs (LPelvisAngles, LHipAngles, ...)");
    return a;
}

}  // namespace gaitcmp
