#pragma once
// The C3D parameter tree (C3D user guide, "The parameter section"): groups of typed, dimensioned
// parameters. Names are matched case-insensitively, as the format stores them in upper case.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gaitcmp {

enum class ParameterType : std::int8_t { Char = -1, Byte = 1, Int16 = 2, Float = 4 };

// "char", "byte", "int16" or "float" (the names of btkdump and ezc3d).
std::string_view to_string(ParameterType t) noexcept;

struct Parameter {
    std::string name;
    std::string description;
    ParameterType type = ParameterType::Int16;
    bool locked = false;
    std::vector<int> dims;           // C3D order: dims[0] varies fastest (string length for Char)
    std::vector<std::int32_t> ints;  // Byte (0..255) and Int16 (signed) values
    std::vector<float> floats;       // Float values
    std::string chars;               // Char data, every byte

    std::size_t element_count() const;  // product of dims (1 for a scalar)

    // Typed access. Numbers convert between Int16, Byte and Float; out-of-range index gives nullopt.
    std::optional<double> number(std::size_t i = 0) const;
    std::optional<int> integer(std::size_t i = 0) const;
    // Int16 read as unsigned 16-bit (C3D stores counts and offsets that way when they exceed 32767).
    std::optional<std::uint32_t> unsigned16(std::size_t i = 0) const;
    std::vector<double> numbers() const;
    // Char data split into dims[0]-wide strings, trailing blanks and NULs removed.
    std::vector<std::string> strings() const;
    std::string string() const;  // the whole Char payload, trailing blanks removed

    static Parameter make_strings(std::string name, const std::vector<std::string>& values,
                                  std::string description = {});
    static Parameter make_ints(std::string name, std::vector<std::int32_t> values,
                               std::string description = {});
    static Parameter make_floats(std::string name, std::vector<float> values,
                                 std::string description = {});
};

struct ParameterGroup {
    std::string name;
    std::string description;
    int id = 0;  // positive group number used in the file
    bool locked = false;
    std::vector<Parameter> parameters;

    const Parameter* find(std::string_view name) const;
    Parameter* find(std::string_view name);
};

class ParameterTree {
public:
    std::vector<ParameterGroup> groups;

    const ParameterGroup* group(std::string_view name) const;
    ParameterGroup* group(std::string_view name);
    const Parameter* find(std::string_view group, std::string_view name) const;
    // "GROUP:NAME" form.
    const Parameter* find(std::string_view qualified) const;

    // Creates the group when missing; replaces a parameter of the same name.
    Parameter& set(std::string_view group, Parameter parameter);
    void erase(std::string_view group, std::string_view name);

    std::optional<double> number(std::string_view group, std::string_view name, std::size_t i = 0) const;
    std::vector<std::string> strings(std::string_view group, std::string_view name) const;
    // Concatenates NAME, NAME2, NAME3, ... (the convention for LABELS, DESCRIPTIONS, SCALE, OFFSET
    // when more than 255 entries are needed).
    std::vector<std::string> strings_continued(std::string_view group, std::string_view name) const;
    std::vector<double> numbers_continued(std::string_view group, std::string_view name) const;
};

bool iequals(std::string_view a, std::string_view b) noexcept;

}  // namespace gaitcmp
