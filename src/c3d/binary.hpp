#pragma once
// Byte-level decoding of the three C3D processor formats (C3D user guide, "Processor type"):
//  - Intel: little-endian integers, IEEE-754 floats;
//  - DEC (VAX): little-endian integers, VAX F_floating floats;
//  - MIPS (SGI): big-endian integers and IEEE-754 floats.
#include <bit>
#include <cstdint>
#include <cstring>

#include "gaitcmp/trial.hpp"

namespace gaitcmp::c3d_detail {

inline std::uint16_t load_u16_le(const std::byte* p) noexcept {
    return static_cast<std::uint16_t>(std::to_integer<unsigned>(p[0]) | (std::to_integer<unsigned>(p[1]) << 8));
}
inline std::uint16_t load_u16_be(const std::byte* p) noexcept {
    return static_cast<std::uint16_t>(std::to_integer<unsigned>(p[1]) | (std::to_integer<unsigned>(p[0]) << 8));
}
inline std::uint32_t load_u32_le(const std::byte* p) noexcept {
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap32(v);
    return v;
}

// VAX F_floating: the first 16-bit word holds sign, exponent and the high fraction bits, and the
// exponent bias makes the value four times the IEEE reading of the word-swapped bits. An exponent of
// zero is zero (or the reserved operand, which we also read as zero).
inline float vax_to_float(std::uint32_t le_bits) noexcept {
    const std::uint32_t ieee = (le_bits >> 16) | (le_bits << 16);
    if ((ieee & 0x7F800000u) == 0) return 0.0f;
    return std::bit_cast<float>(ieee) * 0.25f;
}

// Inverse of vax_to_float, for writing DEC files in tests.
inline std::uint32_t float_to_vax(float v) noexcept {
    if (v == 0.0f) return 0;
    const std::uint32_t ieee = std::bit_cast<std::uint32_t>(v * 4.0f);
    return (ieee >> 16) | (ieee << 16);
}

template <Processor P>
struct Codec;

template <>
struct Codec<Processor::Intel> {
    static std::uint16_t u16(const std::byte* p) noexcept { return load_u16_le(p); }
    static float f32(const std::byte* p) noexcept { return std::bit_cast<float>(load_u32_le(p)); }
};
template <>
struct Codec<Processor::Dec> {
    static std::uint16_t u16(const std::byte* p) noexcept { return load_u16_le(p); }
    static float f32(const std::byte* p) noexcept { return vax_to_float(load_u32_le(p)); }
};
template <>
struct Codec<Processor::Mips> {
    static std::uint16_t u16(const std::byte* p) noexcept { return load_u16_be(p); }
    static float f32(const std::byte* p) noexcept { return std::bit_cast<float>(__builtin_bswap32(load_u32_le(p))); }
};

// Run-time dispatch, for the header and parameter section (not the hot loops).
struct AnyCodec {
    Processor processor = Processor::Intel;
    std::uint16_t u16(const std::byte* p) const noexcept {
        return processor == Processor::Mips ? load_u16_be(p) : load_u16_le(p);
    }
    std::int16_t i16(const std::byte* p) const noexcept { return static_cast<std::int16_t>(u16(p)); }
    float f32(const std::byte* p) const noexcept {
        switch (processor) {
            case Processor::Dec: return Codec<Processor::Dec>::f32(p);
            case Processor::Mips: return Codec<Processor::Mips>::f32(p);
            case Processor::Intel: break;
        }
        return Codec<Processor::Intel>::f32(p);
    }
};

}  // namespace gaitcmp::c3d_detail
