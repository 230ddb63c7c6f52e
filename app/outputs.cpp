// Output files written together (outputs.hpp).
#include "outputs.hpp"

#include <fmt/format.h>

#include <random>
#include <system_error>

#include "gaitcmp/error.hpp"
#include "gaitcmp/text.hpp"

namespace gaitcmp::cli {

namespace fs = std::filesystem;

OutputFiles::~OutputFiles() {
    std::error_code ignored;
    for (const auto& [tmp, final_path] : staged_) fs::remove(tmp, ignored);
}

fs::path OutputFiles::stage(const std::string& path) {
    // The same rule as every single write (resolve_output): a FIFO, device or open descriptor is
    // written in place; a symbolic link's target is the file replaced.
    const OutputTarget target = resolve_output(path);
    if (target.in_place) return path;
    std::random_device rd;
    const fs::path tmp = target.file.parent_path() /
                         fmt::format(".{}.part{:08x}{}", target.file.stem().string(), rd(), target.file.extension().string());
    staged_.emplace_back(tmp, target.file);
    return tmp;
}

void OutputFiles::commit() {
    for (auto it = staged_.begin(); it != staged_.end(); it = staged_.erase(it)) {
        std::error_code ec;
        fs::rename(it->first, it->second, ec);
        if (ec) throw Error(it->second.string(), "cannot write file: " + ec.message());
    }
}

}  // namespace gaitcmp::cli
