#pragma once
// Marker sets: which markers form the two vectors of each joint angle (docs/angles.md, "Marker sets").
// A marker set is a TOML document:
//
//   name = "my-lab"
//   description = "..."
//   [points]                                   # optional named endpoints, reusable below
//   LKJC = { midpoint = ["LKNE", "LKNM"] }      # a virtual point: the mean of several markers
//   LKNE = ["LKNE", "L_FLE", "l knee 1"]        # alternative labels of one landmark
//   [[angle]]
//   name = "LKnee"
//   v1 = ["LKNE", "LTHI"]                       # marker 1 -> marker 2
//   v2 = ["LTIB", "LANK"]                       # marker 3 -> marker 4
//   clinical = { offset_deg = 180.0, sign = -1.0, name = "knee flexion" }  # clinical = offset + sign * interior
//
// An endpoint is a label, a [points] name, an array of alternative labels, or a table
// { midpoint = [endpoint, ...] }. Labels match exactly, then case- and blank-insensitively, then
// ignoring a subject prefix ("Daphnee:LASI") on either side.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gaitcmp/trial.hpp"

namespace gaitcmp {

// One endpoint of a vector: a single landmark given by alternative labels (midpoint empty), or the
// mean of several endpoints (midpoint non-empty, alternatives empty).
struct PointSpec {
    std::string name;                       // [points] name or the first label, for messages
    std::vector<std::string> alternatives;  // labels of one landmark, tried in order
    std::vector<PointSpec> midpoint;        // a virtual point: the mean of these
};

struct VectorSpec {
    PointSpec from, to;
};

struct AngleSpec {
    std::string name;  // LHip, LKnee, ...
    VectorSpec v1, v2;
    // Clinical convention: clinical_deg = clinical_offset_deg + clinical_sign * interior_deg.
    double clinical_offset_deg = 180.0;
    double clinical_sign = -1.0;
    std::string clinical_name;  // e.g. "knee flexion"
};

struct MarkerSet {
    std::string name;
    std::string description;
    std::string source;  // "preset:NAME" or the file path
    std::string text;    // the TOML text it was parsed from
    std::vector<AngleSpec> angles;

    const AngleSpec* find(std::string_view angle_name) const;
};

// Parses a marker-set TOML text. `source` names it in errors. Throws gaitcmp::Error.
MarkerSet parse_markerset(std::string_view toml_text, const std::string& source);
// A preset name ("paper", "pig-sagittal", "helen-hayes") or a path to a .toml file.
MarkerSet load_markerset(const std::string& name_or_path);
// Whether load_markerset takes `name_or_path` for a file: it holds a '/' or ends in ".toml" (any case).
bool is_markerset_file(std::string_view name_or_path);

struct PresetInfo {
    std::string name;
    std::string description;
};
// The presets compiled into the library (the text of markersets/*.toml, embedded so an installed
// binary always has them).
std::vector<PresetInfo> markerset_presets();
// The TOML text of a preset; throws gaitcmp::Error listing the presets when unknown.
std::string_view markerset_preset_text(std::string_view name);

// A resolved endpoint: marker indices whose mean is the point.
struct ResolvedPoint {
    std::vector<std::size_t> markers;
};
// Resolves an endpoint on a trial. Throws gaitcmp::Error naming the angle, the labels tried and
// the trial's labels that look close.
ResolvedPoint resolve_point(const Trial& trial, const PointSpec& point, std::string_view angle_name,
                            std::string_view markerset_name);

}  // namespace gaitcmp
