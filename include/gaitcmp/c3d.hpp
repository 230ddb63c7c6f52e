#pragma once
// Reading and writing C3D files (https://www.c3d.org, "The C3D File Format User Guide").
#include <cstddef>
#include <filesystem>
#include <span>
#include <string>

#include "gaitcmp/error.hpp"
#include "gaitcmp/trial.hpp"

namespace gaitcmp {

// Reads a whole C3D file. Recoverable damage (truncated data, corrupt parameters, missing
// parameters) is reported in Trial::warnings; anything else throws gaitcmp::Error.
Trial read_c3d(const std::filesystem::path& path);
// The same, from bytes already in memory; `name` is used in messages.
Trial read_c3d(std::span<const std::byte> bytes, const std::string& name);

struct WriteOptions {
    Storage storage = Storage::Float;  // Intel float (default) or Intel integer
};

// Writes an Intel C3D file. The file appears complete or not at all (written to a temporary name,
// then renamed). Throws gaitcmp::Error on failure.
void write_c3d(const Trial& trial, const std::filesystem::path& path, const WriteOptions& options = {});
// The bytes write_c3d would write.
std::vector<std::byte> encode_c3d(const Trial& trial, const WriteOptions& options = {});

}  // namespace gaitcmp
