#pragma once
// Internals of the report layer, shared by its files (and reachable by its tests): the base64 of
// the report's images, the staged output folder, and the placeholders of the tables.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace gaitcmp {

// RFC 4648 base64 (the data: URIs of report.html).
std::string base64_encode(std::span<const std::uint8_t> bytes);

// A folder built beside its destination (".NAME.tmp-PID-N") and renamed onto it by commit(); removed
// with everything in it when destroyed uncommitted. An existing destination is replaced only when it
// is empty or holds a previous compare output (a summary.json and only known entries); otherwise the
// constructor throws gaitcmp::Error naming it, as it does when the parent folder cannot be written.
class StagedDir {
public:
    explicit StagedDir(std::filesystem::path destination);
    ~StagedDir();
    StagedDir(const StagedDir&) = delete;
    StagedDir& operator=(const StagedDir&) = delete;

    const std::filesystem::path& path() const noexcept { return staging_; }
    const std::filesystem::path& destination() const noexcept { return destination_; }
    void commit();

private:
    std::filesystem::path destination_;
    std::filesystem::path staging_;
    bool committed_ = false;
};

// Placeholders for a number that is not finite (gaitcmp::fixed_or): plain text and Markdown, HTML.
inline constexpr const char* kTextNone = "-";
inline constexpr const char* kHtmlNone = "–";

}  // namespace gaitcmp
