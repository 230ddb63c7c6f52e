#pragma once
// The one error type of gaitcmp: what went wrong and where (file, and a byte offset when known).
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace gaitcmp {

class Error : public std::runtime_error {
public:
    Error(std::string file, std::string what, std::optional<std::uint64_t> byte_offset = std::nullopt);

    const std::string& file() const noexcept { return file_; }
    const std::string& problem() const noexcept { return problem_; }
    std::optional<std::uint64_t> byte_offset() const noexcept { return byte_offset_; }

private:
    std::string file_;
    std::string problem_;
    std::optional<std::uint64_t> byte_offset_;
};

}  // namespace gaitcmp
