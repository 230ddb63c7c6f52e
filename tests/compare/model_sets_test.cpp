// `gaitcmp compare --model pig|file` and sets of trials (`A1 A2 --vs B1`) with SPM and the GPS, on
// the shared Plug-in Gait trials. Expected values come from the files themselves (Vicon's stored
// outputs, the EVENT group), from docs/model.md's measured accuracy, and from the library's own
// SPM/GPS functions called on the same curves (the plumbing is what is under test here).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <algorithm>
#include <fstream>
#include <map>
#include <tuple>
#include <sstream>

#include "gaitcmp/c3d.hpp"
#include "gaitcmp/compare.hpp"
#include "gaitcmp/error.hpp"
#include "gaitcmp/gps.hpp"
#include "gaitcmp/markerset.hpp"
#include "gaitcmp/model.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace gaitcmp::testing;  // the test helpers (tests/support)
using nlohmann::json;

const char* const kFull = "pig/PiG_Motion-FlatFoot-Full.c3d";
const char* const kOne = "pig/PiG_Motion-FlatFoot-One.c3d";
const char* const kMotion3 = "pig/PiG_Motion3_FF.c3d";
const char* const kStatic3 = "pig/PiG_Calibration3_FF.c3d";

RunResult gaitcmp_compare(const std::string& args) {
    return run(fmt::format("{}{} compare {}", cli_env(), shell_quote(cli_binary()), args));
}

std::string q(const fs::path& p) { return shell_quote(p.string()); }

// The output names and the components, as Vicon stores them.
const std::vector<std::string> kOutputs = {"LPelvisAngles", "RPelvisAngles", "LHipAngles", "RHipAngles",
                                           "LKneeAngles", "RKneeAngles", "LAnkleAngles", "RAnkleAngles",
                                           "LFootProgressAngles", "RFootProgressAngles"};

// Complete cycles per side counted from the file's EVENT group: consecutive foot strikes of a side.
std::map<std::string, int> cycles_from_events(const fs::path& file) {
    const gaitcmp::Trial t = gaitcmp::read_c3d(file);
    const auto labels = t.parameters.strings_continued("EVENT", "LABELS");
    const auto contexts = t.parameters.strings_continued("EVENT", "CONTEXTS");
    std::map<std::string, int> strikes;
    for (std::size_t i = 0; i < labels.size() && i < contexts.size(); ++i)
        if (labels[i] == "Foot Strike") ++strikes[contexts[i] == "Left" ? "left" : "right"];
    return {{"left", strikes["left"] - 1}, {"right", strikes["right"] - 1}};
}

TEST(CompareModel, FileGivesTheCurvesViconStoredWithClinicalLabels) {
    GAITCMP_REQUIRE_SHARED(full, kFull);
    GAITCMP_REQUIRE_SHARED(m3, kMotion3);
    TempDir tmp;
    // Two 104-frame ranges: k = 1, so both recordings' samples are their own, unresampled.
    const RunResult r = gaitcmp_compare(fmt::format("{} {} --model file --range-a 203:306 --range-b 786:889 --no-plots -o {}",
                                                    q(full), q(m3), q(tmp / "o")));
    ASSERT_EQ(r.status, 0) << r.err;
    const json s = json::parse(read_text(tmp / "o" / "summary.json"));
    EXPECT_EQ(s["options"]["model"], "file");
    ASSERT_EQ(s["joints"].size(), 30u);
    EXPECT_EQ(s["joints"]["LHipAngles.X"]["label"], "Left hip flexion/extension");
    EXPECT_EQ(s["joints"]["RKneeAngles.X"]["label"], "Right knee flexion/extension");
    EXPECT_EQ(s["joints"]["LKneeAngles.X"]["side"], "left");
    const auto cols = csv_columns(read_text(tmp / "o" / "differences.csv"));
    for (const auto& [path, role, start] : {std::tuple{full, "A", 203}, std::tuple{m3, "B", 786}}) {
        const gaitcmp::Trial t = gaitcmp::read_c3d(path);
        for (const auto& output : kOutputs) {
            auto idx = t.find_marker(output);
            if (!idx) idx = t.find_marker(output + "V");  // Motion3 stores LPelvisAnglesV, ...
            ASSERT_TRUE(idx) << output;
            const gaitcmp::MarkerView v = t.marker(*idx);
            for (int k = 0; k < 3; ++k) {
                const std::string col = fmt::format("{}.{}_{}", output, "XYZ"[k], role);
                ASSERT_TRUE(cols.contains(col)) << col;
                const auto& got = cols.at(col);
                ASSERT_EQ(got.size(), 104u);
                for (std::size_t i = 0; i < got.size(); ++i) {
                    const auto f = static_cast<std::size_t>(start - t.first_frame) + i;
                    const bool none = !v.is_valid(f) || (v.xyz(0, static_cast<Eigen::Index>(f)) == 0 &&
                                                         v.xyz(1, static_cast<Eigen::Index>(f)) == 0 &&
                                                         v.xyz(2, static_cast<Eigen::Index>(f)) == 0);
                    if (none) {
                        EXPECT_TRUE(std::isnan(got[i])) << col << " sample " << i;
                        continue;
                    }
                    EXPECT_NEAR(got[i], v.xyz(k, static_cast<Eigen::Index>(f)), 1e-5) << col << " sample " << i;
                }
            }
        }
    }
}

TEST(CompareModel, PigAgreesWithTheStoredOutputsWithinTheModelsAccuracy) {
    GAITCMP_REQUIRE_SHARED(full, kFull);
    GAITCMP_REQUIRE_SHARED(m3, kMotion3);
    GAITCMP_REQUIRE_SHARED(st3, kStatic3);
    TempDir tmp;
    // docs/model.md: Motion3_FF's stored angles are those of PiG_Calibration3_FF (flat foot), to
    // 0.0006 deg; Full with its PROCESSING values and the default 14 mm markers, to 0.62 deg.
    const std::string ranges = "--range-a 786:889 --range-b 203:306 --no-plots";
    const RunResult pig = gaitcmp_compare(fmt::format("{} {} --model pig --static-a {} --flat-foot {} -o {}", q(m3), q(full),
                                                      q(st3), ranges, q(tmp / "pig")));
    ASSERT_EQ(pig.status, 0) << pig.err;
    const RunResult file = gaitcmp_compare(fmt::format("{} {} --model file {} -o {}", q(m3), q(full), ranges, q(tmp / "file")));
    ASSERT_EQ(file.status, 0) << file.err;
    const auto p = csv_columns(read_text(tmp / "pig" / "differences.csv"));
    const auto f = csv_columns(read_text(tmp / "file" / "differences.csv"));
    std::size_t compared = 0;
    for (const auto& output : kOutputs) {
        for (char axis : {'X', 'Y', 'Z'}) {
            for (const auto& [role, tolerance] : {std::pair{"A", 0.001}, std::pair{"B", 0.65}}) {
                const std::string col = fmt::format("{}.{}_{}", output, axis, role);
                ASSERT_TRUE(p.contains(col) && f.contains(col)) << col;
                for (std::size_t i = 0; i < f.at(col).size(); ++i) {
                    if (std::isnan(f.at(col)[i])) continue;  // Vicon has no value there
                    ASSERT_FALSE(std::isnan(p.at(col)[i])) << col << " sample " << i;
                    EXPECT_NEAR(p.at(col)[i], f.at(col)[i], tolerance) << col << " sample " << i;
                    ++compared;
                }
            }
        }
    }
    EXPECT_GT(compared, 30u * 2 * 100);
}

// --set gives every recording's subject a measurement, as `model --set` does: the -Full and -One
// subjects were processed with 16 mm markers (docs/model.md), and with --set MarkerDiameter=16 the
// comparison of their Plug-in Gait angles equals that of Vicon's stored ones to 0.001 deg (without
// it, 0.62 deg), and the model's advice to give it is gone.
TEST(CompareModel, SetGivesEveryRecordingsSubjectAMeasurement) {
    GAITCMP_REQUIRE_SHARED(full, kFull);
    GAITCMP_REQUIRE_SHARED(one, kOne);
    TempDir tmp;
    const std::string ranges = "--range-a 203:306 --range-b 344:473 --no-plots";
    const RunResult pig =
        gaitcmp_compare(fmt::format("{} {} --model pig --set MarkerDiameter=16 {} -o {}", q(full), q(one), ranges, q(tmp / "pig")));
    ASSERT_EQ(pig.status, 0) << pig.err;
    EXPECT_EQ(pig.err.find("give --set MarkerDiameter=16"), std::string::npos) << pig.err;
    EXPECT_EQ(pig.err.find("changes nothing"), std::string::npos) << pig.err;
    // A name the model never reads is said once, as `model --set` says it.
    const RunResult typo = gaitcmp_compare(
        fmt::format("{} {} --model pig --set MarkerDiamter=16 {} -o {}", q(full), q(one), ranges, q(tmp / "typo")));
    ASSERT_EQ(typo.status, 0) << typo.err;
    const std::string said = "gaitcmp: warning: --set MarkerDiamter=16: the lower-body model uses no measurement named "
                             "MarkerDiamter; it changes nothing\n";
    ASSERT_NE(typo.err.find(said), std::string::npos) << typo.err;
    EXPECT_EQ(typo.err.find(said, typo.err.find(said) + 1), std::string::npos) << typo.err;
    const RunResult file = gaitcmp_compare(fmt::format("{} {} --model file {} -o {}", q(full), q(one), ranges, q(tmp / "file")));
    ASSERT_EQ(file.status, 0) << file.err;
    const auto p = csv_columns(read_text(tmp / "pig" / "differences.csv"));
    const auto f = csv_columns(read_text(tmp / "file" / "differences.csv"));
    std::size_t compared = 0;
    for (const auto& output : kOutputs)
        for (char axis : {'X', 'Y', 'Z'})
            for (const char* role : {"A", "B"}) {
                const std::string col = fmt::format("{}.{}_{}", output, axis, role);
                ASSERT_TRUE(p.contains(col) && f.contains(col)) << col;
                for (std::size_t i = 0; i < f.at(col).size(); ++i) {
                    if (std::isnan(f.at(col)[i])) continue;
                    EXPECT_NEAR(p.at(col)[i], f.at(col)[i], 0.001) << col << " sample " << i;
                    ++compared;
                }
            }
    EXPECT_GT(compared, 30u * 2 * 100);
    // Without --model pig it means nothing: a command-line error.
    const RunResult paper = gaitcmp_compare(fmt::format("{} {} --set MarkerDiameter=16 --no-plots", q(full), q(one)));
    EXPECT_EQ(paper.status, 1);
    EXPECT_NE(paper.err.find("--set: subject measurements need --model pig"), std::string::npos) << paper.err;
}

// Every recording of a condition is calibrated with its one static trial: the static trial's
// warnings (PiG_Calibration-FlatFoot-Hole misses markers on 9 of its 300 frames) are printed once,
// not once per recording.
TEST(CompareModel, AStaticTrialsWarningsArePrintedOncePerCondition) {
    GAITCMP_REQUIRE_SHARED(full, kFull);
    GAITCMP_REQUIRE_SHARED(one, kOne);
    GAITCMP_REQUIRE_SHARED(hole, "pig/PiG_Calibration-FlatFoot-Hole.c3d");
    TempDir tmp;
    fs::copy_file(one, tmp / "one-again.c3d");  // a second trial of A (one file given twice is refused)
    const RunResult r = gaitcmp_compare(fmt::format("{} {} --vs {} --model pig --static-a {} --flat-foot --no-plots -o {}", q(one),
                                                    q(tmp / "one-again.c3d"), q(full), q(hole), q(tmp / "o")));
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string said = "static offsets from 291 (left) and 291 (right) of 300 frames (the others miss a marker)";
    const auto first = r.err.find(said);
    ASSERT_NE(first, std::string::npos) << r.err;
    EXPECT_EQ(r.err.find(said, first + 1), std::string::npos) << r.err;
}

// The library's ComparisonSteps, which the CLI and Python share: each early warning told once as it
// arises (the unused setting, then the static trial's, for two trials of A), and put before the
// comparison's own in Comparison::warnings, in that order.
TEST(CompareModel, ComparisonStepsSayEachEarlyWarningOnceAndFirst) {
    GAITCMP_REQUIRE_SHARED(full, kFull);
    GAITCMP_REQUIRE_SHARED(one, kOne);
    GAITCMP_REQUIRE_SHARED(hole, "pig/PiG_Calibration-FlatFoot-Hole.c3d");
    using namespace gaitcmp;
    std::vector<std::string> told;
    ComparisonSteps steps({"MarkerDiamter=16"}, true, [&](const std::string& file, const std::string& message) {
        told.push_back(file.empty() ? message : file + ": " + message);
    });
    ASSERT_EQ(told.size(), 1u);
    EXPECT_EQ(told[0], "--set MarkerDiamter=16: the lower-body model uses no measurement named MarkerDiamter; it changes nothing");
    steps.trial_in_both(one.string(), full.string());
    steps.trial_in_both(one.string(), full.string());  // said once
    ASSERT_EQ(told.size(), 2u);
    EXPECT_EQ(told[1], one.string() + ": this trial is in both conditions (also as " + full.string() +
                           "): its cycles are on both sides of every test");
    const Trial st = read_c3d(hole.string()), a = read_c3d(one.string()), b = read_c3d(full.string());
    RecordingOptions ro;
    ro.model = AngleModel::Pig;
    ro.cycle = CycleChoice(CycleChoice::Kind::All);
    const MarkerSet ms = load_markerset("paper");
    const std::vector<Recording> as{steps.recording(a, ms, ro, &st), steps.recording(a, ms, ro, &st)};
    const std::vector<Recording> bs{steps.recording(b, ms, ro)};
    const std::string said = "static offsets from 291 (left) and 291 (right) of 300 frames (the others miss a marker)";
    EXPECT_EQ(std::count_if(told.begin(), told.end(), [&](const std::string& w) { return w.find(said) != std::string::npos; }), 1)
        << fmt::format("{}", fmt::join(told, "\n"));
    const auto static_at = std::find_if(told.begin(), told.end(), [&](const std::string& w) { return w.find(said) != std::string::npos; });
    EXPECT_GT(static_at - told.begin(), 1);  // after the setting's and the trial in both conditions'
    EXPECT_EQ(static_at->rfind(hole.string() + ": ", 0), 0u) << *static_at;  // naming the static trial
    const std::size_t early = told.size();
    CompareOptions co;
    co.time = TimeMode::Normalize;
    const Comparison cmp = steps.compare(as, bs, co, true);
    ASSERT_GE(cmp.warnings.size(), early);
    EXPECT_TRUE(std::equal(steps.warnings().begin(), steps.warnings().end(), cmp.warnings.begin()));
    EXPECT_EQ(std::vector<std::string>(told.begin(), told.begin() + static_cast<std::ptrdiff_t>(early)), steps.warnings());
    // The comparison's own warnings are told after them, and follow them in Comparison::warnings.
    EXPECT_EQ(told.size(), cmp.warnings.size());
    EXPECT_THROW((void)steps.compare(as, {}, co, true), std::invalid_argument);
}

TEST(CompareSets, PooledCyclesSpmGpsFiguresAndReport) {
    GAITCMP_REQUIRE_SHARED(full, kFull);
    GAITCMP_REQUIRE_SHARED(m3, kMotion3);
    GAITCMP_REQUIRE_SHARED(one, kOne);
    const fs::path norm_file = *gaitcmp::testing::shared_data() / "normative" / "schwartz2008.json";
    if (!fs::exists(norm_file)) GTEST_SKIP() << "no " << norm_file;
    TempDir tmp;
    const RunResult r = gaitcmp_compare(fmt::format("{} {} --vs {} --model file --normative {} -o {}", q(full), q(m3), q(one),
                                                    q(norm_file), q(tmp / "o")));
    ASSERT_EQ(r.status, 0) << r.err;
    const json s = json::parse(read_text(tmp / "o" / "summary.json"));

    // conditions: the files, and every complete cycle of every trial, counted from the EVENT groups.
    const auto cf = cycles_from_events(full), c3 = cycles_from_events(m3), c1 = cycles_from_events(one);
    ASSERT_EQ(s["conditions"]["A"]["files"].size(), 2u);
    EXPECT_EQ(s["conditions"]["A"]["files"][0], full.string());
    EXPECT_EQ(s["conditions"]["B"]["files"][0], one.string());
    for (const char* side : {"left", "right"}) {
        EXPECT_EQ(s["conditions"]["A"]["cycles"][side], cf.at(side) + c3.at(side)) << side;
        EXPECT_EQ(s["conditions"]["B"]["cycles"][side], c1.at(side)) << side;
    }
    ASSERT_EQ(c1.at("right"), 1) << "the shared -One trial has one right cycle";

    // spm per variable: null with a note where B has one cycle (right), else spm1d's fields.
    std::size_t with_spm = 0;
    for (const auto& [name, j] : s["joints"].items()) {
        SCOPED_TRACE(name);
        EXPECT_EQ(j["samples"], 101);
        if (j["side"] == "right") {
            EXPECT_TRUE(j["spm"].is_null());
            EXPECT_NE(j["spm_note"].get<std::string>().find("condition B has 1 complete cycle"), std::string::npos) << j["spm_note"];
            EXPECT_FALSE(fs::exists(tmp / "o" / "plots" / ("spm_" + name + ".png")));
            continue;
        }
        ASSERT_TRUE(j["spm"].is_object());
        ++with_spm;
        const auto& spm = j["spm"];
        EXPECT_EQ(spm["t"].size(), 101u);
        EXPECT_EQ(spm["n"]["A"], cf.at("left") + c3.at("left"));
        EXPECT_EQ(spm["n"]["B"], c1.at("left"));
        EXPECT_GT(spm["t_critical"].get<double>(), 0.0);
        EXPECT_EQ(j["spm_sentences"].size(), spm["clusters"].size());
        for (std::size_t c = 0; c < spm["clusters"].size(); ++c) {
            const auto& cl = spm["clusters"][c];
            EXPECT_NEAR(cl["start_pct"].get<double>(), cl["start"].get<double>(), 1e-9);  // 101 nodes: node = %
            const std::string sentence = j["spm_sentences"][c];
            EXPECT_EQ(sentence.rfind(j["label"].get<std::string>() + ": B is ", 0), 0u) << sentence;
            EXPECT_NE(sentence.find("% of the cycle (p "), std::string::npos) << sentence;
        }
        for (const char* ext : {".png", ".svg"}) EXPECT_TRUE(fs::is_regular_file(tmp / "o" / "plots" / ("spm_" + name + ext)));
    }
    EXPECT_EQ(with_spm, 15u);

    // gps: equal to gait_profile_score on the same curves (the stored outputs over the cycles the
    // summary lists), against the same file.
    const gaitcmp::NormativeData norm = gaitcmp::load_normative(norm_file.string(), "Free");
    std::map<std::string, std::vector<std::vector<double>>> rows_a, rows_b;
    for (const auto& rec : s["recordings"]) {
        const gaitcmp::Trial t = gaitcmp::read_c3d(rec["file"].get<std::string>());
        const gaitcmp::JointAngles ja = gaitcmp::stored_joint_angles(t);
        auto& rows = rec["role"] == "A" ? rows_a : rows_b;
        for (std::size_t v = 0; v < ja.names.size(); ++v) {
            const std::string side = gaitcmp::name_side(ja.names[v]) == gaitcmp::Side::Left ? "left" : "right";
            for (const auto& c : rec["cycles"][side]) {
                const auto first = static_cast<std::size_t>(c["start_frame"].get<int>() - ja.first_frame);
                const auto n = static_cast<std::size_t>(c["frames"].get<int>());
                const auto curve = gaitcmp::normalize_cycle(std::span(ja.values_deg[v]).subspan(first, n), ja.rate_hz);
                if (std::all_of(curve.begin(), curve.end(), [](double x) { return std::isfinite(x); })) rows[ja.names[v]].push_back(curve);
            }
        }
    }
    for (const auto& [role, rows] : {std::pair{"A", &rows_a}, std::pair{"B", &rows_b}}) {
        gaitcmp::CycleCurves curves;
        for (const auto& [name, cs] : *rows) {
            Eigen::MatrixXd m(static_cast<Eigen::Index>(cs.size()), 101);
            for (std::size_t i = 0; i < cs.size(); ++i)
                for (std::size_t k = 0; k < 101; ++k) m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = cs[i][k];
            curves[name] = m;
        }
        const gaitcmp::GpsResult g = gaitcmp::gait_profile_score(curves, norm);
        SCOPED_TRACE(role);
        EXPECT_NEAR(s["gps"][role]["gps_deg"].get<double>(), g.gps_deg, 1e-9);
        EXPECT_NEAR(s["gps"][role]["left_gps_deg"].get<double>(), g.left_gps_deg, 1e-9);
        EXPECT_NEAR(s["gps"][role]["right_gps_deg"].get<double>(), g.right_gps_deg, 1e-9);
        EXPECT_NEAR(s["gps"][role]["gvs_deg"]["LKneeAngles.X"].get<double>(), g.gvs_deg.at("LKneeAngles.X"), 1e-9);
    }
    EXPECT_NEAR(s["gps"]["difference_deg"].get<double>(),
                s["gps"]["B"]["gps_deg"].get<double>() - s["gps"]["A"]["gps_deg"].get<double>(), 1e-12);
    EXPECT_EQ(s["gps"]["mcid_deg"], 1.6);

    for (const char* f : {"map.png", "map.svg", "summary_panel.png"}) EXPECT_TRUE(fs::is_regular_file(tmp / "o" / "plots" / f)) << f;
    const std::string html = read_text(tmp / "o" / "report.html");
    EXPECT_NE(html.find("<h2 id=\"spm\">SPM"), std::string::npos);
    EXPECT_NE(html.find("<h2 id=\"gps\">GPS"), std::string::npos);
    EXPECT_NE(html.find("id=\"fig-map\""), std::string::npos);
    EXPECT_NE(html.find("id=\"fig-spm_LKneeAngles.X\""), std::string::npos);
    EXPECT_NE(html.find("Summary: pelvis, hip, knee, ankle and foot progression in three planes"), std::string::npos)
        << "the Plug-in Gait variables get the clinical 5 x 3 grid";
    EXPECT_EQ(html.find("<script"), std::string::npos);
    EXPECT_NE(r.out.find("GPS: A "), std::string::npos) << r.out;

    // Every figure is in the page, and decodes in a real browser: summary, 15 SPM, MAP.
    std::size_t pngs = 0;
    for (const auto& e : fs::directory_iterator(tmp / "o" / "plots")) pngs += e.path().extension() == ".png";
    EXPECT_EQ(pngs, 1u + 15u + 1u);
    const std::string script = std::string(GAITCMP_SOURCE_DIR) + "/tests/compare/browser_check.sh";
    const auto br = run(fmt::format("{} {} {} {}", shell_quote(script), q(tmp / "o" / "report.html"), q(tmp / "browser"), pngs));
    if (br.status == 77) GTEST_SKIP() << "chromium not available";
    EXPECT_EQ(br.status, 0) << br.out << br.err;
    EXPECT_NE(br.out.find(fmt::format("images decoded: {} of {}", pngs, pngs)), std::string::npos) << br.out;
}

TEST(CompareSets, ConditionWithOneCycleGetsNoSpmButANote) {
    GAITCMP_REQUIRE_SHARED(full, kFull);
    GAITCMP_REQUIRE_SHARED(one, kOne);
    const RunResult r = gaitcmp_compare(fmt::format("{} --vs {} --model file --side right --format json", q(full), q(one)));
    ASSERT_EQ(r.status, 0) << r.err;
    const json s = json::parse(r.out);
    EXPECT_EQ(s["conditions"]["B"]["cycles"]["right"], 1);
    ASSERT_EQ(s["joints"].size(), 15u);
    for (const auto& [name, j] : s["joints"].items()) {
        EXPECT_TRUE(j["spm"].is_null()) << name;
        EXPECT_EQ(j["spm_note"], "condition B has 1 complete cycle on the right side (SPM needs at least 2 per condition)");
    }
    // The text says that nothing was tested, and why, rather than "no variable differs".
    const RunResult text = gaitcmp_compare(fmt::format("{} --vs {} --model file --side right --no-plots", q(full), q(one)));
    ASSERT_EQ(text.status, 0) << text.err;
    EXPECT_NE(text.out.find("SPM: not run, no variable could be tested\nSPM: not tested: RPelvisAngles.X, RPelvisAngles.Y, "
                            "RPelvisAngles.Z, RHipAngles.X"),
              std::string::npos)
        << text.out;
    EXPECT_NE(text.out.find("RFootProgressAngles.Z: condition B has 1 complete cycle on the right side (SPM needs at least 2 "
                            "per condition)\n"),
              std::string::npos)
        << text.out;
    EXPECT_EQ(text.out.find("differs significantly"), std::string::npos) << text.out;
    // With both sides, the left is tested: its alpha is said to be per variable, uncorrected.
    const RunResult both = gaitcmp_compare(fmt::format("{} --vs {} --model file --no-plots", q(full), q(one)));
    ASSERT_EQ(both.status, 0) << both.err;
    EXPECT_NE(both.out.find("SPM: alpha 0.05 for each of the 15 variables tested, two-tailed, not corrected for their number; every "
                            "cycle a sample\n"
                            "SPM: not tested: RPelvisAngles.X"),
              std::string::npos)
        << both.out;
}

// --spm-unit trial: each trial's mean curve is one sample (two trials per condition here), and the
// summary records the choice; the default pools the cycles (4 + 5 left ones here).
TEST(CompareSets, SpmPerTrialTakesOneCurvePerTrial) {
    GAITCMP_REQUIRE_SHARED(full, kFull);
    GAITCMP_REQUIRE_SHARED(one, kOne);
    GAITCMP_REQUIRE_SHARED(ff, "pig/PiG_Motion3_FF.c3d");
    GAITCMP_REQUIRE_SHARED(n18, "pig/PiG_Motion3_FF_N18.c3d");
    const std::string files = fmt::format("{} {} --vs {} {} --model file --side left --no-plots --format json", q(full), q(one), q(ff), q(n18));
    const RunResult per_trial = gaitcmp_compare(files + " --spm-unit trial");
    ASSERT_EQ(per_trial.status, 0) << per_trial.err;
    const json t = json::parse(per_trial.out);
    EXPECT_EQ(t["options"]["spm_unit"], "trial");
    EXPECT_EQ(t["joints"]["LKneeAngles.X"]["spm"]["n"], (json{{"A", 2}, {"B", 2}}));
    const RunResult pooled = gaitcmp_compare(files);
    ASSERT_EQ(pooled.status, 0) << pooled.err;
    const json p = json::parse(pooled.out);
    EXPECT_EQ(p["options"]["spm_unit"], "cycle");
    EXPECT_EQ(p["joints"]["LKneeAngles.X"]["spm"]["n"]["A"], p["conditions"]["A"]["cycles"]["left"]);
    EXPECT_GT(p["joints"]["LKneeAngles.X"]["spm"]["n"]["A"].get<int>(), 2);
}

// --model pig fills no marker gap unless --max-gap is given (as Vicon's model): a 6-frame LKNE gap in
// a left swing takes that cycle out of the left knee's and hip's SPM, with a warning; with
// --max-gap 10 the spline fills it, the cycle stays, and the recording's notes say what was filled.
TEST(CompareSets, MaxGapFillsTheModelsMarkersWhenGiven) {
    GAITCMP_REQUIRE_SHARED(full, kFull);
    GAITCMP_REQUIRE_SHARED(one, kOne);
    TempDir tmp;
    gaitcmp::Trial t = gaitcmp::read_c3d(one);
    const std::size_t kne = *t.find_marker("LKNE");
    for (std::size_t f = 95; f < 101; ++f) t.valid[kne * t.frame_count + f] = 0;  // frames 437-442, left swing 419-473
    gaitcmp::write_c3d(t, tmp / "gap.c3d");
    const std::string base = fmt::format("{} --vs {} --model pig --set MarkerDiameter=16 --no-plots", q(full), q(tmp / "gap.c3d"));
    const RunResult off = gaitcmp_compare(base + " -o " + q(tmp / "off"));
    ASSERT_EQ(off.status, 0) << off.err;
    EXPECT_NE(off.err.find("gap.c3d: the left cycle of frames 344-473 has 6 frame(s) without a value in"), std::string::npos) << off.err;
    const RunResult on = gaitcmp_compare(base + " --max-gap 10 -o " + q(tmp / "on"));
    ASSERT_EQ(on.status, 0) << on.err;
    EXPECT_EQ(on.err.find("frame(s) without a value"), std::string::npos) << on.err;
    const json summary = json::parse(read_text(tmp / "on" / "summary.json"));
    bool said = false;
    for (const auto& r : summary["recordings"])
        for (const auto& n : r["notes"])
            said |= n.get<std::string>().find("frames filled per marker: LKNE 6;") != std::string::npos;
    EXPECT_TRUE(said) << summary["recordings"].dump();
    const json before = json::parse(read_text(tmp / "off" / "summary.json"));
    EXPECT_NE(before["recordings"][1]["notes"].dump().find("gap filling: off (as Vicon's model)"), std::string::npos);
    // Two recordings: the differences leave the frames out, and that is said too.
    const RunResult two = gaitcmp_compare(fmt::format("{} {} --model pig --set MarkerDiameter=16 --cycle first --no-plots --format json",
                                                      q(tmp / "gap.c3d"), q(full)));
    ASSERT_EQ(two.status, 0) << two.err;
    const std::string warned = "gap.c3d: the left cycle of frames 344-473 has 6 frame(s) without a value in LHipAngles.X, LHipAngles.Y, "
                             "LHipAngles.Z, LKneeAngles.X";
    EXPECT_NE(two.err.find(warned), std::string::npos) << two.err;
    EXPECT_NE(two.err.find("LFootProgressAngles.Z: the differences and metrics of these variables leave those frames out\n"),
              std::string::npos) << two.err;
    EXPECT_NE(json::parse(two.out)["warnings"].dump().find(warned), std::string::npos);
}

TEST(CompareSets, BadInputsFailCleanly) {
    GAITCMP_REQUIRE_SHARED(full, kFull);
    GAITCMP_REQUIRE_SHARED(one, kOne);
    TempDir tmp;
    {  // normative file missing: the error names it, status 2
        const RunResult r = gaitcmp_compare(fmt::format("{} --vs {} --model file --normative {}", q(full), q(one), q(tmp / "nope.json")));
        EXPECT_EQ(r.status, 2) << r.err;
        EXPECT_NE(r.err.find("nope.json"), std::string::npos) << r.err;
    }
    {  // not a C3D file among the trials: named, status 2
        std::ofstream(tmp / "bad.c3d") << "not a c3d";
        const RunResult r = gaitcmp_compare(fmt::format("{} --vs {} {} --model file", q(full), q(one), q(tmp / "bad.c3d")));
        EXPECT_EQ(r.status, 2) << r.err;
        EXPECT_NE(r.err.find("bad.c3d"), std::string::npos) << r.err;
    }
    {  // a file without model outputs with --model file
        const RunResult syn = run(fmt::format("{} synth -o {}", shell_quote(cli_binary()), q(tmp / "s.c3d")));
        ASSERT_EQ(syn.status, 0) << syn.err;
        const RunResult r = gaitcmp_compare(fmt::format("{} --vs {} --model file", q(full), q(tmp / "s.c3d")));
        EXPECT_EQ(r.status, 2) << r.err;
        EXPECT_NE(r.err.find("s.c3d"), std::string::npos) << r.err;
    }
    {  // a normative file without the knee: the GPS cannot be computed, the error names the file
        const fs::path norm_file = *gaitcmp::testing::shared_data() / "normative" / "schwartz2008.json";
        if (fs::exists(norm_file)) {
            json norm = json::parse(read_text(norm_file));
            for (auto& [speed, vars] : norm["speeds"].items()) vars.erase("KneeAngles");
            std::ofstream(tmp / "noknee.json") << norm.dump();
            const RunResult r = gaitcmp_compare(fmt::format("{} --vs {} --model file --normative {} --no-plots", q(full), q(one),
                                                            q(tmp / "noknee.json")));
            EXPECT_EQ(r.status, 2) << r.err;
            EXPECT_NE(r.err.find("noknee.json"), std::string::npos) << r.err;
            EXPECT_NE(r.err.find("KneeAngles"), std::string::npos) << r.err;
        }
    }
    // Bad command lines: status 1.
    for (const std::string& args : {fmt::format("{} {} {}", q(full), q(one), q(one)),         // three files without --vs
                                    fmt::format("{} {} --normative schwartz2008", q(full), q(one)),  // paper model
                                    fmt::format("{} --vs {} --cycle first", q(full), q(one)),
                                    fmt::format("{} {} --max-gap -1", q(full), q(one)),
                                    fmt::format("{} {} --lowpass 0", q(full), q(one))}) {
        const RunResult r = gaitcmp_compare(args);
        EXPECT_EQ(r.status, 1) << args << "\n" << r.err;
    }
    // Options that would change nothing in the form asked: refused, naming the option (status 1).
    for (const auto& [args, option] : std::vector<std::pair<std::string, std::string>>{
             {fmt::format("{} {} --alpha 0.01", q(full), q(one)), "--alpha"},                       // no sets
             {fmt::format("{} {} --spm-unit trial", q(full), q(one)), "--spm-unit"},
             {fmt::format("{} {} --model file --lowpass 6", q(full), q(one)), "--lowpass"},          // not the paper's angles
             {fmt::format("{} --vs {} --model file --max-gap 0", q(full), q(one)), "--max-gap"},  // pig's markers only
             {fmt::format("{} {} --model file --markerset helen-hayes", q(full), q(one)), "--markerset"},
             {fmt::format("{} {} --markerset nosuch", q(full), q(one)), "--markerset"},  // no such preset
             {fmt::format("{} {} --model pig --flat-foot", q(full), q(one)), "--flat-foot"},  // no static trial
             // B's trials right after --vs: one after another option would be A's; an option is no file.
             {fmt::format("{} --vs {} --no-plots {}", q(full), q(one), q(full)), "--vs"},
             {fmt::format("{} {} --vs --no-plots", q(full), q(one)), "--vs"},
             {fmt::format("{} --vs -o {}", q(full), q(one)), "--vs"}}) {
        const RunResult r = gaitcmp_compare(args);
        EXPECT_EQ(r.status, 1) << args << "\n" << r.err;
        EXPECT_NE(r.err.find("gaitcmp compare: " + option + ": "), std::string::npos) << args << "\n" << r.err;
    }
    // A trial given twice in one condition would count its cycles twice: refused, through a link too.
    fs::create_symlink(one, tmp / "link.c3d");
    for (const auto& [args, option] : std::vector<std::pair<std::string, std::string>>{
             {fmt::format("{} {} --vs {} --model file", q(full), q(full), q(one)), "FILES"},
             {fmt::format("{} --vs {} {} --model file", q(full), q(one), q(tmp / "link.c3d")), "--vs"}}) {
        const RunResult r = gaitcmp_compare(args);
        EXPECT_EQ(r.status, 1) << args << "\n" << r.err;
        EXPECT_NE(r.err.find("gaitcmp compare: " + option + ": "), std::string::npos) << r.err;
        EXPECT_NE(r.err.find("given twice in condition"), std::string::npos) << r.err;
    }
    // In both conditions: allowed (a check of the method), with a warning.
    const RunResult both = gaitcmp_compare(fmt::format("{} {} --vs {} --model file --no-plots", q(full), q(one), q(tmp / "link.c3d")));
    EXPECT_EQ(both.status, 0) << both.err;
    EXPECT_NE(both.err.find(": this trial is in both conditions (also as "), std::string::npos) << both.err;
    // The summary records it too, before the comparison's own warnings.
    const RunResult summary = gaitcmp_compare(fmt::format("{} {} --vs {} --model file --format json", q(full), q(one), q(tmp / "link.c3d")));
    ASSERT_EQ(summary.status, 0) << summary.err;
    const json warnings = json::parse(summary.out)["warnings"];
    ASSERT_FALSE(warnings.empty());
    EXPECT_EQ(warnings[0], one.string() + ": this trial is in both conditions (also as " + (tmp / "link.c3d").string() +
                               "): its cycles are on both sides of every test");
}

// What a failed or doubtful two-file comparison says. A trial with no cycle gives the reason the
// events and cycles commands give (FunctionalLHip moves one leg: "this is not walking"); a trial
// without the joints' markers is the one named (sample06's KNE and ANK are never seen); a range of
// fewer than 4 frames is refused (the curves are interpolated between frames by a 4-point cubic;
// 2-3 frames gave "0 frame(s) without a value" and r = +-1); steps more than twice as long as the
// other are said, with their durations (frames 200-300 and 400-420 at 100 Hz: 1.00 and 0.20 s).
TEST(CompareCliMessages, AFailedOrDoubtfulComparisonSaysWhy) {
    GAITCMP_REQUIRE_SHARED(full, kFull);
    GAITCMP_REQUIRE_SHARED(one, kOne);
    GAITCMP_REQUIRE_SHARED(hip, "others/FunctionalLHip.c3d");
    GAITCMP_REQUIRE_SHARED(mac, "c3d.org/sample06/MACsample.c3d");
    const RunResult not_walking = gaitcmp_compare(fmt::format("{} {} --no-plots", q(full), q(hip)));
    EXPECT_EQ(not_walking.status, 2);
    EXPECT_NE(not_walking.err.find("gaitcmp: error: " + hip.string() + ": no complete gait cycle on either side (0 events: the left foot "
                                   "strikes 7 times"),
              std::string::npos)
        << not_walking.err;
    EXPECT_NE(not_walking.err.find("this is not walking"), std::string::npos) << not_walking.err;
    const RunResult no_joint = gaitcmp_compare(fmt::format("{} {} --no-plots", q(full), q(mac)));
    EXPECT_EQ(no_joint.status, 2);
    EXPECT_NE(no_joint.err.find("gaitcmp: error: " + mac.string() + ": no joint has values in both recordings: this trial has no value"),
              std::string::npos)
        << no_joint.err;
    const RunResult short_range = gaitcmp_compare(fmt::format("{} {} --range-a 200:202 --range-b 400:402", q(full), q(one)));
    EXPECT_EQ(short_range.status, 1);
    EXPECT_NE(short_range.err.find("--range-a: range 200:202 has 3 frames: a step to compare needs at least 4"), std::string::npos)
        << short_range.err;
    const RunResult unlike = gaitcmp_compare(fmt::format("{} {} --range-a 200:300 --range-b 400:420 --format json", q(full), q(one)));
    ASSERT_EQ(unlike.status, 0) << unlike.err;
    const json warnings = json::parse(unlike.out)["warnings"];
    for (const char* side : {"left", "right"}) {
        const std::string said = fmt::format("the {} steps last 1.00 s (A) and 0.20 s (B): the A step is 5.0 times as long", side);
        EXPECT_TRUE(std::any_of(warnings.begin(), warnings.end(), [&](const json& w) { return w.get<std::string>().find(said) == 0; }))
            << said << "\n" << warnings.dump(1);
    }
    const RunResult alike = gaitcmp_compare(fmt::format("{} {} --format json", q(full), q(one)));  // strides 1.0-1.3 s
    ASSERT_EQ(alike.status, 0) << alike.err;
    EXPECT_EQ(alike.out.find("times as long"), std::string::npos);
}

}  // namespace

namespace gaitcmp {
namespace {

// One recording under two names (PiG_Motion3_FF, _noFF and _N18 are one walk processed three ways:
// heel and toe markers equal, or within 1.2 mm for _N18's refiltering): its cycles would count
// two or three times. same_recording tells them from another walk (-One, -Full), and from the same
// walk with a heel 10 mm off in one frame; a part of the trial (its first half) is still the same
// recording. compare_conditions says so, naming the files.
TEST(SameRecording, OneWalkUnderTwoNamesIsToldFromAnother) {
    GAITCMP_REQUIRE_SHARED(ff, "pig/PiG_Motion3_FF.c3d");
    GAITCMP_REQUIRE_SHARED(n18, "pig/PiG_Motion3_FF_N18.c3d");
    GAITCMP_REQUIRE_SHARED(one, "pig/PiG_Motion-FlatFoot-One.c3d");
    GAITCMP_REQUIRE_SHARED(full, "pig/PiG_Motion-FlatFoot-Full.c3d");
    const MarkerSet ms = load_markerset("paper");
    RecordingOptions ro;
    ro.model = AngleModel::File;
    ro.cycle = CycleChoice(CycleChoice::Kind::All);
    const Trial t_ff = read_c3d(ff.string());
    const Recording r_ff = prepare_recording(t_ff, ms, ro), r_n18 = prepare_recording(read_c3d(n18.string()), ms, ro);
    const Recording r_one = prepare_recording(read_c3d(one.string()), ms, ro), r_full = prepare_recording(read_c3d(full.string()), ms, ro);
    EXPECT_TRUE(same_recording(r_ff.feet, r_n18.feet));
    EXPECT_FALSE(same_recording(r_ff.feet, r_one.feet));
    EXPECT_FALSE(same_recording(r_one.feet, r_full.feet));
    FootMarkers moved = r_ff.feet;
    moved.xyz[0][3 * 100 + 2] += 10.0f;  // the left heel 10 mm higher in one frame
    EXPECT_FALSE(same_recording(r_ff.feet, moved));
    FootMarkers half = r_ff.feet;
    half.frames = r_ff.feet.frames / 2;
    for (auto& m : half.xyz)
        if (!m.empty()) m.resize(half.frames * 3);
    EXPECT_TRUE(same_recording(r_ff.feet, half));
    CompareOptions co;
    const std::vector<Recording> a{r_ff, r_n18}, b{r_one};
    const Comparison cmp = compare_conditions(a, b, co);
    const std::string said = n18.string() + ": its heel and toe markers are those of " + ff.string() + " within 5 mm in every frame";
    EXPECT_TRUE(std::any_of(cmp.warnings.begin(), cmp.warnings.end(), [&](const std::string& w) { return w.rfind(said, 0) == 0; }))
        << fmt::format("{}", fmt::join(cmp.warnings, "\n"));
    const std::vector<Recording> other{r_ff, r_full};
    const Comparison fine = compare_conditions(other, b, co);
    EXPECT_FALSE(std::any_of(fine.warnings.begin(), fine.warnings.end(),
                             [](const std::string& w) { return w.find("heel and toe markers are those of") != std::string::npos; }));
}

// The example of the comparison's documentation (docs/compare.md), from a cluster 62-74 of 101 nodes where B is 8 deg above A.
TEST(SpmSentence, SaysWhereAndHowMuchInTheVariablesWords) {
    const std::vector<double> a(101, 10.0), b(101, 18.0);
    SpmCluster c;
    c.start = 62;
    c.end = 74;
    c.p = 0.003;
    c.sign = -1;
    EXPECT_EQ(spm_cluster_sentence("LKneeAngles.X", "Left knee flexion/extension", c, a, b, 101),
              "Left knee flexion/extension: B is 8° more flexed from 62 % to 74 % of the cycle (p = 0.003)");
    c.p = 0.0004;
    EXPECT_EQ(spm_cluster_sentence("RAnkleAngles.X", "Right ankle dorsi/plantar flexion", c, b, a, 101),
              "Right ankle dorsi/plantar flexion: B is 8° more plantarflexed from 62 % to 74 % of the cycle (p < 0.001)");
    EXPECT_EQ(spm_cluster_sentence("LKnee", "left knee", c, a, b, 101),
              "Left knee: B is 8° higher from 62 % to 74 % of the cycle (p < 0.001)");
    // Narrower than 1 %: tenths, so the two ends differ; the difference at the middle node.
    c.start = 7.6;
    c.end = 8.4;
    EXPECT_EQ(spm_cluster_sentence("LHipAngles.Y", "Left hip ab/adduction", c, b, a, 101),
              "Left hip ab/adduction: B is 8° more abducted from 7.6 % to 8.4 % of the cycle (p < 0.001)");
}

// Values near 1e9 with SD sqrt(30): the one-pass sum-of-squares formula loses every digit here.
TEST(CurveStats, MeanAndSdAreStableAndSkipNaN) {
    const double big = 1e9, nan = std::nan("");
    const std::vector<std::vector<double>> curves = {{big + 4, 1, nan}, {big + 7, nan, nan}, {big + 13, 3, nan}, {big + 16, nan, 5}};
    const PointwiseStats st = pointwise_mean_sd(curves);
    EXPECT_DOUBLE_EQ(st.mean[0], big + 10);
    EXPECT_NEAR(st.sd[0], std::sqrt(30.0), 1e-6);
    EXPECT_DOUBLE_EQ(st.mean[1], 2.0);
    EXPECT_DOUBLE_EQ(st.sd[1], std::sqrt(2.0));
    EXPECT_EQ(st.n[1], 2u);
    EXPECT_DOUBLE_EQ(st.mean[2], 5.0);
    EXPECT_TRUE(std::isnan(st.sd[2]));
    const auto [lo, hi] = finite_min_max(std::vector<double>{nan, 3, -2, nan});
    EXPECT_EQ(lo, -2);
    EXPECT_EQ(hi, 3);
    EXPECT_EQ(fixed_or(nan, 2, "-"), "-");
    EXPECT_EQ(fixed_or(1.005, 1, "-"), "1.0");
}

TEST(CycleChoice, ParsesAndPrintsEveryForm) {
    for (const char* s : {"middle", "first", "last", "all", "3"}) EXPECT_EQ(to_string(parse_cycle_choice(s)), s);
    EXPECT_EQ(parse_cycle_choice("2").kind, CycleChoice::Kind::Number);
    EXPECT_THROW(parse_cycle_choice("0"), Error);
    EXPECT_THROW(parse_cycle_choice("mid"), Error);
}

}  // namespace
}  // namespace gaitcmp
