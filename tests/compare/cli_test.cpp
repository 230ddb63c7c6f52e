// `gaitcmp compare` end to end: on the two shared same-subject recordings, on synthetic ones, and on
// bad inputs. Asserts structure and invariants, never numbers copied from the program's output.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "gaitcmp/c3d.hpp"
#include "gaitcmp/markerset.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace gaitcmp::testing;  // the test helpers (tests/support)
using nlohmann::json;

const char* const kFull = "pig/PiG_Motion-FlatFoot-Full.c3d";
const char* const kOne = "pig/PiG_Motion-FlatFoot-One.c3d";
const std::vector<std::string> kJoints = {"LHip", "LKnee", "LAnkle", "RHip", "RKnee", "RAnkle"};

RunResult compare(const fs::path& a, const fs::path& b, const std::string& args) {
    return run(fmt::format("{}{} compare {} {} {}", cli_env(), shell_quote(cli_binary()), shell_quote(a.string()),
                           shell_quote(b.string()), args));
}

// Nothing but `keep` in `parent`: no staging folder left behind.
void expect_only(const fs::path& parent, const std::set<std::string>& keep) {
    for (const auto& e : fs::directory_iterator(parent))
        EXPECT_TRUE(keep.contains(e.path().filename().string())) << "left behind: " << e.path();
}

bool is_png(const fs::path& p) {
    const std::string s = read_text(p);
    return s.size() > 24 && s.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

// Invariants every joint's metrics obey, whatever the data.
void expect_metric_invariants(const json& m, const std::string& joint) {
    SCOPED_TRACE(joint);
    ASSERT_GT(m["samples"].get<int>(), 0);
    const double mean = m["mean_abs_diff_deg"], mx = m["max_abs_diff_deg"], rmsd = m["rmsd_deg"];
    const double off = m["mean_signed_diff_deg"], r = m["pearson_r"], at = m["max_abs_diff_at_pct"];
    EXPECT_GE(mean, 0.0);
    EXPECT_LE(mean, rmsd + 1e-9);  // mean |d| <= sqrt(mean d^2) <= max |d|
    EXPECT_LE(rmsd, mx + 1e-9);
    EXPECT_LE(std::abs(off), mean + 1e-9);
    EXPECT_LE(std::abs(r), 1.0);
    EXPECT_GE(at, 0.0);
    EXPECT_LE(at, 100.0);
    const double ra = m["rom_a_deg"], rb = m["rom_b_deg"];
    EXPECT_GE(ra, 0.0);
    EXPECT_GE(rb, 0.0);
    EXPECT_NEAR(m["rom_diff_deg"].get<double>(), ra - rb, 1e-9);
}

TEST(CompareCli, RealRecordingsOfTwoSubjectsGiveCompleteOutputs) {
    GAITCMP_REQUIRE_SHARED(full, kFull);
    GAITCMP_REQUIRE_SHARED(one, kOne);
    TempDir tmp;
    const fs::path out = tmp / "out";
    const RunResult r = compare(full, one, "-o " + shell_quote(out.string()));
    ASSERT_EQ(r.status, 0) << r.err;
    expect_only(tmp.path(), {"out"});
    for (const char* f : {"summary.json", "differences.csv", "tables.md", "tables.csv", "report.html", "plots"})
        EXPECT_TRUE(fs::exists(out / f)) << f;

    const json s = json::parse(read_text(out / "summary.json"));
    ASSERT_EQ(s["recordings"].size(), 2u);
    // -One's reading warning (its PROCESSING group repeats) is in the summary, not on stderr alone.
    ASSERT_FALSE(s["recordings"][1]["warnings"].empty());
    EXPECT_NE(s["recordings"][1]["warnings"][0].get<std::string>().find("appear more than once"), std::string::npos);
    EXPECT_NE(r.err.find("appear more than once"), std::string::npos);
    EXPECT_EQ(r.err.find("appear more than once"), r.err.rfind("appear more than once")) << "printed once";
    EXPECT_EQ(s["options"]["markerset"], "paper");
    EXPECT_EQ(s["options"]["time"], "scale");
    for (const auto& rec : s["recordings"]) {
        EXPECT_EQ(rec["markerset"], "paper");
        const int first = rec["first_frame"], last = first + rec["frames"].get<int>() - 1;
        for (const char* side : {"left", "right"}) {
            ASSERT_EQ(rec["cycles"][side].size(), 1u) << "the middle complete cycle of each side";
            const auto& c = rec["cycles"][side][0];
            EXPECT_GE(c["start_frame"].get<int>(), first);
            EXPECT_LE(c["end_frame"].get<int>(), last);
            EXPECT_LT(c["start_frame"].get<int>(), c["end_frame"].get<int>());
            EXPECT_NEAR(c["duration_s"].get<double>(), (c["end_frame"].get<int>() - c["start_frame"].get<int>()) / 100.0,
                        1e-9);
            // Walking: a stride lasts between 0.7 and 2 s.
            EXPECT_GT(c["duration_s"].get<double>(), 0.7);
            EXPECT_LT(c["duration_s"].get<double>(), 2.0);
        }
    }
    ASSERT_EQ(s["joints"].size(), kJoints.size());
    std::size_t max_samples = 0;
    for (const auto& name : kJoints) {
        ASSERT_TRUE(s["joints"].contains(name)) << name;
        const auto& m = s["joints"][name];
        expect_metric_invariants(m, name);
        const auto& al = m["alignment"];
        EXPECT_GE(al["k"].get<double>(), 1.0);
        // The aligned step has the longer cycle's frame count (paper eq. 5: resampled at its times).
        const std::string side = m["side"];
        const auto& ca = s["recordings"][0]["cycles"][side][0];
        const auto& cb = s["recordings"][1]["cycles"][side][0];
        const int fa = ca["end_frame"].get<int>() - ca["start_frame"].get<int>() + 1;
        const int fb = cb["end_frame"].get<int>() - cb["start_frame"].get<int>() + 1;
        EXPECT_EQ(al["samples"].get<int>(), std::max(fa, fb));
        EXPECT_NEAR(al["k"].get<double>(), static_cast<double>(std::max(fa, fb) - 1) / (std::min(fa, fb) - 1), 1e-12);
        max_samples = std::max(max_samples, al["samples"].get<std::size_t>());
    }
    // Same subject, same task: the knee curves (the largest, most repeatable sagittal motion) go
    // together, even though B walks more slowly (its strides are longer).
    for (const char* knee : {"LKnee", "RKnee"}) {
        EXPECT_GT(s["joints"][knee]["pearson_r"].get<double>(), 0.5) << knee;
        EXPECT_LT(s["joints"][knee]["mean_abs_diff_deg"].get<double>(), 20.0) << knee;
    }
    // Ranking: every joint once, most different first; the conclusion names the first and the last.
    ASSERT_EQ(s["ranking"].size(), kJoints.size());
    std::set<std::string> ranked;
    for (std::size_t i = 0; i < s["ranking"].size(); ++i) {
        ranked.insert(s["ranking"][i]["joint"].get<std::string>());
        if (i > 0) {
            EXPECT_GE(s["ranking"][i - 1]["mean_abs_diff_deg"].get<double>(), s["ranking"][i]["mean_abs_diff_deg"].get<double>());
        }
        EXPECT_EQ(s["ranking"][i]["mean_abs_diff_deg"], s["joints"][s["ranking"][i]["joint"].get<std::string>()]["mean_abs_diff_deg"]);
    }
    EXPECT_EQ(ranked.size(), kJoints.size());
    const std::string conclusion = s["conclusion"];
    EXPECT_EQ(conclusion.rfind("The ", 0), 0u) << conclusion;
    EXPECT_NE(conclusion.find("differs most"), std::string::npos) << conclusion;
    EXPECT_NE(conclusion.find("least"), std::string::npos) << conclusion;

    // differences.csv: header + one row per aligned sample; per joint A, B, |A - B| consistent.
    const auto rows = csv_rows(read_text(out / "differences.csv"));
    ASSERT_EQ(rows.size(), max_samples + 1);
    ASSERT_EQ(rows[0].size(), 2 + 3 * kJoints.size());
    EXPECT_EQ(rows[0][0], "sample");
    EXPECT_EQ(rows[0][1], "time_s");
    for (std::size_t i = 1; i < rows.size(); ++i) {
        EXPECT_NEAR(std::stod(rows[i][1]), static_cast<double>(i - 1) / 100.0, 1e-9);
        for (std::size_t j = 0; j < kJoints.size(); ++j) {
            const auto& a = rows[i][2 + 3 * j];
            const auto& b = rows[i][3 + 3 * j];
            const auto& d = rows[i][4 + 3 * j];
            if (a.empty() || b.empty()) continue;
            EXPECT_NEAR(std::stod(d), std::abs(std::stod(a) - std::stod(b)), 1e-6);
        }
    }

    // tables.csv: rows every 30 frames from each side's step start; frame A of the first row is the
    // cycle's first frame.
    const auto t = csv_rows(read_text(out / "tables.csv"));
    std::map<std::string, std::vector<std::vector<std::string>>> per_joint;
    for (std::size_t i = 1; i < t.size(); ++i) per_joint[t[i][1]].push_back(t[i]);
    for (const auto& name : kJoints) {
        const auto& jr = per_joint[name];
        const int n = s["joints"][name]["alignment"]["samples"];
        EXPECT_EQ(static_cast<int>(jr.size()), (n + 29) / 30) << name;
        const std::string side = s["joints"][name]["side"];
        EXPECT_EQ(std::stod(jr.at(0)[5]), s["recordings"][0]["cycles"][side][0]["start_frame"].get<double>());
        EXPECT_EQ(std::stod(jr.at(0)[7]), s["recordings"][1]["cycles"][side][0]["start_frame"].get<double>());
        for (std::size_t k = 0; k < jr.size(); ++k) EXPECT_EQ(jr[k][3], std::to_string(30 * k));
    }
    EXPECT_NE(read_text(out / "tables.md").find("## Table 6."), std::string::npos);

    // plots: PNG and SVG for each figure, at least the overlays, the whole trials and the panel.
    std::set<std::string> pngs, svgs;
    for (const auto& e : fs::directory_iterator(out / "plots")) {
        const auto name = e.path().stem().string();
        if (e.path().extension() == ".png") {
            pngs.insert(name);
            EXPECT_TRUE(is_png(e.path())) << e.path();
        } else if (e.path().extension() == ".svg") {
            svgs.insert(name);
            EXPECT_NE(read_text(e.path()).find("<svg"), std::string::npos) << e.path();
        }
    }
    EXPECT_EQ(pngs, svgs);
    EXPECT_GE(pngs.size(), kJoints.size() + 3);
    for (const auto& name : kJoints) EXPECT_TRUE(pngs.contains("overlay_" + name)) << name;
    EXPECT_TRUE(pngs.contains("summary_panel"));

    const std::string html = read_text(out / "report.html");
    EXPECT_NE(html.find("PiG_Motion-FlatFoot-One.c3d -o"), std::string::npos) << "the command line is in the report";
    std::size_t imgs = 0;
    for (std::size_t p = html.find("<img "); p != std::string::npos; p = html.find("<img ", p + 1)) ++imgs;
    EXPECT_EQ(imgs, pngs.size());

    // stdout: the aligned table (a line per joint) and the conclusion.
    for (const auto& name : kJoints) EXPECT_NE(r.out.find("\n" + name + " "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(conclusion), std::string::npos);

    // The report in a real browser: renders, every image decodes.
    const std::string script = std::string(GAITCMP_SOURCE_DIR) + "/tests/compare/browser_check.sh";
    const auto br = run(fmt::format("{} {} {} {}", shell_quote(script), shell_quote((out / "report.html").string()),
                                    shell_quote((tmp / "browser").string()), pngs.size()));
    if (br.status == 77) {
        GTEST_SKIP() << "chromium not available";
    }
    EXPECT_EQ(br.status, 0) << br.out << br.err;
    EXPECT_NE(br.out.find(fmt::format("images decoded: {} of {}", pngs.size(), pngs.size())), std::string::npos) << br.out;
    // The browser decoded each image at the size its PNG header states (IHDR width and height).
    for (const auto& name : pngs) {
        const std::string png = read_text(out / "plots" / (name + ".png"));
        auto be32 = [&](std::size_t at) {
            return (static_cast<unsigned>(static_cast<unsigned char>(png[at])) << 24) |
                   (static_cast<unsigned>(static_cast<unsigned char>(png[at + 1])) << 16) |
                   (static_cast<unsigned>(static_cast<unsigned char>(png[at + 2])) << 8) |
                   static_cast<unsigned>(static_cast<unsigned char>(png[at + 3]));
        };
        const std::string expected = fmt::format("fig-{}={}x{}", name, be32(16), be32(20));
        EXPECT_NE(br.out.find(expected), std::string::npos) << expected << " not in " << br.out;
    }
    // Keep a copy of the screenshot for a person to look at.
    std::error_code ec;
    fs::copy_file(tmp / "browser" / "screenshot.png", fs::temp_directory_path() / "gaitcmp-compare-report-screenshot.png",
                  fs::copy_options::overwrite_existing, ec);

    // Stable: the same command gives the same numbers.
    const fs::path out2 = tmp / "out2";
    ASSERT_EQ(compare(full, one, "--no-plots -o " + shell_quote(out2.string())).status, 0);
    const json s2 = json::parse(read_text(out2 / "summary.json"));
    EXPECT_EQ(s2["joints"], s["joints"]);
    EXPECT_EQ(read_text(out2 / "differences.csv"), read_text(out / "differences.csv"));
    EXPECT_FALSE(fs::exists(out2 / "plots"));
}

TEST(CompareCli, ExplicitRangesAreExactlyTheFramesAsked) {
    GAITCMP_REQUIRE_SHARED(full, kFull);
    GAITCMP_REQUIRE_SHARED(one, kOne);
    // Different lengths on purpose: 101 and 121 frames.
    const RunResult r = compare(full, one, "--range-a 250:350 --range-b 400:520 --format json --no-plots");
    ASSERT_EQ(r.status, 0) << r.err;
    const json s = json::parse(r.out);
    EXPECT_EQ(s["options"]["cycle"], "range");
    for (const char* side : {"left", "right"}) {
        EXPECT_EQ(s["recordings"][0]["cycles"][side][0]["start_frame"], 250);
        EXPECT_EQ(s["recordings"][0]["cycles"][side][0]["end_frame"], 350);
        EXPECT_EQ(s["recordings"][1]["cycles"][side][0]["start_frame"], 400);
        EXPECT_EQ(s["recordings"][1]["cycles"][side][0]["end_frame"], 520);
    }
    EXPECT_TRUE(s["recordings"][0]["explicit_range"].get<bool>());
    for (const auto& name : kJoints) {
        const auto& al = s["joints"][name]["alignment"];
        EXPECT_EQ(al["samples"], 121) << name;
        EXPECT_EQ(al["reference"], "B");
        EXPECT_DOUBLE_EQ(al["k"].get<double>(), 120.0 / 100.0);
    }
    // Tables: frame B runs 400, 430, ... (B is the reference); frame A = 250 + offset / k.
    TempDir tmp;
    ASSERT_EQ(compare(full, one, "--range-a 250:350 --range-b 400:520 --no-plots -o " + shell_quote((tmp / "o").string())).status, 0);
    const auto t = csv_rows(read_text(tmp / "o" / "tables.csv"));
    ASSERT_GT(t.size(), 5u);
    EXPECT_EQ(t[1][1], "LHip");
    for (std::size_t k = 0; k < 5; ++k) {
        EXPECT_EQ(std::stod(t[1 + k][7]), 400.0 + 30.0 * static_cast<double>(k));
        EXPECT_NEAR(std::stod(t[1 + k][5]), 250.0 + 30.0 * static_cast<double>(k) / 1.2, 1e-6);
    }
    // Outside the trial: a clear error.
    const RunResult bad = compare(full, one, "--range-a 1:100 --range-b 400:520");
    EXPECT_EQ(bad.status, 2);
    EXPECT_NE(bad.err.find("gaitcmp: error: "), std::string::npos);
    EXPECT_NE(bad.err.find("not within the trial"), std::string::npos) << bad.err;
}

TEST(CompareCli, NormalizeAndAllCycles) {
    GAITCMP_REQUIRE_SHARED(full, kFull);
    GAITCMP_REQUIRE_SHARED(one, kOne);
    TempDir tmp;
    const RunResult r = compare(full, one, "--time normalize --cycle all -o " + shell_quote((tmp / "o").string()));
    ASSERT_EQ(r.status, 0) << r.err;
    const json s = json::parse(read_text(tmp / "o" / "summary.json"));
    for (const auto& name : kJoints) {
        const auto& m = s["joints"][name];
        expect_metric_invariants(m, name);
        EXPECT_EQ(m["samples"], 101);
        const std::string side = m["side"];
        EXPECT_EQ(m["cycles_a"].get<std::size_t>(), s["recordings"][0]["cycles"][side].size());
        EXPECT_EQ(m["cycles_b"].get<std::size_t>(), s["recordings"][1]["cycles"][side].size());
        for (const char* k : {"cmc", "cmc_within_a", "cmc_within_b"}) {
            ASSERT_TRUE(m.contains(k)) << k;
            if (!m[k].is_null()) {
                EXPECT_GE(m[k].get<double>(), 0.0);
                EXPECT_LE(m[k].get<double>(), 1.0);
            }
        }
    }
    // The Full trial has more than one complete cycle on each side, so its within-CMC exists.
    EXPECT_GT(s["joints"]["LKnee"]["cycles_a"].get<int>(), 1);
    EXPECT_FALSE(s["joints"]["LKnee"]["cmc_within_a"].is_null());
    EXPECT_FALSE(s["joints"]["LKnee"]["mean_sd_a_deg"].is_null());
    const auto rows = csv_rows(read_text(tmp / "o" / "differences.csv"));
    ASSERT_EQ(rows.size(), 102u);
    EXPECT_EQ(rows[0][0], "percent");
    EXPECT_NE(r.out.find("CMC"), std::string::npos);
}

TEST(CompareCli, SyntheticRecordingsAndSelfComparison) {
    TempDir tmp;
    const std::string bin = shell_quote(cli_binary());
    ASSERT_EQ(run(fmt::format("{} synth -o {} --seed 1 --variation 0.5", bin, shell_quote((tmp / "a.c3d").string()))).status, 0);
    ASSERT_EQ(run(fmt::format("{} synth -o {} --seed 2 --variation 0.5", bin, shell_quote((tmp / "b.c3d").string()))).status, 0);
    const RunResult r = compare(tmp / "a.c3d", tmp / "b.c3d", "--no-plots -o " + shell_quote((tmp / "o").string()));
    ASSERT_EQ(r.status, 0) << r.err;
    const json s = json::parse(read_text(tmp / "o" / "summary.json"));
    for (const auto& name : kJoints) expect_metric_invariants(s["joints"][name], name);
    // A recording against itself: no difference at all, r = 1 (where defined), k = 1.
    const RunResult self = compare(tmp / "a.c3d", tmp / "a.c3d", "--format json --no-plots");
    ASSERT_EQ(self.status, 0) << self.err;
    const json z = json::parse(self.out);
    for (const auto& name : kJoints) {
        const auto& m = z["joints"][name];
        EXPECT_EQ(m["mean_abs_diff_deg"].get<double>(), 0.0) << name;
        EXPECT_EQ(m["max_abs_diff_deg"].get<double>(), 0.0) << name;
        EXPECT_EQ(m["alignment"]["k"].get<double>(), 1.0) << name;
        EXPECT_NEAR(m["pearson_r"].get<double>(), 1.0, 1e-12) << name;
    }
}

// Every bad input: status 2, "gaitcmp: error: FILE: what", and no output folder at all.
void expect_clean_failure(const RunResult& r, const fs::path& parent, const std::string& message_part) {
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(r.err.find("gaitcmp: error: ") != std::string::npos, true) << r.err;
    EXPECT_NE(r.err.find(message_part), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(parent / "out"));
    for (const auto& e : fs::directory_iterator(parent))
        EXPECT_EQ(e.path().filename().string().find(".out."), std::string::npos) << "left behind: " << e.path();
}

// An angle of the marker set that one file's markers cannot give (the paper's hip is trunk-thigh,
// and Gait.c3d's Helen Hayes set has no CLAV; neither have the lower-body Motion3 trials) is left
// out of the comparison with warnings naming the marker and the file; the other joints are
// compared. A file that can give no angle at all fails cleanly, saying what to do.
TEST(CompareCli, AnAngleAFileCannotGiveIsLeftOutAndNoAngleAtAllFailsCleanly) {
    GAITCMP_REQUIRE_SHARED(full, kFull);
    GAITCMP_REQUIRE_SHARED(hh, "others/Gait.c3d");
    GAITCMP_REQUIRE_SHARED(cube, "others/MyCube.c3d");
    TempDir tmp;
    const RunResult r = compare(full, hh, "-o " + shell_quote((tmp / "out").string()));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("angle 'LHip' needs marker CLAV"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("LHip is not compared: it has no value in " + hh.string()), std::string::npos) << r.err;
    const json s = json::parse(read_text(tmp / "out" / "summary.json"));
    EXPECT_FALSE(s["joints"].contains("LHip"));
    EXPECT_FALSE(s["joints"].contains("RHip"));
    for (const char* joint : {"LKnee", "LAnkle", "RKnee", "RAnkle"}) EXPECT_TRUE(s["joints"].contains(joint)) << joint;
    fs::create_directories(tmp / "f");
    const RunResult none = compare(full, cube, "-o " + shell_quote((tmp / "f" / "out").string()));
    expect_clean_failure(none, tmp / "f", "MyCube.c3d");
    EXPECT_NE(none.err.find("no angle of this marker set can be computed"), std::string::npos) << none.err;
}

// In a set, a trial that cannot give an angle is left out of that angle only: the paper's hip of
// {Full, Gait.c3d} vs {One} is Full's against One's (Gait.c3d has no CLAV), exactly as {Full} vs
// {One} gives it, while its knees and ankles pool both trials.
TEST(CompareCli, ASetTrialWithoutAnAnglesMarkersIsLeftOutOfThatAngleOnly) {
    GAITCMP_REQUIRE_SHARED(full, kFull);
    GAITCMP_REQUIRE_SHARED(one, kOne);
    GAITCMP_REQUIRE_SHARED(hh, "others/Gait.c3d");
    TempDir tmp;
    const RunResult pooled = compare(full, hh, fmt::format("--vs {} -o {}", shell_quote(one.string()), shell_quote((tmp / "p").string())));
    ASSERT_EQ(pooled.status, 0) << pooled.err;
    EXPECT_NE(pooled.err.find("LHip is compared without " + hh.string() + ": it has no value there"), std::string::npos) << pooled.err;
    const RunResult alone = run(fmt::format("{}{} compare {} --vs {} -o {}", cli_env(), shell_quote(cli_binary()), shell_quote(full.string()),
                                            shell_quote(one.string()), shell_quote((tmp / "a").string())));
    ASSERT_EQ(alone.status, 0) << alone.err;
    const json p = json::parse(read_text(tmp / "p" / "summary.json")), a = json::parse(read_text(tmp / "a" / "summary.json"));
    for (const char* joint : {"LHip", "RHip"}) {
        ASSERT_TRUE(p["joints"].contains(joint)) << joint;
        EXPECT_EQ(p["joints"][joint]["cycles_a"], a["joints"][joint]["cycles_a"]) << joint;
        EXPECT_DOUBLE_EQ(p["joints"][joint]["mean_abs_diff_deg"].get<double>(), a["joints"][joint]["mean_abs_diff_deg"].get<double>()) << joint;
    }
    for (const char* joint : {"LKnee", "RKnee"})
        EXPECT_GT(p["joints"][joint]["cycles_a"].get<int>(), a["joints"][joint]["cycles_a"].get<int>()) << joint;
}

TEST(CompareCli, NoCompleteCycleFailsCleanly) {
    TempDir tmp;
    const std::string bin = shell_quote(cli_binary());
    ASSERT_EQ(run(fmt::format("{} synth -o {}", bin, shell_quote((tmp / "long.c3d").string()))).status, 0);
    // The same walk with only its first foot strike of each foot: no cycle ends.
    gaitcmp::Trial t = gaitcmp::read_c3d(tmp / "long.c3d");
    std::vector<gaitcmp::Event> kept;
    std::set<std::string> seen;
    for (const auto& e : t.events)
        if (e.label == "Foot Strike" && seen.insert(e.context).second) kept.push_back(e);
    ASSERT_EQ(kept.size(), 2u);
    t.events = kept;
    gaitcmp::write_c3d(t, tmp / "short.c3d");
    fs::create_directories(tmp / "w");
    const RunResult r = compare(tmp / "long.c3d", tmp / "short.c3d", "-o " + shell_quote((tmp / "w" / "out").string()));
    expect_clean_failure(r, tmp / "w", "short.c3d");
    EXPECT_NE(r.err.find("cycle"), std::string::npos) << r.err;
}

// `trial` without its events and with `marker` never valid, written to `path`: a foot whose
// marker was lost before the recording.
fs::path without_marker(const fs::path& from, const std::string& marker, const fs::path& path) {
    gaitcmp::Trial t = gaitcmp::read_c3d(from);
    t.events.clear();
    if (!marker.empty())
        for (std::size_t f = 0; f < t.frame_count; ++f) t.set_invalid(*t.find_marker(marker), f);
    gaitcmp::write_c3d(t, path);
    return path;
}

// A toe marker lost on one foot: that foot has no events, so its side is left out with a warning
// naming the joints and the file, and the other side is compared exactly as without the loss (its
// events do not depend on the other foot's markers). Lost on both recordings' opposite feet: no side
// is left to compare, a clean failure.
TEST(CompareCli, AFootWithLostMarkersLeavesOutOnlyItsSide) {
    GAITCMP_REQUIRE_SHARED(full, kFull);
    GAITCMP_REQUIRE_SHARED(one, kOne);
    TempDir tmp;
    const fs::path intact = without_marker(full, "", tmp / "intact.c3d");
    const fs::path no_left = without_marker(full, "LTOE", tmp / "no_left_toe.c3d");
    const RunResult r = compare(no_left, one, "-o " + shell_quote((tmp / "out").string()));
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string why = "the left side is not compared (LHip, LKnee, LAnkle): " + no_left.string() +
                            " has no complete gait cycle on that side";
    EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
    const json s = json::parse(read_text(tmp / "out" / "summary.json"));
    EXPECT_NE(std::find(s["warnings"].begin(), s["warnings"].end(), why), s["warnings"].end()) << s["warnings"].dump();
    std::set<std::string> joints;
    for (const auto& [name, _] : s["joints"].items()) joints.insert(name);
    EXPECT_EQ(joints, (std::set<std::string>{"RHip", "RKnee", "RAnkle"}));
    EXPECT_EQ(s["ranking"].size(), 3u);

    const RunResult ref = compare(intact, one, "--side right -o " + shell_quote((tmp / "ref").string()));
    ASSERT_EQ(ref.status, 0) << ref.err;
    const json sr = json::parse(read_text(tmp / "ref" / "summary.json"));
    EXPECT_EQ(s["recordings"][0]["cycles"]["right"], sr["recordings"][0]["cycles"]["right"]);
    EXPECT_TRUE(s["recordings"][0]["cycles"]["left"].empty());
    for (const std::string name : {"RHip", "RKnee", "RAnkle"}) {
        SCOPED_TRACE(name);
        for (const char* metric : {"mean_abs_diff_deg", "max_abs_diff_deg", "rmsd_deg", "pearson_r"})
            EXPECT_DOUBLE_EQ(s["joints"][name][metric].get<double>(), sr["joints"][name][metric].get<double>()) << metric;
    }
    EXPECT_EQ(s["conclusion"], sr["conclusion"]);

    // An angle without a side (a user marker set's trunk angle) is cut into the side both recordings
    // have (the right here), whichever recording comes first; not left out with the left side.
    const fs::path toml = tmp / "trunk.toml";
    std::ofstream(toml) << std::string(gaitcmp::markerset_preset_text("paper")) + "\n[[angle]]\nname = \"Trunk\"\n"
                                                                                  "v1 = [\"LASI\", \"CLAV\"]\nv2 = [\"RASI\", \"CLAV\"]\n";
    for (const auto& [first, second] : {std::pair{intact, no_left}, std::pair{no_left, intact}}) {
        const fs::path out = tmp / ("trunk_" + first.stem().string());
        const RunResult t = compare(first, second, "--markerset " + shell_quote(toml.string()) + " -o " + shell_quote(out.string()));
        ASSERT_EQ(t.status, 0) << t.err;
        const json st = json::parse(read_text(out / "summary.json"));
        ASSERT_TRUE(st["joints"].contains("Trunk")) << st["warnings"].dump();
        EXPECT_EQ(st["joints"]["Trunk"]["side"], "right");
        EXPECT_EQ(t.err.find("LAnkle, Trunk"), std::string::npos) << t.err;
    }

    const fs::path no_right = without_marker(one, "RTOE", tmp / "no_right_toe.c3d");
    fs::create_directories(tmp / "w");
    const RunResult none = compare(no_left, no_right, "-o " + shell_quote((tmp / "w" / "out").string()));
    expect_clean_failure(none, tmp / "w", "no side has a complete gait cycle in both recordings");
}

// A heel marker lost on one foot, its lateral malleolus seen: the malleolus stands in for the events
// (docs/events.md, "No heel marker"), so that side's hip and knee are still compared, with the
// warning, on a cycle within 2 frames of the one Nexus marked (L FS 203 -> 306); its ankle angle
// (heel to toe, the paper's foot) has no value and is left out, with a warning.
TEST(CompareCli, AHeelLostWithItsMalleolusSeenIsStillCompared) {
    GAITCMP_REQUIRE_SHARED(full, kFull);
    GAITCMP_REQUIRE_SHARED(one, kOne);
    TempDir tmp;
    const fs::path no_left = without_marker(full, "LHEE", tmp / "no_left_heel.c3d");
    const RunResult r = compare(no_left, one, "-o " + shell_quote((tmp / "out").string()));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("LHEE has no valid sample: the ankle marker LANK (lateral malleolus) stands in for it"), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("LAnkle is not compared: it has no value in " + no_left.string()), std::string::npos) << r.err;
    const json s = json::parse(read_text(tmp / "out" / "summary.json"));
    std::set<std::string> joints;
    for (const auto& [name, _] : s["joints"].items()) joints.insert(name);
    EXPECT_EQ(joints, (std::set<std::string>{"LHip", "LKnee", "RHip", "RKnee", "RAnkle"}));
    const auto& left = s["recordings"][0]["cycles"]["left"];
    ASSERT_EQ(left.size(), 1u) << left.dump();
    EXPECT_LE(std::abs(left[0]["start_frame"].get<int>() - 203), 2) << left.dump();
    EXPECT_LE(std::abs(left[0]["end_frame"].get<int>() - 306), 2) << left.dump();
}

// A recording without one leg's markers at all (never placed: the labels are not in the file) is
// compared on the other with --side: the left angles are not computed, so their markers are not
// asked for. The right side's numbers equal the intact file's --side right comparison.
TEST(CompareCli, SideRightNeedsOnlyTheRightLegsMarkers) {
    GAITCMP_REQUIRE_SHARED(full, kFull);
    GAITCMP_REQUIRE_SHARED(one, kOne);
    TempDir tmp;
    gaitcmp::Trial t = gaitcmp::read_c3d(full);
    t.events.clear();
    for (auto& label : t.point_labels)
        if (label == "LKNE" || label == "LANK" || label == "LTOE") label = "X" + label;
    const fs::path no_left = tmp / "no_left_leg.c3d";
    gaitcmp::write_c3d(t, no_left);
    const fs::path intact = without_marker(full, "", tmp / "intact.c3d");
    // Both sides asked for: the left angles have no value in that file (and its left foot no
    // events), so the left side is left out, with warnings, and the right side is compared as with
    // --side right.
    const RunResult both = compare(no_left, one, "-o " + shell_quote((tmp / "both").string()));
    ASSERT_EQ(both.status, 0) << both.err;
    EXPECT_NE(both.err.find("needs marker LKNE"), std::string::npos) << both.err;
    EXPECT_NE(both.err.find("the left side is not compared (LHip, LKnee, LAnkle)"), std::string::npos) << both.err;
    const RunResult r = compare(no_left, one, "--side right -o " + shell_quote((tmp / "out").string()));
    ASSERT_EQ(r.status, 0) << r.err;
    const RunResult ref = compare(intact, one, "--side right -o " + shell_quote((tmp / "ref").string()));
    ASSERT_EQ(ref.status, 0) << ref.err;
    const json s = json::parse(read_text(tmp / "out" / "summary.json"));
    const json sr = json::parse(read_text(tmp / "ref" / "summary.json"));
    const json sb = json::parse(read_text(tmp / "both" / "summary.json"));
    for (const std::string name : {"RHip", "RKnee", "RAnkle"}) {
        EXPECT_DOUBLE_EQ(s["joints"][name]["mean_abs_diff_deg"].get<double>(), sr["joints"][name]["mean_abs_diff_deg"].get<double>()) << name;
        EXPECT_DOUBLE_EQ(sb["joints"][name]["mean_abs_diff_deg"].get<double>(), sr["joints"][name]["mean_abs_diff_deg"].get<double>()) << name;
    }
    EXPECT_EQ(s["conclusion"], sr["conclusion"]);
    EXPECT_FALSE(sb["joints"].contains("LKnee"));
}

TEST(CompareCli, UnwritableOutputFolderFailsCleanly) {
    TempDir tmp;
    const std::string bin = shell_quote(cli_binary());
    ASSERT_EQ(run(fmt::format("{} synth -o {}", bin, shell_quote((tmp / "a.c3d").string()))).status, 0);
    fs::create_directories(tmp / "w");
    std::ofstream(tmp / "w" / "file") << "not a folder";
    const RunResult r = compare(tmp / "a.c3d", tmp / "a.c3d", "-o " + shell_quote((tmp / "w" / "file" / "out").string()));
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("gaitcmp: error: "), std::string::npos);
    EXPECT_NE(r.err.find("output folder"), std::string::npos) << r.err;
    expect_only(tmp / "w", {"file"});
    // A folder that is not a previous output is never replaced.
    fs::create_directories(tmp / "w" / "mine");
    std::ofstream(tmp / "w" / "mine" / "notes.txt") << "keep";
    const RunResult r2 = compare(tmp / "a.c3d", tmp / "a.c3d", "-o " + shell_quote((tmp / "w" / "mine").string()));
    EXPECT_EQ(r2.status, 2);
    EXPECT_EQ(read_text(tmp / "w" / "mine" / "notes.txt"), "keep");
    expect_only(tmp / "w", {"file", "mine"});
}

}  // namespace
