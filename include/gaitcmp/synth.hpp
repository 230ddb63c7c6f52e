#pragma once
// A synthetic walking trial with Plug-in Gait marker names and known ground truth (README,
// "Synthetic gait"). The model is planar per leg (sagittal), walking along +X with Z up, in mm:
//  - hip flexion, knee flexion and ankle dorsiflexion follow smooth periodic curves built from the
//    published features of normal gait (Perry & Burnfield, "Gait Analysis", 2nd ed., ch. 4-6):
//    knee ~5 deg at initial contact, ~18 deg loading-response peak, ~60 deg swing peak; hip ~30 deg
//    flexion to ~-10 deg extension; ankle from ~-19 deg plantar flexion (initial swing) to ~11 deg
//    dorsiflexion;
//  - the left and right legs are half a cycle apart; segment lengths scale with height (Winter,
//    "Biomechanics and Motor Control of Human Movement", 4th ed., table 4.1);
//  - each foot is a rigid sole (heel back 0.22 foot lengths behind the ankle, ball 0.50 and toe
//    tip 0.78 in front) with toes hinged at the ball: initial contact at phase 0 on the heel, heel
//    rocker to foot flat at 8%, heel off at 30%, roll over the ball with the toes flat, the toes
//    peel off (turning about their tip) from 50%, toe off at 60%; on the floor a foot never slides;
//  - the pelvis moves forward at a prescribed, nearly constant speed (+-6% round the mean, fastest
//    in double support); the stance legs are solved to it and to the non-sliding feet (inverse
//    kinematics with the designed knee curve), which gives the pelvis height and the stance hip
//    angles; from heel off the stance heel rises as much as the other foot needs to clear the floor
//    by 18 mm, landing at 100 mm per cycle; in double support the trailing foot keeps its toe
//    tip on the floor (the peel sets its ball, the reach its pitch); the stride is the one that
//    extends the trailing hip to -10 deg at contralateral contact, and the cycle lasts
//    stride / speed (docs/angles.md, "Synthetic gait");
//  - a foot is "on the ground" while its lowest sole point is within contact_tolerance_mm of the
//    floor; Foot Strike / Foot Off events are written at the first frame on / off the ground.
//    These are the model's physical contacts, never the output of an event detector.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "gaitcmp/trial.hpp"

namespace gaitcmp {

struct SynthOptions {
    int cycles = 5;                     // gait cycles to record (ignored when frames > 0)
    double rate_hz = 100.0;             // point rate
    double speed_m_s = 1.3;             // mean walking speed; sets the cycle duration
    double height_m = 1.75;             // subject height; segment lengths scale with it
    unsigned seed = 1;                  // random variation and noise
    double variation = 0.0;             // 0 = the nominal model, exactly; 1 = typical trial-to-trial
                                        // differences (speed +-5%, amplitudes +-6%, 0.5 mm noise)
    double noise_mm = -1.0;             // marker noise standard deviation; < 0: 0.5 mm x variation
    std::size_t frames = 0;             // > 0: exactly this many frames (for large files)
    std::size_t markers = 0;            // > base count: extra markers EXTRA001... up to this total
    double contact_tolerance_mm = 1e-6;  // sole height at or below which a foot is on the floor: the
                                         // model's contacts are exact, this absorbs rounding only
    double start_phase = 0.3;           // left-leg gait phase (0 = left foot strike) of frame 1
};

// Ground-truth contact of one foot, as written into Trial::events.
struct SynthContact {
    std::string side;   // "Left" or "Right"
    std::string label;  // "Foot Strike" or "Foot Off"
    int frame_number = 1;
    double time_s = 0.0;  // (frame_number - 1) / rate, as Trial::events
};

struct SynthResult {
    Trial trial;  // markers, events (EVENT group, contexts Left/Right), first_frame 1
    // The six angles of the `paper` preset, interior convention, computed in double precision
    // from the model's segments (not from the written markers): names x frames, degrees.
    std::vector<std::string> angle_names;  // LHip LKnee LAnkle RHip RKnee RAnkle
    std::vector<std::vector<double>> true_angles_deg;
    // The model's anatomical (clinical) angles: hip flexion (thigh relative to pelvis), knee
    // flexion, ankle dorsiflexion; same names and layout.
    std::vector<std::vector<double>> true_clinical_deg;
    std::vector<SynthContact> true_contacts;  // sorted by frame
    // Per frame: 1 when the foot is on the ground, and the lowest sole point's height (mm).
    std::vector<std::uint8_t> left_on_ground, right_on_ground;
    std::vector<double> left_sole_height_mm, right_sole_height_mm;
    double cycle_duration_s = 0.0;
    double stride_length_mm = 0.0;
    double mean_speed_m_s = 0.0;
    double noise_mm = 0.0;  // standard deviation of the marker noise added
};

// Throws gaitcmp::Error on options out of range.
SynthResult synthesize_gait(const SynthOptions& options = {});

// Labels of the markers the model always writes (Plug-in Gait lower body and trunk).
std::vector<std::string> synth_base_marker_labels();

}  // namespace gaitcmp
