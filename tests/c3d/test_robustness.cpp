// Damaged input: truncation at many offsets and random byte flips (fixed seed). Every case must give
// a trial (with warnings where data was lost) or a clean gaitcmp::Error; never a crash, a hang or a
// sanitizer report (this suite also runs under ASan + UBSan).
#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <random>

#include "gaitcmp/c3d.hpp"
#include "test_support.hpp"

namespace gaitcmp {
namespace {

std::vector<std::byte> slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::vector<char> c((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<std::byte> b(c.size());
    std::memcpy(b.data(), c.data(), c.size());
    return b;
}

// Reads and checks the trial's invariants: storage sizes agree with the counts.
void read_checked(std::span<const std::byte> bytes, const char* what) {
    try {
        const Trial t = read_c3d(bytes, what);
        ASSERT_EQ(t.xyz.size(), t.point_count() * t.frame_count * 3);
        ASSERT_EQ(t.valid.size(), t.point_count() * t.frame_count);
        ASSERT_EQ(t.analog.size(), t.analog_count() * t.analog_sample_count());
        for (const Event& e : t.events) { ASSERT_TRUE(std::isfinite(e.time_s)); }
        // Frame numbers stay within int: first_frame + frame_count - 1 does not overflow.
        ASSERT_GE(t.first_frame, 0);
        ASSERT_LE(static_cast<long long>(t.first_frame) + static_cast<long long>(t.frame_count) - 1,
                  static_cast<long long>(std::numeric_limits<int>::max()));
    } catch (const Error& e) {
        ASSERT_NE(std::string(e.what()).find(what), std::string::npos);
    }
}

TEST(C3dRobustness, TruncationAtManyOffsets) {
    for (const char* rel : {"c3d.org/sample01/Eb015si.c3d", "c3d.org/sample02/Dec_real.c3d", "pig/PiG_Motion-FlatFoot-One.c3d"}) {
        GAITCMP_REQUIRE_SHARED(path, rel);
        const auto bytes = slurp(path);
        for (std::size_t n = 0; n < bytes.size(); n += (n < 8192 ? 37 : 4099)) {
            SCOPED_TRACE(n);
            read_checked(std::span(bytes).first(n), "cut.c3d");
        }
    }
}

TEST(C3dRobustness, RandomByteFlipsWithFixedSeed) {
    std::mt19937 rng(20261213);
    for (const char* rel : {"c3d.org/sample01/Eb015vr.c3d", "c3d.org/sample08/TESTDPI.c3d", "pig/PiG_Motion-FlatFoot-One.c3d",
                            "others/badParameterOffset.c3d"}) {
        GAITCMP_REQUIRE_SHARED(path, rel);
        const auto original = slurp(path);
        // Flips concentrated in the header and parameter section, where they change the structure.
        const std::size_t hot = std::min<std::size_t>(original.size(), 512 * 12);
        for (int round = 0; round < 300; ++round) {
            auto bytes = original;
            const int flips = 1 + static_cast<int>(rng() % 8);
            for (int k = 0; k < flips; ++k) {
                const std::size_t at = (rng() % 4 == 0) ? rng() % bytes.size() : rng() % hot;
                bytes[at] = static_cast<std::byte>(rng() & 0xFF);
            }
            SCOPED_TRACE(round);
            read_checked(bytes, "flipped.c3d");
        }
    }
}

// Inputs the fuzzer found (fuzz/regressions), kept as regression tests.
TEST(C3dRobustness, FuzzRegressions) {
    const std::filesystem::path dir = std::filesystem::path(GAITCMP_SOURCE_DIR) / "fuzz" / "regressions";
    if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no fuzz regressions folder";
    int n = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        if (!e.is_regular_file() || e.path().extension() != ".bin") continue;
        SCOPED_TRACE(e.path().string());
        read_checked(slurp(e.path()), "regression.c3d");
        ++n;
    }
    if (n == 0) GTEST_SKIP() << "fuzz/regressions holds no reproducers";
}

}  // namespace
}  // namespace gaitcmp
