// The comparison's figures (placeholder until gaitcmp/plot.hpp lands).
#include "gaitcmp/report.hpp"

namespace gaitcmp {

std::vector<FigureFile> write_figures(const std::filesystem::path&, const Recording&, const Recording&, const Comparison&) {
    return {};
}

}  // namespace gaitcmp
