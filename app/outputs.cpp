// Output files written together (outputs.hpp).
#include "outputs.hpp"

#include <fmt/format.h>

#include <random>
#include <system_error>

#include "gaitcmp/error.hpp"

namespace gaitcmp::cli {

namespace fs = std::filesystem;

OutputFiles::~OutputFiles() {
    std::error_code ignored;
    for (const auto& [tmp, final_path] : staged_) fs::remove(tmp, ignored);
}

fs::path OutputFiles::stage(const std::string& path) {
    const fs::path final_path(path);
    std::error_code ec;
    const fs::file_status st = fs::status(final_path, ec);
    if (fs::is_directory(st)) throw Error(path, "is a directory, not a file to write");
    if (fs::exists(st) && !fs::is_regular_file(st)) return final_path;
    std::random_device rd;
    const fs::path tmp = final_path.parent_path() / fmt::format(".{}.part{:08x}{}", final_path.stem().string(), rd(),
                                                                 final_path.extension().string());
    staged_.emplace_back(tmp, final_path);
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
