// libFuzzer target: arbitrary bytes into the C3D reader. Anything but a Trial or a gaitcmp::Error
// (a crash, a hang, a sanitizer report, another exception) is a bug.
#include <cstddef>
#include <cstdint>
#include <span>

#include "gaitcmp/c3d.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        const gaitcmp::Trial t = gaitcmp::read_c3d(std::as_bytes(std::span(data, size)), "fuzz.c3d");
        // Touch the decoded storage so every byte the reader claims to have filled is read.
        volatile float sink = 0;
        for (float v : t.xyz) sink = sink + v;
        for (float v : t.analog) sink = sink + v;
        (void)sink;
    } catch (const gaitcmp::Error&) {
    }
    return 0;
}
