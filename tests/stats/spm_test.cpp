// SPM{t} against spm1d 0.4.53's own results on its example data (shared/data/spm), the RFT pieces
// against values known from rft1d's documentation and Student's t tables, and the CLI's bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "gaitcmp/error.hpp"
#include "gaitcmp/spm.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace gaitcmp;

struct Case {
    fs::path a, b;
    nlohmann::json ref;
};

std::optional<Case> shared_case(const std::string& name) {
    const auto root = gaitcmp::testing::shared_data();
    if (!root) return std::nullopt;
    const fs::path dir = *root / "spm";
    Case c{dir / (name + "_A.csv"), dir / (name + "_B.csv"), {}};
    if (!fs::exists(c.a) || !fs::exists(c.b) || !fs::exists(dir / (name + ".json"))) return std::nullopt;
    std::ifstream in(dir / (name + ".json"));
    c.ref = nlohmann::json::parse(in);
    return c;
}

#define REQUIRE_SPM_CASE(var, name)                                                                            \
    const auto var##_opt = shared_case(name);                                                                  \
    if (!var##_opt) GTEST_SKIP() << "shared data not found: spm/" << name << " (set GAITCMP_SHARED_DATA)";    \
    const Case& var = *var##_opt

// The reference values are spm1d's (stats.ttest2 / ttest_paired, then inference(0.05, two_tailed,
// interp)). The CSV files hold 10 significant digits, so t can agree to about 1e-9 only.
void expect_matches_spm1d(const SpmResult& r, const nlohmann::json& ref) {
    const auto& t = ref["t"];
    ASSERT_EQ(r.t.size(), static_cast<Eigen::Index>(t.size()));
    double scale = 0, worst = 0;
    for (const auto& x : t) scale = std::max(scale, std::abs(x.get<double>()));
    for (Eigen::Index i = 0; i < r.t.size(); ++i) worst = std::max(worst, std::abs(r.t(i) - t[static_cast<std::size_t>(i)].get<double>()));
    EXPECT_LT(worst, 1e-7 * scale) << "max |t - t_spm1d|";
    EXPECT_NEAR(r.df, ref["df"][1].get<double>(), 1e-8 * ref["df"][1].get<double>());
    EXPECT_NEAR(r.fwhm, ref["fwhm"].get<double>(), 1e-7 * ref["fwhm"].get<double>());
    EXPECT_NEAR(r.resels, ref["resels"].get<double>(), 1e-7 * ref["resels"].get<double>());
    EXPECT_NEAR(r.t_critical, ref["t_critical"].get<double>(), 1e-7 * ref["t_critical"].get<double>());
    const auto& clusters = ref["clusters"];
    ASSERT_EQ(r.clusters.size(), clusters.size());
    for (std::size_t k = 0; k < clusters.size(); ++k) {
        EXPECT_NEAR(r.clusters[k].start, clusters[k]["start"].get<double>(), 1e-6) << "cluster " << k;
        EXPECT_NEAR(r.clusters[k].end, clusters[k]["end"].get<double>(), 1e-6) << "cluster " << k;
        EXPECT_NEAR(r.clusters[k].p, clusters[k]["p"].get<double>(), 1e-7 * clusters[k]["p"].get<double>()) << "cluster " << k;
        EXPECT_EQ(r.clusters[k].sign, clusters[k]["sign"].get<int>()) << "cluster " << k;
    }
}

TEST(Spm, TwoSampleEqualsSpm1dWithReMLDegreesOfFreedom) {
    REQUIRE_SPM_CASE(c, "t2_SimulatedTwoLocalMax");
    const SpmResult r = spm_ttest2(read_curves_csv(c.a.string()), read_curves_csv(c.b.string()));
    expect_matches_spm1d(r, c.ref);
    // spm1d's default is unequal variances: the df is not the pooled J - 2 = 10.
    EXPECT_LT(r.df, 10.0);
}

TEST(Spm, PairedEqualsSpm1dIncludingAClusterAtTheFieldEnd) {
    REQUIRE_SPM_CASE(c, "paired_PlantarArchAngle");
    const SpmResult r = spm_ttest_paired(read_curves_csv(c.a.string()), read_curves_csv(c.b.string()));
    expect_matches_spm1d(r, c.ref);
    ASSERT_EQ(r.clusters.size(), 1u);
    EXPECT_EQ(r.clusters[0].end, 100.0);  // touches the end: not interpolated
}

TEST(Spm, JsonHasTheIssuesFields) {
    REQUIRE_SPM_CASE(c, "paired_PlantarArchAngle");
    const nlohmann::json j = spm_json(spm_ttest_paired(read_curves_csv(c.a.string()), read_curves_csv(c.b.string())));
    for (const char* k : {"test", "t", "df", "fwhm", "resels", "t_critical", "alpha", "two_tailed", "clusters"})
        EXPECT_TRUE(j.contains(k)) << k;
    EXPECT_EQ(j["test"], "paired");
    EXPECT_EQ(j["clusters"][0]["sign"], 1);
    EXPECT_FALSE(j["clusters"][0].contains("start_pct"));
    // 101 nodes: node i is i % of the cycle; spm1d's cluster starts at node 95.566.
    const nlohmann::json jp = spm_json(spm_ttest_paired(read_curves_csv(c.a.string()), read_curves_csv(c.b.string())), true);
    EXPECT_NEAR(jp["clusters"][0]["start_pct"].get<double>(), c.ref["clusters"][0]["start"].get<double>(), 1e-6);
    EXPECT_NEAR(jp["clusters"][0]["end_pct"].get<double>(), 100.0, 1e-12);
}

TEST(Spm, OneTailedKeepsOnlyPositiveClustersAtTheFullAlpha) {
    REQUIRE_SPM_CASE(c, "t2_SimulatedTwoLocalMax");
    const Eigen::MatrixXd a = read_curves_csv(c.a.string()), b = read_curves_csv(c.b.string());
    SpmOptions one;
    one.two_tailed = false;
    const SpmResult ab = spm_ttest2(a, b, one), ba = spm_ttest2(b, a, one);
    EXPECT_TRUE(ab.clusters.empty());  // spm1d's two clusters are both A < B
    // B > A one-tailed at alpha is the two-tailed threshold's tail at alpha/2 -> a lower threshold.
    EXPECT_LT(ba.t_critical, c.ref["t_critical"].get<double>());
    for (const auto& cl : ba.clusters) EXPECT_EQ(cl.sign, 1);
    // Each of spm1d's clusters (at the higher threshold) lies inside one of these.
    for (const auto& ref : c.ref["clusters"]) {
        const double start = ref["start"].get<double>(), end = ref["end"].get<double>();
        EXPECT_TRUE(std::any_of(ba.clusters.begin(), ba.clusters.end(), [&](const SpmCluster& cl) { return cl.start < start && cl.end > end; }))
            << start << "-" << end;
    }
}

// Curves shifted to start at 0 (a common normalisation) have no variation at node 0. spm1d's
// smoothness estimate divides that node's gradient by its zero variance (plus eps): the FWHM falls to
// ~1e-5 nodes and the threshold to Bonferroni's, so every cluster vanishes. Left out of the estimate,
// the FWHM stays that of the field (within 15 % of the unshifted curves'), and a warning says so.
TEST(Spm, ANodeWithoutVariationIsLeftOutOfTheSmoothness) {
    REQUIRE_SPM_CASE(c, "t2_SimulatedTwoLocalMax");
    const Eigen::MatrixXd a = read_curves_csv(c.a.string()), b = read_curves_csv(c.b.string());
    const SpmResult plain = spm_ttest2(a, b);
    EXPECT_TRUE(plain.constant_nodes.empty());
    EXPECT_TRUE(plain.warnings.empty());
    const Eigen::MatrixXd a0 = a.colwise() - a.col(0), b0 = b.colwise() - b.col(0);
    const SpmResult r = spm_ttest2(a0, b0);
    EXPECT_EQ(r.constant_nodes, std::vector<int>{0});
    EXPECT_NEAR(r.fwhm, plain.fwhm, 0.15 * plain.fwhm);
    EXPECT_LT(r.t_critical, 1.15 * plain.t_critical);
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_EQ(r.warnings[0].rfind("1 of the 101 nodes (node 0) has no variation", 0), 0u) << r.warnings[0];
    EXPECT_EQ(spm_json(r)["constant_nodes"], nlohmann::json::array({0}));
}

// rft1d.prob.RFTCalculator('T', (1,8), 101, 15.0).expected.number_of_upcrossings(u): the docstring
// gives 1.343 at u = 1.0 and 0.0223 at u = 4.5 (three significant digits, so +/- 1e-4).
TEST(SpmRft, ExpectedUpcrossingsEqualRft1dsDocumentedValues) {
    const double resels = 100.0 / 15.0;
    EXPECT_NEAR(spm::expected_upcrossings(1.0, 8.0, resels), 1.343, 5e-4);
    EXPECT_NEAR(spm::expected_upcrossings(4.5, 8.0, resels), 0.0223, 1e-4);
}

// An infinitely smooth field is one t variable: the threshold is the 0-D one of Student's t tables,
// t(0.95; 8) = 1.8595 and t(0.975; 20) = 2.0860.
TEST(SpmRft, InfinitelySmoothFieldGivesTheTableThreshold) {
    EXPECT_NEAR(spm::rft_isf(0.05, 8.0, 0.0, 101), 1.8595, 1e-4);
    EXPECT_NEAR(spm::rft_isf(0.025, 20.0, 0.0, 101), 2.0860, 1e-4);
}

// A field as rough as its nodes: RFT would be more severe than Bonferroni over the 11 nodes, and
// spm1d (withBonf) takes the Bonferroni threshold, t(1 - 0.05/11; 1e6 df) ~ z(1 - 0.05/11) = 2.6086
// (Python statistics.NormalDist().inv_cdf).
TEST(SpmRft, VeryRoughFieldFallsBackToBonferroni) {
    const double u = spm::rft_isf(0.05, 1e6, 1000.0, 11);
    EXPECT_NEAR(u, 2.6086, 1e-3);
    EXPECT_NEAR(spm::rft_sf(u, 1e6, 1000.0, 11), 0.05, 1e-9);
}

struct Files {
    gaitcmp::testing::TempDir dir;
    std::string write(const std::string& name, const std::string& text) {
        std::ofstream(dir / name) << text;
        return (dir / name).string();
    }
};

std::string rows(int n, int nodes, double offset) {
    std::string s;
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < nodes; ++j) s += (j ? "," : "") + std::to_string(std::sin(0.3 * j + i) + offset + 0.1 * i * i);
        s += "\n";
    }
    return s;
}

void expect_input_error(const std::string& args, const std::string& file, const std::string& cause) {
    const auto r = gaitcmp::testing::run(gaitcmp::testing::cli_binary() + " spm " + args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("gaitcmp: error: " + file), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(cause), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(SpmCli, BadInputNamesTheFileAndTheCauseWithStatus2) {
    Files f;
    const std::string a = f.write("a.csv", rows(5, 20, 0)), b = f.write("b.csv", rows(6, 20, 1));
    const std::string shorter = f.write("short.csv", rows(4, 19, 0));
    const std::string one = f.write("one.csv", rows(1, 20, 0));
    const std::string ragged = f.write("ragged.csv", rows(3, 20, 0) + "1,2,3\n");
    const std::string nan = f.write("nan.csv", "1,2,3\n4,nan,6\n");
    const std::string text = f.write("text.csv", "1,2,3\n4,five,6\n");
    expect_input_error(a + " " + shorter, shorter, "19 nodes");
    expect_input_error(one + " " + b, one, "at least 2");
    expect_input_error(ragged + " " + b, ragged, "different lengths");
    expect_input_error(nan + " " + b, nan, "NaN");
    expect_input_error(text + " " + b, text, "'five' is not a number");
    expect_input_error(a + " " + b + " --paired", b, "as many curves");
    expect_input_error(a + " " + (f.dir / "missing.csv").string(), (f.dir / "missing.csv").string(), "cannot open");
    expect_input_error(a + " " + f.dir.path().string(), f.dir.path().string(), "is a folder, not a CSV file");
}

// A spreadsheet's CSV starts with a UTF-8 byte-order mark: it is no part of the first number, and
// the curves are those of the same file without it.
TEST(Spm, AByteOrderMarkBeforeTheFirstCurveIsSkipped) {
    Files f;
    const std::string body = rows(5, 20, 0);
    const Eigen::MatrixXd plain = read_curves_csv(f.write("plain.csv", body));
    const Eigen::MatrixXd marked = read_curves_csv(f.write("bom.csv", "\xEF\xBB\xBF" + body));
    EXPECT_EQ(marked, plain);
}

// A number below the smallest double (1e-400, a spreadsheet's rounding of a tiny value) is read as
// 0, as strtod reads it (it was "not a number"); one above the largest is infinite and refused.
TEST(Spm, NumbersBeyondTheDoublesRangeAreReadAsStrtodReadsThem) {
    Files f;
    const Eigen::MatrixXd tiny = read_curves_csv(f.write("tiny.csv", "1e-400,2,3\n4,5,-1E-999\n"));
    ASSERT_EQ(tiny.rows(), 2);
    EXPECT_EQ(tiny(0, 0), 0.0);
    EXPECT_EQ(tiny(1, 2), 0.0);
    EXPECT_EQ(tiny(0, 1), 2.0);
    const std::string huge = f.write("huge.csv", "1,2,3\n4,1e400,6\n");
    try {
        read_curves_csv(huge);
        ADD_FAILURE() << "1e400 was read";
    } catch (const Error& e) {
        EXPECT_EQ(e.problem(), "row 2, column 2 is infinite (curves must be finite)");
    }
}

TEST(SpmCli, BadCommandLineIsStatus1AndGoodInputPrintsJson) {
    Files f;
    const std::string a = f.write("a.csv", rows(5, 20, 0)), b = f.write("b.csv", rows(6, 20, 1));
    EXPECT_EQ(gaitcmp::testing::run(gaitcmp::testing::cli_binary() + " spm " + a + " " + b + " --alpha 0.7").status, 1);
    const auto r = gaitcmp::testing::run(gaitcmp::testing::cli_binary() + " spm " + a + " " + b + " --format json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["t"].size(), 20u);
    EXPECT_EQ(j["test"], "t2");
}

TEST(Spm, LibraryRejectsNonFiniteValuesNamingTheSet) {
    Eigen::MatrixXd a = Eigen::MatrixXd::Random(4, 10), b = Eigen::MatrixXd::Random(4, 10);
    a(2, 3) = std::nan("");
    SpmOptions o;
    o.name_a = "condition A";
    try {
        spm_ttest2(a, b, o);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.file(), "condition A");
        EXPECT_NE(e.problem().find("NaN"), std::string::npos);
    }
    // Finite but so large that the variance overflows: named, not a NaN degrees of freedom.
    a(2, 3) = 0.0;
    b *= 1e300;
    o.name_b = "condition B";
    try {
        spm_ttest2(a, b, o);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.file(), "condition B");
        EXPECT_NE(e.problem().find("overflow their variance"), std::string::npos) << e.problem();
    }
}

// Paired differences that are constant but for floating-point rounding (B = A + 1 computed in
// double) do not vary: the same error as exactly constant ones, not a t of 4.5e15 from rounding.
// A tiny alpha still has a threshold, however heavy the t tail (few degrees of freedom): it grows as
// alpha falls, with no error from the root finder's bracket.
TEST(Spm, RoundingIsNoVariationAndATinyAlphaStillHasAThreshold) {
    Eigen::MatrixXd a(4, 30);
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 30; ++j) a(i, j) = std::sin(0.37 * j + 1.3 * i) * 3.0 + 0.1 * i;
    const Eigen::MatrixXd b = (a.array() + 1.0).matrix();
    ASSERT_GT(((a - b).array() + 1.0).abs().maxCoeff(), 0.0) << "the example needs rounding in A - B";
    SpmOptions o;
    try {
        spm_ttest_paired(a, b, o);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(e.problem().find("the curves do not vary"), std::string::npos) << e.what();
    }
    Eigen::MatrixXd c = a;
    c(1, 7) += 1e-6;  // a real, if small, variation is tested
    EXPECT_NO_THROW(spm_ttest_paired(c, b, o));
    double previous = 0.0;
    for (const double alpha : {0.05, 1e-5, 1e-30, 1e-60, 1e-300}) {
        SCOPED_TRACE(alpha);
        o.alpha = alpha;
        const SpmResult r = spm_ttest_paired(c, (b.array() * 0.9).matrix(), o);
        EXPECT_TRUE(std::isfinite(r.t_critical));
        EXPECT_GT(r.t_critical, previous);
        previous = r.t_critical;
    }
}

}  // namespace
