// Option blocks shared by several commands (cli_options.hpp).
#include "cli_options.hpp"

#include <string>

namespace gaitcmp::cli {

void add_marker_processing_options(CLI::App* cmd, int& max_gap_frames, double& lowpass_hz) {
    cmd->add_option("--max-gap", max_gap_frames, "Fill marker gaps of at most this many frames by cubic spline (0: off)")
        ->check(CLI::Range(0, 100000))
        ->capture_default_str();
    cmd->add_option("--lowpass", lowpass_hz, "Zero-lag 4th-order Butterworth low-pass of the markers at HZ (default off)")
        ->check(CLI::Validator(
            [](std::string& v) {
                double hz = 0.0;
                try {
                    hz = std::stod(v);
                } catch (const std::exception&) {
                    return std::string("must be a frequency in Hz");
                }
                return hz > 0 && hz < 1e6 ? std::string() : std::string("must be a frequency above 0 Hz");
            },
            "HZ > 0"));
}

}  // namespace gaitcmp::cli
