#pragma once
// Helpers shared by the tests: where the shared data is, running the CLI, temporary folders.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "gaitcmp/trial.hpp"

namespace gaitcmp::testing {

// The shared data folder: $GAITCMP_SHARED_DATA, else ../shared/data beside the repository.
// nullopt when it does not exist.
std::optional<std::filesystem::path> shared_data();
// shared_data()/c3d/<relative>, or nullopt when the file is absent.
std::optional<std::filesystem::path> shared_c3d(const std::string& relative);

// The gaitcmp executable under test ($GAITCMP_BIN, set by ctest).
std::string cli_binary();

struct RunResult {
    int status = -1;
    std::string out;
    std::string err;
};
// Runs a shell command line and captures stdout and stderr.
RunResult run(const std::string& command_line);
std::string shell_quote(const std::string& s);

// A fresh empty folder under the system temp folder, removed at destruction.
class TempDir {
public:
    TempDir();
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& path() const { return path_; }
    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
    std::filesystem::path path_;
};

std::string read_text(const std::filesystem::path& p);

// The prefix of a command line that runs the CLI with the suppressions for the caches PLplot's
// drivers (cairo, fontconfig) keep for the process's lifetime (tests/compare/lsan.supp), which
// LeakSanitizer would otherwise report; ends with a blank.
std::string cli_env();

// A CSV text's cells, row by row (no quoting: the CLI's numeric tables).
std::vector<std::vector<std::string>> csv_rows(const std::string& text);
// Its columns of numbers by header name; empty cells are NaN.
std::map<std::string, std::vector<double>> csv_columns(const std::string& text);

// Puts a trial walking along +X on a treadmill: every marker is carried back along X at belt_mm_s
// (the belt; from frame 0), then the lab is turned about Z so the walk heads heading_deg from +X.
void to_treadmill(Trial& t, double belt_mm_s, double heading_deg);

// Marks a marker invalid from C3D frame `first` to frame `last` (inclusive; frames outside the
// trial are ignored): a marker gap.
void hide(Trial& t, std::size_t marker, int first, int last);

// The first of `lines` (warnings, say) that contains `text`, or "" when none does.
std::string first_containing(const std::vector<std::string>& lines, std::string_view text);

// A FIFO at `path`, read while something writes into it, without ever blocking: its read end is
// opened non-blocking before the writer starts, and read until finish() is called and the writer
// has closed it. A writer that never opens the FIFO (or replaced it with a file) leaves it empty
// rather than hanging the test.
class FifoReader {
public:
    explicit FifoReader(const std::filesystem::path& path);
    FifoReader(const FifoReader&) = delete;
    FifoReader& operator=(const FifoReader&) = delete;
    ~FifoReader();
    // Call when the writer is done: everything it wrote.
    std::string finish();

private:
    int fd_ = -1;
    std::atomic<bool> done_{false};
    std::string data_;
    std::thread thread_;
};

}  // namespace gaitcmp::testing

// Skips the current test, with a message, when the shared data file is absent.
#define GAITCMP_REQUIRE_SHARED(var, relative)                                                     \
    const auto var##_opt = ::gaitcmp::testing::shared_c3d(relative);                              \
    if (!var##_opt) GTEST_SKIP() << "shared data not found: " << relative                        \
                                 << " (set GAITCMP_SHARED_DATA to the shared data folder)";       \
    const std::filesystem::path var = *var##_opt
