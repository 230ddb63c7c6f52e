#include "gaitcmp/error.hpp"

namespace gaitcmp {

namespace {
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

}  // namespace gaitcmp
