#pragma once
// Option blocks shared by several commands, so their checks cannot drift apart.
#include <CLI/CLI.hpp>

namespace gaitcmp::cli {

// --max-gap N (0..100000 frames; 0: off) and --lowpass HZ (> 0; off by default): the marker
// processing of the paper's angles (`angles`, `compare`).
void add_marker_processing_options(CLI::App* cmd, int& max_gap_frames, double& lowpass_hz);

}  // namespace gaitcmp::cli
