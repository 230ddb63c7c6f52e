#pragma once
// The one error type of gaitcmp: what went wrong and where (file, and a byte offset when known).
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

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

// Who reads the messages. An error or a warning that names a way out ("give --set MarkerDiameter=16")
// spells it as the interface in use does: the command line's options by default, the Python module's
// keyword arguments once the module is imported (it calls set_interface in its init; docs/python.md).
enum class Interface { command_line, python };
void set_interface(Interface interface) noexcept;
// `command_line` or `python`, whichever interface is in use.
std::string in_user_terms(std::string_view command_line, std::string_view python);

}  // namespace gaitcmp
