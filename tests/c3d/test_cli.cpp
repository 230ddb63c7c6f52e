// The inspect/export command-line contract: exit statuses, JSON/CSV shapes, escaping of untrusted
// labels, atomic outputs.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "gaitcmp/c3d.hpp"
#include "gaitcmp/export.hpp"
#include "test_support.hpp"

namespace gaitcmp {
namespace {

using testing::run;
using testing::shell_quote;

std::string cli() { return shell_quote(testing::cli_binary()); }

// A small trial with hostile labels: a spreadsheet formula, HTML, a quote and invalid UTF-8.
Trial hostile_trial() {
    Trial t;
    t.source = "hostile";
    t.point_rate_hz = 50;
    t.first_frame = 10;
    t.frame_count = 2;
    t.point_labels = {"=HYPERLINK(\"http://x\")", "<script>alert(1)</script>", "bad\xff\xfe"};
    t.allocate_points();
    for (std::size_t k = 0; k < 2; ++k) {  // marker 0 valid in both frames, others invalid
        t.valid[k] = 1;
        t.residual[k] = 0;
        t.xyz[3 * k] = 1.5f;
        t.xyz[3 * k + 1] = -2.0f;
        t.xyz[3 * k + 2] = static_cast<float>(k);
    }
    Event e;
    e.context = "Left";
    e.label = "+cmd|' /C calc'!A0";
    e.time_s = 0.2;
    e.frame_number = 11;
    t.events.push_back(e);
    return t;
}

TEST(Cli, BadCommandLineExitsOneWithOneLineNamingTheCommand) {
    EXPECT_EQ(run(cli() + " --no-such-flag").status, 1);
    EXPECT_EQ(run(cli()).status, 1);
    EXPECT_EQ(run(cli() + " export x.c3d --format xml").status, 1);
    const auto r = run(cli() + " export");
    EXPECT_EQ(r.status, 1);
    EXPECT_EQ(r.err, "gaitcmp: error: gaitcmp export: FILE is required (see gaitcmp export --help)\n");
    EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(Cli, BadInputExitsTwoWithOneLineNamingTheFile) {
    testing::TempDir dir;
    const auto empty = dir / "empty.c3d";
    write_file_atomic(empty, "");
    for (const std::string& f : {empty.string(), (dir / "missing.c3d").string()}) {
        const auto r = run(cli() + " inspect " + shell_quote(f));
        EXPECT_EQ(r.status, 2) << r.err;
        EXPECT_EQ(r.err.rfind("gaitcmp: error: " + f + ": ", 0), 0u) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    }
}

TEST(Cli, ExportJsonHasTheContractFields) {
    testing::TempDir dir;
    const auto f = dir / "h.c3d";
    write_c3d(hostile_trial(), f);
    const auto r = run(cli() + " export " + shell_quote(f.string()) + " --format json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);  // parses although a label is not UTF-8
    EXPECT_EQ(j["point_rate"].get<double>(), 50.0);
    EXPECT_EQ(j["first_frame"].get<int>(), 10);
    EXPECT_EQ(j["frames"].get<int>(), 2);
    ASSERT_EQ(j["point_labels"].size(), 3u);
    EXPECT_EQ(j["point_labels"][1].get<std::string>(), "<script>alert(1)</script>");
    ASSERT_EQ(j["points"].size(), 3u);
    EXPECT_EQ(j["points"][0][1], nlohmann::json::parse("[1.5,-2.0,1.0]"));
    EXPECT_TRUE(j["points"][1][0].is_null());
    EXPECT_TRUE(j.contains("analog_rate") && j.contains("analog_labels") && j.contains("analogs"));
    ASSERT_EQ(j["events"].size(), 1u);
    EXPECT_EQ(j["events"][0]["context"], "Left");
    EXPECT_EQ(j["events"][0]["frame"], 11);
    EXPECT_NEAR(j["events"][0]["time"].get<double>(), 0.2, 1e-6);
}

TEST(Cli, ExportCsvEscapesLabelsAndLeavesInvalidCellsEmpty) {
    testing::TempDir dir;
    const auto f = dir / "h.c3d";
    write_c3d(hostile_trial(), f);
    const auto out = dir / "out.csv";
    const auto r = run(cli() + " export " + shell_quote(f.string()) + " --format csv -o " + shell_quote(out.string()));
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string csv = testing::read_text(out);
    const std::string header = csv.substr(0, csv.find('\n'));
    // The formula label is quoted (it has a quote) and starts with an apostrophe inside the quotes.
    EXPECT_NE(header.find("\"'=HYPERLINK(\"\"http://x\"\")_x\""), std::string::npos) << header;
    EXPECT_EQ(header.rfind("frame,time_s,", 0), 0u);
    const std::string row1 = csv.substr(header.size() + 1, csv.find('\n', header.size() + 1) - header.size() - 1);
    EXPECT_EQ(row1, "10,0,1.5,-2,0,,,,,,");
}

TEST(Cli, ExportMarkersSelectsAndUnknownMarkerIsAnError) {
    testing::TempDir dir;
    const auto f = dir / "h.c3d";
    Trial t = hostile_trial();
    t.point_labels = {"LASI", "RASI", "LKNE"};
    write_c3d(t, f);
    auto r = run(cli() + " export " + shell_quote(f.string()) + " --markers LKNE,LASI");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["point_labels"], nlohmann::json::parse(R"(["LKNE","LASI"])"));
    r = run(cli() + " export " + shell_quote(f.string()) + " --markers NOPE");
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("NOPE"), std::string::npos);
}

TEST(Cli, FailedExportLeavesNoOutputFile) {
    testing::TempDir dir;
    const auto out = dir / "out.json";
    const auto r = run(cli() + " export /nonexistent.c3d -o " + shell_quote(out.string()));
    EXPECT_EQ(r.status, 2);
    EXPECT_FALSE(std::filesystem::exists(out));
    EXPECT_EQ(run(cli() + " export " + shell_quote((dir / "x.c3d").string()) + " -o /nonexistent-dir/out.json").status, 2);
}

TEST(Cli, InspectSummarisesFormatsFramesAndEvents) {
    GAITCMP_REQUIRE_SHARED(path, "c3d.org/sample01/Eb015si.c3d");
    const auto r = run(cli() + " inspect " + shell_quote(path.string()));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("MIPS processor, integer storage"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("1-450 (450 frames, 9.000 s)"), std::string::npos) << r.out;
    const auto j = nlohmann::json::parse(run(cli() + " inspect --json " + shell_quote(path.string())).out);
    EXPECT_EQ(j["processor"], "MIPS");
    EXPECT_EQ(j["point_rate"].get<double>(), 50.0);
    EXPECT_EQ(j["events"].size(), 3u);  // c3d.org sample01 readme: three header events
}

TEST(Cli, WarningsGoToStderr) {
    GAITCMP_REQUIRE_SHARED(path, "c3d.org/sample18/bad_parameter_section.c3d");
    const auto r = run(cli() + " inspect " + shell_quote(path.string()));
    EXPECT_EQ(r.status, 0);
    EXPECT_NE(r.err.find("gaitcmp: warning: " + path.string() + ": parameter section is damaged"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace gaitcmp
