// Outputs in progress and output folders (output_folder.hpp).
#include "gaitcmp/output_folder.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <set>
#include <system_error>
#include <vector>

#include "gaitcmp/error.hpp"

namespace gaitcmp {

namespace fs = std::filesystem;

namespace {

struct Temporaries {
    std::recursive_mutex mutex;
    std::vector<fs::path> paths;
};

Temporaries& temporaries() {
    static Temporaries t;
    return t;
}

std::atomic<unsigned> g_folder_counter{0};
constexpr const char* kManifest = ".gaitcmp-output";

// A manifest line: the path's bytes, with '%', control bytes, blanks and bytes past ASCII written
// %XX, so any file name (a line break, invalid UTF-8) has exactly one line.
std::string encode_entry(const std::string& bytes) {
    std::string out;
    for (const char ch : bytes) {
        const auto b = static_cast<unsigned char>(ch);
        if (b <= 0x20 || b >= 0x7F || b == '%')
            out += fmt::format("%{:02X}", b);
        else
            out += ch;
    }
    return out;
}

// Every entry under `root`, relative, '/'-separated, folders ending with '/'; symbolic links are
// entries, not followed. Throws Error naming `shown` when the folder cannot be listed whole.
std::vector<std::string> entries_under(const fs::path& root, const std::string& shown) {
    std::vector<std::string> out;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(root, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        std::error_code sec;
        const bool folder = it->is_directory(sec) && !it->is_symlink(sec);
        out.push_back(it->path().lexically_relative(root).generic_string() + (folder ? "/" : ""));
    }
    if (ec) throw Error(shown, fmt::format("cannot list the existing output folder: {}; not replaced", ec.message()));
    std::sort(out.begin(), out.end());
    return out;
}

// Refuses (Error) unless `dir` is absent, an empty folder, or a `kind` output holding only what its
// manifest lists.
void check_replaceable(const fs::path& dir, const std::string& kind, const std::string& shown) {
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(dir, ec);
    if (!fs::exists(st)) return;
    if (!fs::is_directory(st)) throw Error(shown, "exists and is not a folder; not replaced");
    // The manifest first: a folder without one (a home folder, /usr) is refused without listing it.
    std::ifstream in(dir / kManifest, std::ios::binary);
    std::string first;
    if (!in || !std::getline(in, first) || first.rfind("gaitcmp output: ", 0) != 0) {
        if (fs::is_empty(dir, ec) && !ec) return;
        throw Error(shown, fmt::format("exists and is not a gaitcmp {} output (no {} in it); not replaced", kind, kManifest));
    }
    const std::vector<std::string> found = entries_under(dir, shown);
    if (first != "gaitcmp output: " + kind)
        throw Error(shown, fmt::format("holds a gaitcmp {} output, not a {} output; not replaced", first.substr(16), kind));
    std::set<std::string> listed;
    for (std::string line; std::getline(in, line);) listed.insert(line);
    for (const std::string& e : found)
        if (e != kManifest && !listed.contains(encode_entry(e)))
            throw Error(shown, fmt::format("holds {}, which gaitcmp did not write; not replaced (move it, or choose another "
                                           "folder)", e));
}

void write_manifest(const fs::path& staging, const std::string& kind, const std::string& shown) {
    std::string text = "gaitcmp output: " + kind + "\n";
    for (const std::string& e : entries_under(staging, shown)) text += encode_entry(e) + "\n";
    std::ofstream out(staging / kManifest, std::ios::binary);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) throw Error(shown, fmt::format("cannot write {} into the output folder", kManifest));
}

}  // namespace

void register_temporary(const fs::path& p) {
    Temporaries& t = temporaries();
    std::lock_guard lock(t.mutex);
    t.paths.push_back(p);
}

void release_temporary(const fs::path& p) {
    Temporaries& t = temporaries();
    std::lock_guard lock(t.mutex);
    for (auto it = t.paths.begin(); it != t.paths.end(); ++it)
        if (*it == p) {
            t.paths.erase(it);
            return;
        }
}

std::unique_lock<std::recursive_mutex> temporaries_lock() { return std::unique_lock(temporaries().mutex); }

void remove_temporaries_and_hold() noexcept {
    Temporaries& t = temporaries();
    t.mutex.lock();  // never unlocked: the process is ending
    for (const fs::path& p : t.paths) {
        std::error_code ignored;
        fs::remove_all(p, ignored);
    }
    t.paths.clear();
}

OutputFolder::OutputFolder(fs::path destination, std::string kind) : kind_(std::move(kind)) {
    const std::string shown = destination.string();
    std::error_code ec;
    fs::path d = fs::absolute(destination, ec).lexically_normal();
    if (ec) d = destination;
    if (!d.has_filename()) d = d.parent_path();  // "OUT/" names the folder OUT
    if (d.filename().empty() || d == d.root_path()) throw Error(shown, "is not a folder that can be written as a whole");
    // A link to a folder: the folder is the output (as a link's target is the file a single output
    // replaces), and the link keeps pointing at it.
    if (fs::is_symlink(fs::symlink_status(d, ec))) {
        const fs::path target = fs::canonical(d, ec);
        if (ec) throw Error(shown, "is a symbolic link to nothing; not replaced");
        d = target;
    }
    destination_ = d;
    check_replaceable(destination_, kind_, shown);
    const fs::path parent = destination_.parent_path();
    fs::create_directories(parent, ec);
    if (ec) throw Error(shown, fmt::format("cannot create the output folder's parent: {}", ec.message()));
    staging_ = parent / fmt::format(".{}.tmp-{}-{}", destination_.filename().string(), static_cast<long>(::getpid()), g_folder_counter++);
    register_temporary(staging_);  // before it exists: a signal in between leaves nothing
    if (!fs::create_directory(staging_, ec) || ec) {
        release_temporary(staging_);
        throw Error(shown, fmt::format("cannot create the output folder: {}", ec ? ec.message() : "it already exists"));
    }
    // Writable? (as root, permissions do not stop create_directory but may stop nothing else.)
    const fs::path probe = staging_ / ".probe";
    if (!std::ofstream(probe)) {
        fs::remove_all(staging_, ec);
        release_temporary(staging_);
        throw Error(shown, "cannot write into the output folder");
    }
    fs::remove(probe, ec);
}

OutputFolder::~OutputFolder() {
    if (committed_) return;
    std::error_code ec;
    fs::remove_all(staging_, ec);
    release_temporary(staging_);
}

void OutputFolder::commit() {
    const std::string shown = destination_.string();
    write_manifest(staging_, kind_, shown);
    std::error_code ec;
    fs::path old;
    {
        const auto lock = temporaries_lock();
        check_replaceable(destination_, kind_, shown);  // again: a file may have been added meanwhile
        if (fs::exists(fs::symlink_status(destination_, ec))) {
            old = destination_.parent_path() / fmt::format(".{}.old-{}-{}", destination_.filename().string(),
                                                           static_cast<long>(::getpid()), g_folder_counter++);
            fs::rename(destination_, old, ec);
            if (ec) throw Error(shown, fmt::format("cannot replace the previous output: {}", ec.message()));
            register_temporary(old);
        }
        fs::rename(staging_, destination_, ec);
        if (ec) {
            std::error_code ec2;
            if (!old.empty()) {
                fs::rename(old, destination_, ec2);
                release_temporary(old);
            }
            throw Error(shown, fmt::format("cannot move the output folder into place: {}", ec.message()));
        }
        release_temporary(staging_);
        committed_ = true;
    }
    if (!old.empty()) {
        fs::remove_all(old, ec);
        release_temporary(old);
    }
}

}  // namespace gaitcmp
