#include "gaitcmp/error.hpp"

#include <atomic>

namespace gaitcmp {

namespace {
std::atomic<Interface> current_interface{Interface::command_line};

std::string compose(const std::string& file, const std::string& what, std::optional<std::uint64_t> offset) {
    std::string s = file.empty() ? what : file + ": " + what;
    if (offset) s += " (at byte " + std::to_string(*offset) + ")";
    return s;
}
}  // namespace

Error::Error(std::string file, std::string what, std::optional<std::uint64_t> byte_offset)
    : std::runtime_error(compose(file, what, byte_offset)),
      file_(std::move(file)),
      problem_(std::move(what)),
      byte_offset_(byte_offset) {}

void set_interface(Interface interface) noexcept { current_interface.store(interface, std::memory_order_relaxed); }

std::string in_user_terms(std::string_view command_line, std::string_view python) {
    return std::string(current_interface.load(std::memory_order_relaxed) == Interface::python ? python : command_line);
}

}  // namespace gaitcmp
