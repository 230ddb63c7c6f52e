#pragma once
// GENERATED from markersets/*.toml (the test Markersets.EmbeddedPresetsMatchFiles checks they agree).
// The preset texts are compiled in so an installed binary always has them.
#include <string_view>

namespace gaitcmp::detail {

struct PresetText {
    std::string_view name;
    std::string_view text;
};

inline constexpr PresetText kPresets[] = {
    {"paper", R"toml(# The paper's six two-vector joint angles (Skublewska-Paszowska & Smolka 2014, eq. 1), mapped onto
# Plug-in Gait markers as closely as the paper's anatomical descriptions allow. Interior angles:
# knee ~180 deg when straight, ankle ~90 deg at neutral, hip ~180 deg upright.
name = "paper"
description = "The paper's two-vector angles on Plug-in Gait markers (interior: knee ~180 straight, ankle ~90 neutral, hip ~180 upright)"

[points]
# Alternative labels of the same landmarks in other labs' files.
LASI = ["LASI", "L_ASIS", "l asis", "ASISl"]
RASI = ["RASI", "R_ASIS", "r asis", "ASISr"]
LTHI = ["LTHI", "L_THI", "l thigh"]
RTHI = ["RTHI", "R_THI", "r thigh"]
LKNE = ["LKNE", "L_FLE", "l knee 1"]
RKNE = ["RKNE", "R_FLE", "r knee 1"]
LTIB = ["LTIB", "LSHA", "L_TIB", "l shank"]
RTIB = ["RTIB", "RSHA", "R_TIB", "r shank"]
LANK = ["LANK", "L_FAL", "l ankle"]
RANK = ["RANK", "R_FAL", "r ankle"]
LHEE = ["LHEE", "L_FCC", "l heel"]
RHEE = ["RHEE", "R_FCC", "r heel"]
LTOE = ["LTOE", "L_FM2", "l toe"]
RTOE = ["RTOE", "R_FM2", "r toe"]
CLAV = ["CLAV", "STRN", "SJN"]

# Hip: "waist, chest, hip, knee". The waist -> chest vector is the trunk (ASIS -> clavicle); the
# hip -> knee vector is the thigh (thigh marker -> lateral knee). Upright they point opposite ways
# (~180 deg). Because it measures the thigh against the TRUNK, not the pelvis, and arccos is
# unsigned, it is not clinical hip flexion: trunk lean enters it, and hip extension folds back to
# the same values as flexion (README, "Angles").
[[angle]]
name = "LHip"
v1 = ["LASI", "CLAV"]
v2 = ["LTHI", "LKNE"]
clinical = { offset_deg = 180.0, sign = -1.0, name = "trunk-thigh flexion (unsigned)" }

# Knee: "hip, below the knee, shin, ankle". Read literally (hip -> knee against shin -> ankle) both
# vectors point down the leg and give the flexion (~0 deg straight), not the ~165 deg the paper's
# tables report; the first vector is therefore taken from the knee up to the thigh, which gives the
# interior angle (180 deg straight) the tables show.
[[angle]]
name = "LKnee"
v1 = ["LKNE", "LTHI"]
v2 = ["LTIB", "LANK"]
clinical = { offset_deg = 180.0, sign = -1.0, name = "knee flexion" }

# Ankle: "ankle, shin, heel, mid-foot": up the shank (ankle -> tibia marker) against the foot
# (heel -> toe marker on the second metatarsal head), ~90 deg at neutral.
[[angle]]
name = "LAnkle"
v1 = ["LANK", "LTIB"]
v2 = ["LHEE", "LTOE"]
clinical = { offset_deg = 90.0, sign = -1.0, name = "ankle dorsiflexion" }

[[angle]]
name = "RHip"
v1 = ["RASI", "CLAV"]
v2 = ["RTHI", "RKNE"]
clinical = { offset_deg = 180.0, sign = -1.0, name = "trunk-thigh flexion (unsigned)" }

[[angle]]
name = "RKnee"
v1 = ["RKNE", "RTHI"]
v2 = ["RTIB", "RANK"]
clinical = { offset_deg = 180.0, sign = -1.0, name = "knee flexion" }

[[angle]]
name = "RAnkle"
v1 = ["RANK", "RTIB"]
v2 = ["RHEE", "RTOE"]
clinical = { offset_deg = 90.0, sign = -1.0, name = "ankle dorsiflexion" }
)toml"},
    {"pig-sagittal", R"toml(# Plug-in Gait markers, vectors chosen to track Vicon's clinical sagittal angles (hip and knee
# flexion, ankle dorsiflexion); chosen by a search over marker pairs on the shared PiG trials
# (README, "Validation").
name = "pig-sagittal"
description = "Plug-in Gait markers, vectors chosen to track clinical sagittal hip/knee/ankle angles"

[points]
# Pelvis midline: mid-PSIS (or the sacrum marker) -> mid-ASIS, the pelvis's forward axis.
PSIS = { midpoint = [["LPSI", "SACR"], ["RPSI", "SACR"]] }
ASIS = { midpoint = ["LASI", "RASI"] }
# A point on the femur's long axis without a hip joint centre: the mean of ASIS, PSIS and twice the
# thigh wand (searched: this weighting tracks Vicon's knee flexion best on the shared trials).
LTHIGH = { midpoint = ["LASI", ["LPSI", "SACR"], "LTHI", "LTHI"] }
RTHIGH = { midpoint = ["RASI", ["RPSI", "SACR"], "RTHI", "RTHI"] }
# Foot: from between the heel and the lateral malleolus to the toe marker, close to Plug-in Gait's
# ankle-joint-centre -> toe foot axis.
LHEEL = { midpoint = ["LANK", "LHEE"] }
RHEEL = { midpoint = ["RANK", "RHEE"] }

# Hip: pelvis midline (mid-PSIS -> mid-ASIS) against thigh (ASIS -> lateral knee). The pelvis is the
# proximal segment of clinical hip flexion; the midline is insensitive to pelvic rotation, which the
# one-sided PSIS -> ASIS vector picks up. The offset (90 deg) leaves the pelvic tilt in, which the
# validation removes with the mean.
[[angle]]
name = "LHip"
v1 = ["PSIS", "ASIS"]
v2 = ["LASI", "LKNE"]
clinical = { offset_deg = 90.0, sign = -1.0, name = "hip flexion (+ pelvic tilt offset)" }

# Knee: up the thigh (knee -> thigh axis point) against down the shank (knee -> malleolus). The tibia
# wand is left out: its direction depends on how it was placed (|r| fell to 0.19 on PiG_Motion3).
[[angle]]
name = "LKnee"
v1 = ["LKNE", "LTHIGH"]
v2 = ["LKNE", "LANK"]
clinical = { offset_deg = 180.0, sign = -1.0, name = "knee flexion" }

# Ankle: up the shank (malleolus -> lateral knee) against the foot (heel/malleolus -> toe).
[[angle]]
name = "LAnkle"
v1 = ["LANK", "LKNE"]
v2 = ["LHEEL", "LTOE"]
clinical = { offset_deg = 90.0, sign = -1.0, name = "ankle dorsiflexion (+ foot offset)" }

[[angle]]
name = "RHip"
v1 = ["PSIS", "ASIS"]
v2 = ["RASI", "RKNE"]
clinical = { offset_deg = 90.0, sign = -1.0, name = "hip flexion (+ pelvic tilt offset)" }

[[angle]]
name = "RKnee"
v1 = ["RKNE", "RTHIGH"]
v2 = ["RKNE", "RANK"]
clinical = { offset_deg = 180.0, sign = -1.0, name = "knee flexion" }

[[angle]]
name = "RAnkle"
v1 = ["RANK", "RKNE"]
v2 = ["RHEEL", "RTOE"]
clinical = { offset_deg = 90.0, sign = -1.0, name = "ankle dorsiflexion (+ foot offset)" }
)toml"},
    {"helen-hayes", R"toml(# Helen Hayes marker set (Kadaba et al. 1990): ASIS, sacrum (VSAC), thigh and shank wands, lateral
# knee and malleolus, heel and toe. Same vector choices as pig-sagittal, with the sacrum marker for
# the back of the pelvis (the shank wand is not used, as in pig-sagittal).
name = "helen-hayes"
description = "Helen Hayes markers (VSAC, THI, KNE, SHA, ANK, HEE, TOE), sagittal vectors as pig-sagittal"

[points]
VSAC = ["VSAC", "SACR", "SACRUM"]
ASIS = { midpoint = ["LASI", "RASI"] }
LTHIGH = { midpoint = ["LASI", "VSAC", "LTHI", "LTHI"] }
RTHIGH = { midpoint = ["RASI", "VSAC", "RTHI", "RTHI"] }
LHEEL = { midpoint = ["LANK", "LHEE"] }
RHEEL = { midpoint = ["RANK", "RHEE"] }

# Hip: pelvis (sacrum -> ASIS) against thigh (ASIS -> lateral knee): the pelvis, not the trunk, is
# the proximal segment of clinical hip flexion. ~90 deg minus pelvic tilt when the thigh is vertical.
[[angle]]
name = "LHip"
v1 = ["VSAC", "ASIS"]
v2 = ["LASI", "LKNE"]
clinical = { offset_deg = 90.0, sign = -1.0, name = "hip flexion (+ pelvic tilt offset)" }

# Knee: up the thigh (knee -> thigh axis point) against down the shank (knee -> malleolus).
[[angle]]
name = "LKnee"
v1 = ["LKNE", "LTHIGH"]
v2 = ["LKNE", "LANK"]
clinical = { offset_deg = 180.0, sign = -1.0, name = "knee flexion" }

# Ankle: up the shank (malleolus -> lateral knee) against the foot (heel/malleolus -> toe).
[[angle]]
name = "LAnkle"
v1 = ["LANK", "LKNE"]
v2 = ["LHEEL", "LTOE"]
clinical = { offset_deg = 90.0, sign = -1.0, name = "ankle dorsiflexion (+ foot offset)" }

[[angle]]
name = "RHip"
v1 = ["VSAC", "ASIS"]
v2 = ["RASI", "RKNE"]
clinical = { offset_deg = 90.0, sign = -1.0, name = "hip flexion (+ pelvic tilt offset)" }

[[angle]]
name = "RKnee"
v1 = ["RKNE", "RTHIGH"]
v2 = ["RKNE", "RANK"]
clinical = { offset_deg = 180.0, sign = -1.0, name = "knee flexion" }

[[angle]]
name = "RAnkle"
v1 = ["RANK", "RKNE"]
v2 = ["RHEEL", "RTOE"]
clinical = { offset_deg = 90.0, sign = -1.0, name = "ankle dorsiflexion (+ foot offset)" }
)toml"},
};

}  // namespace gaitcmp::detail
