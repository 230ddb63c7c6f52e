// `gaitcmp forceplates` and `gaitcmp events --source forceplate` from the command line.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace gaitcmp {
namespace {

using testing::run;
using testing::shell_quote;

std::string cli() { return shell_quote(testing::cli_binary()); }

TEST(ForcePlatesCli, JsonHasTheIssuesKeysAndCsvOneRowPerSample) {
    GAITCMP_REQUIRE_SHARED(path, "pig/PiG_Motion-FlatFoot-Full.c3d");
    testing::TempDir dir;
    const auto r = run(cli() + " forceplates " + shell_quote(path.string()) + " -o " + shell_quote((dir / "p.json").string()));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(testing::read_text(dir / "p.json"));
    EXPECT_EQ(j["analog_rate"].get<double>(), 1000.0);
    ASSERT_EQ(j["plates"].size(), 2u);
    for (const auto& p : j["plates"]) {
        EXPECT_EQ(p["type"].get<int>(), 2);
        EXPECT_EQ(p["corners"].size(), 4u);
        for (const char* key : {"force", "moment", "cop", "free_moment"}) EXPECT_EQ(p[key].size(), 3150u) << key;
    }
    const auto c = run(cli() + " forceplates " + shell_quote(path.string()) + " --format csv");
    ASSERT_EQ(c.status, 0);
    EXPECT_EQ(std::count(c.out.begin(), c.out.end(), '\n'), 3151);
    EXPECT_EQ(c.out.rfind("sample,time_s,FP1_Fx,", 0), 0u);
}

TEST(ForcePlatesCli, FileWithoutPlatesIsAnErrorAndABadOptionExitsOne) {
    GAITCMP_REQUIRE_SHARED(path, "c3d.org/sample20/phasespace_sample.c3d");
    const auto r = run(cli() + " forceplates " + shell_quote(path.string()));
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("no usable force plate"), std::string::npos) << r.err;
    EXPECT_EQ(run(cli() + " forceplates " + shell_quote(path.string()) + " --format xml").status, 1);
}

TEST(ForcePlatesCli, EventsFromThePlates) {
    GAITCMP_REQUIRE_SHARED(path, "pig/PiG_Motion-FlatFoot-One.c3d");
    const auto r = run(cli() + " events " + shell_quote(path.string()) + " --source forceplate --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["source"], "forceplate");
    ASSERT_EQ(j["events"].size(), 2u);
    EXPECT_EQ(j["events"][0]["frame"].get<int>(), 405);  // Nexus: Right Foot Strike 405
    EXPECT_EQ(j["events"][1]["frame"].get<int>(), 488);  // Nexus: Right Foot Off 488
    EXPECT_NE(r.err.find("contact skipped: the left foot is on the plate's edge"), std::string::npos);
}

}  // namespace
}  // namespace gaitcmp
