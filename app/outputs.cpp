// Output files written together (outputs.hpp).
#include "outputs.hpp"

#include <fmt/format.h>

#include <optional>
#include <set>
#include <random>
#include <system_error>

#include "gaitcmp/error.hpp"
#include "gaitcmp/output_folder.hpp"
#include "gaitcmp/text.hpp"

namespace gaitcmp::cli {

namespace fs = std::filesystem;

OutputFiles::~OutputFiles() {
    std::error_code ignored;
    for (const auto& [tmp, final_path] : staged_) {
        fs::remove(tmp, ignored);
        release_temporary(tmp);
    }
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
    register_temporary(tmp);  // removed if a signal ends the process
    return tmp;
}

void OutputFiles::commit() {
    const auto lock = temporaries_lock();
    for (auto it = staged_.begin(); it != staged_.end(); it = staged_.erase(it)) {
        std::error_code ec;
        fs::rename(it->first, it->second, ec);
        if (ec) throw Error(it->second.string(), "cannot write file: " + ec.message());
        release_temporary(it->first);
    }
}

namespace {

// The options marked by writes_file and reads_file. The command line is set up and parsed on the
// main thread before any work starts.
std::set<const CLI::Option*>& marked(bool output) {
    static std::set<const CLI::Option*> outputs, inputs;
    return output ? outputs : inputs;
}

// Where an output goes (a link's target), or nothing for one written in place or to stdout.
std::optional<fs::path> output_file(const std::string& value) {
    std::error_code ec;
    // A folder (compare -o DIR, batch -o OUT) is no file that could overwrite one.
    if (value.empty() || value == "-" || fs::is_directory(value, ec)) return std::nullopt;
    const OutputTarget target = resolve_output(value);
    if (target.in_place) return std::nullopt;
    const fs::path canonical = fs::weakly_canonical(fs::absolute(target.file, ec), ec);
    return ec ? target.file : canonical;
}

// An empty path names no file: a bad command line (status 1), not an input that cannot be opened.
CLI::Validator non_empty_path() {
    return CLI::Validator([](std::string& v) { return v.empty() ? std::string("the path is empty") : std::string(); }, "", "non-empty path");
}

}  // namespace

CLI::Option* writes_file(CLI::Option* o) {
    marked(true).insert(o);
    return o->check(non_empty_path());
}

CLI::Option* reads_file(CLI::Option* o) {
    marked(false).insert(o);
    return o->check(non_empty_path());
}

std::vector<std::string> input_files(const CLI::App& command) {
    std::vector<std::string> out;
    for (const CLI::Option* o : command.get_options())
        if (marked(false).contains(o))
            for (const std::string& value : o->results()) out.push_back(value);
    return out;
}

void refuse_option_names_as_files(const CLI::App& command) {
    for (const CLI::Option* o : command.get_options()) {
        if (!marked(true).contains(o) && !marked(false).contains(o)) continue;
        for (const std::string& value : o->results()) {
            std::error_code ec;
            if (value.size() < 2 || value[0] != '-' || fs::exists(value, ec) || !command.get_option_no_throw(value)) continue;
            throw CLI::ValidationError(o->get_name(), fmt::format("takes a file, not the option {} (an option needs its value before the next option)",
                                                                  sanitize_utf8(value)));
        }
    }
}

void refuse_clashing_paths(const CLI::App& command) {
    std::vector<std::pair<std::string, fs::path>> outputs;  // (value as given, file)
    std::vector<std::string> inputs;
    for (const CLI::Option* o : command.get_options()) {
        for (const std::string& value : o->results()) {
            if (marked(true).contains(o)) {
                if (const auto file = output_file(value)) outputs.emplace_back(value, *file);
            } else if (marked(false).contains(o)) {
                std::error_code ec;
                if (!value.empty() && fs::is_regular_file(value, ec)) inputs.push_back(value);
            }
        }
    }
    for (std::size_t i = 0; i < outputs.size(); ++i) {
        std::error_code ec;
        if (fs::exists(outputs[i].second, ec))
            for (const std::string& in : inputs)
                if (same_file(outputs[i].second, in))
                    throw CLI::ValidationError(fmt::format("the output {} is the input file {}: it would be overwritten",
                                                           sanitize_utf8(outputs[i].first), sanitize_utf8(in)));
        for (std::size_t j = 0; j < i; ++j)
            if (same_file(outputs[i].second, outputs[j].second))
                throw CLI::ValidationError(fmt::format("two outputs are the same file ({} and {})", sanitize_utf8(outputs[j].first),
                                                       sanitize_utf8(outputs[i].first)));
    }
}

}  // namespace gaitcmp::cli
