// The alignment maths, the metrics and the CMC against hand-computed and closed-form values.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "gaitcmp/compare.hpp"
#include "gaitcmp/error.hpp"
#include "gaitcmp/spm.hpp"

namespace gaitcmp {
namespace {

constexpr double kPi = std::numbers::pi;

// A recording with given angle curves (one per name), its cycles given as frame ranges.
Recording make_recording(std::string file, int first_frame, double rate, std::vector<std::string> names,
                         std::vector<std::vector<double>> values, std::vector<CycleRange> cycles) {
    Recording r;
    r.file = std::move(file);
    r.angles.markerset = "test";
    r.angles.rate_hz = rate;
    r.angles.first_frame = first_frame;
    r.angles.frame_count = values.front().size();
    r.angles.names = std::move(names);
    r.angles.values_deg = std::move(values);
    r.cycles = std::move(cycles);
    return r;
}

TEST(Alignment, ScaleFactorIsLongerOverShorter) {
    EXPECT_DOUBLE_EQ(scale_factor(1.53, 1.02), 1.5);
    EXPECT_DOUBLE_EQ(scale_factor(1.0, 1.0), 1.0);
    EXPECT_TRUE(std::isnan(scale_factor(1.0, 0.0)));
}

TEST(Alignment, ShorterStepIsStretchedByK) {
    // A: 9 samples at 10 Hz (0.8 s); B: 5 samples at 10 Hz (0.4 s). k = 0.8 / 0.4 = 2.
    // B is linear, B_j = 10 + 3 j, so read at A's times t_i = i/10, i.e. at B's own times t_i / k,
    // it is 10 + 1.5 i (hand-computed); A keeps its own samples.
    std::vector<double> a = {0, 1, 2, 3, 4, 5, 6, 7, 8};
    std::vector<double> b = {10, 13, 16, 19, 22};
    const AlignedCurves al = align_cycles(a, 10.0, b, 10.0, TimeMode::Scale);
    EXPECT_EQ(al.reference, Role::A);
    EXPECT_DOUBLE_EQ(al.k, 2.0);
    ASSERT_EQ(al.a_deg.size(), 9u);
    ASSERT_EQ(al.b_deg.size(), 9u);
    for (std::size_t i = 0; i < 9; ++i) {
        EXPECT_EQ(al.a_deg[i], a[i]);
        EXPECT_NEAR(al.b_deg[i], 10 + 1.5 * static_cast<double>(i), 1e-12) << i;
        EXPECT_NEAR(al.time_s[i], static_cast<double>(i) / 10.0, 1e-15);
        EXPECT_NEAR(al.percent[i], 12.5 * static_cast<double>(i), 1e-12);
    }
    // Samples that fall on B's own samples are B's values exactly.
    for (std::size_t i = 0; i < 9; i += 2) EXPECT_EQ(al.b_deg[i], b[i / 2]);
}

TEST(Alignment, LongerStepMayBeB) {
    // A: 4 samples at 100 Hz (0.03 s), B: 7 samples at 100 Hz (0.06 s): k = 2, B is the reference.
    std::vector<double> a = {1, 2, 3, 4};
    std::vector<double> b = {0, 0, 0, 0, 0, 0, 0};
    const AlignedCurves al = align_cycles(a, 100.0, b, 100.0, TimeMode::Scale);
    EXPECT_EQ(al.reference, Role::B);
    EXPECT_DOUBLE_EQ(al.k, 2.0);
    ASSERT_EQ(al.a_deg.size(), 7u);
    const double expected[] = {1, 1.5, 2, 2.5, 3, 3.5, 4};
    for (std::size_t i = 0; i < 7; ++i) EXPECT_NEAR(al.a_deg[i], expected[i], 1e-12);
}

TEST(Alignment, DifferentRatesScaleByDuration) {
    // A: 1 s at 10 Hz (11 samples), B: 0.5 s at 20 Hz (11 samples). k = 2; B read at t_i / 2.
    std::vector<double> a(11, 0.0), b(11);
    for (std::size_t j = 0; j < 11; ++j) b[j] = 4.0 * static_cast<double>(j) / 20.0;  // 4 deg/s of B's time
    const AlignedCurves al = align_cycles(a, 10.0, b, 20.0, TimeMode::Scale);
    EXPECT_DOUBLE_EQ(al.k, 2.0);
    for (std::size_t i = 0; i < 11; ++i) EXPECT_NEAR(al.b_deg[i], 4.0 * (static_cast<double>(i) / 10.0) / 2.0, 1e-12);
}

TEST(Alignment, NormalizeGives101PointsFromStrikeToStrike) {
    // A linear ramp over 201 samples: the 0-100 % curve is the ramp at every other sample.
    std::vector<double> a(201);
    for (std::size_t j = 0; j < a.size(); ++j) a[j] = static_cast<double>(j);
    const auto n = normalize_cycle(a, 100.0);
    ASSERT_EQ(n.size(), 101u);
    for (std::size_t p = 0; p <= 100; ++p) EXPECT_EQ(n[p], 2.0 * static_cast<double>(p));
    // Not a multiple: 51 samples, so 1 % = 0.5 samples.
    std::vector<double> b(51);
    for (std::size_t j = 0; j < b.size(); ++j) b[j] = 3.0 * static_cast<double>(j);
    const auto m = normalize_cycle(b, 50.0);
    for (std::size_t p = 0; p <= 100; ++p) EXPECT_NEAR(m[p], 1.5 * static_cast<double>(p), 1e-12);
}

TEST(Alignment, MissingSamplesStayMissing) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<double> a = {0, 1, 2, nan, 4, 5, 6, 7};
    const std::vector<double> at = {0.5, 2.5, 3.0, 3.5, 4.5, 7.0, 7.5};  // sample units at 1 Hz
    const auto r = resample_curve(a, 1.0, at);
    EXPECT_NEAR(r[0], 0.5, 1e-12);
    EXPECT_TRUE(std::isnan(r[1]));  // next to the missing sample
    EXPECT_TRUE(std::isnan(r[2]));
    EXPECT_TRUE(std::isnan(r[3]));
    EXPECT_FALSE(std::isnan(r[4]));
    EXPECT_EQ(r[5], 7.0);
    EXPECT_TRUE(std::isnan(r[6]));  // past the end
}

TEST(Metrics, SinesWithOffsetAndPhaseHaveClosedFormValues) {
    // A = sin x, B = sin(x + phi) - c over whole periods (N samples, endpoint excluded).
    // A - B = sin x - sin(x + phi) + c, whose mean is c and mean square 2 sin^2(phi/2) + c^2;
    // r = cos(phi); max |A - B| = 2 |sin(phi/2)| + c when c >= 0.
    const std::size_t n = 3600;
    const double phi = kPi / 6, c = 2.5;
    std::vector<double> a(n), b(n), pct(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double x = 2 * kPi * static_cast<double>(i) / static_cast<double>(n);
        a[i] = std::sin(x);
        b[i] = std::sin(x + phi) - c;
        pct[i] = 100.0 * static_cast<double>(i) / static_cast<double>(n);
    }
    const JointMetrics m = curve_metrics(a, b, pct);
    EXPECT_EQ(m.samples, n);
    EXPECT_NEAR(m.mean_signed_diff_deg, c, 1e-12);
    EXPECT_NEAR(m.rmsd_deg, std::sqrt(2 * std::pow(std::sin(phi / 2), 2) + c * c), 1e-12);
    EXPECT_NEAR(m.pearson_r, std::cos(phi), 1e-12);
    EXPECT_NEAR(m.max_abs_diff_deg, 2 * std::sin(phi / 2) + c, 1e-5);
    // sin x - sin(x + phi) = -2 cos(x + phi/2) sin(phi/2) peaks where cos(x + phi/2) = -1: x = pi - phi/2,
    // i.e. at (pi - phi/2) / (2 pi) = 45.83 % of the period.
    EXPECT_NEAR(m.max_abs_diff_at_pct, 100.0 * (kPi - phi / 2) / (2 * kPi), 0.03);
    // Mean of |sin x - sin(x+phi) + c| = c here, since c > 2 sin(phi/2) makes every difference positive.
    EXPECT_NEAR(m.mean_abs_diff_deg, c, 1e-12);
    EXPECT_NEAR(m.rom_a_deg, 2.0, 1e-5);
    EXPECT_NEAR(m.rom_b_deg, 2.0, 1e-5);
    EXPECT_NEAR(m.rom_diff_deg, 0.0, 1e-5);
    EXPECT_TRUE(std::isnan(m.cmc));
}

TEST(Metrics, IdenticalCurvesDifferByNothing) {
    std::vector<double> a = {1, 5, 2, 8, 3}, pct = {0, 25, 50, 75, 100};
    const JointMetrics m = curve_metrics(a, a, pct);
    EXPECT_EQ(m.mean_abs_diff_deg, 0.0);
    EXPECT_EQ(m.rmsd_deg, 0.0);
    EXPECT_DOUBLE_EQ(m.pearson_r, 1.0);
    EXPECT_EQ(m.rom_a_deg, 7.0);
}

TEST(Metrics, PearsonOfOppositeRampsIsMinusOne) {
    std::vector<double> a = {0, 1, 2, 3}, b = {3, 2, 1, 0};
    EXPECT_DOUBLE_EQ(pearson_r(a, b), -1.0);
    std::vector<double> flat = {1, 1, 1, 1};
    EXPECT_TRUE(std::isnan(pearson_r(a, flat)));
}

TEST(Cmc, EqualCurvesGiveOne) {
    std::vector<std::vector<double>> curves(3, std::vector<double>{0, 1, 4, 9, 4, 1});
    EXPECT_DOUBLE_EQ(kadaba_cmc(curves), 1.0);
    EXPECT_DOUBLE_EQ(mean_sd(curves), 0.0);
}

TEST(Cmc, OffsetSinesMatchKadabaFormulaByHand) {
    // Y1 = sin, Y2 = sin + c over T points of a whole period (sum sin = 0, sum sin^2 = T/2).
    // Ybar_t = sin + c/2: within sum = 2 T (c/2)^2 = T c^2 / 2, divided by T (N - 1) = T gives c^2 / 2.
    // Ybar = c/2: total sum = sum (sin - c/2)^2 + (sin + c/2)^2 = T + T c^2 / 2, divided by 2T - 1.
    // CMC = sqrt(1 - (c^2/2) (2T - 1) / (T + T c^2 / 2)).
    const std::size_t t = 100;
    const double c = 0.5;
    std::vector<std::vector<double>> curves(2, std::vector<double>(t));
    for (std::size_t i = 0; i < t; ++i) {
        const double s = std::sin(2 * kPi * static_cast<double>(i) / static_cast<double>(t));
        curves[0][i] = s;
        curves[1][i] = s + c;
    }
    const double T = static_cast<double>(t);
    const double expected = std::sqrt(1 - (c * c / 2) * (2 * T - 1) / (T + T * c * c / 2));
    EXPECT_NEAR(kadaba_cmc(curves), expected, 1e-12);
    // SD of two values s and s + c is c / sqrt(2) at every point.
    EXPECT_NEAR(mean_sd(curves), c / std::sqrt(2.0), 1e-12);
}

TEST(Cmc, UnrelatedCurvesAreNotANumber) {
    // Anti-phase curves: the within-point variance exceeds the total one, the CMC would be complex.
    std::vector<std::vector<double>> curves = {{1, -1, 1, -1}, {-1, 1, -1, 1}};
    EXPECT_TRUE(std::isnan(kadaba_cmc(curves)));
    EXPECT_TRUE(std::isnan(kadaba_cmc(std::vector<std::vector<double>>{{1, 2, 3}})));
}

TEST(Joints, SideAndDisplayName) {
    EXPECT_EQ(name_side("LKnee"), Side::Left);
    EXPECT_EQ(name_side("RAnkle"), Side::Right);
    EXPECT_EQ(name_side("LeftHip"), Side::Left);
    EXPECT_EQ(name_side("Lumbar"), std::nullopt);
    EXPECT_EQ(name_side("Trunk"), std::nullopt);
    EXPECT_EQ(joint_display_name("LKnee"), "left knee");
    EXPECT_EQ(joint_display_name("RFootProgress"), "right foot progress");
    EXPECT_EQ(joint_display_name("Trunk"), "Trunk");
}

// 30 samples 0, 1, 2, ... plus `offset`.
std::vector<double> ramp(double offset) {
    std::vector<double> v(30);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<double>(i) + offset;
    return v;
}

// Identical recordings (a trial against itself) name no joint as "differing most", nor do ones
// that differ by less than the tables show (0.1 deg).
TEST(Compare, IdenticalRecordingsAreSaidToGiveTheSameAngles) {
    const std::vector<std::string> names = {"LHip", "LKnee"};
    const Recording a = make_recording("a.c3d", 1, 100, names, {ramp(1), ramp(3)}, {{Side::Left, 11, 20}});
    EXPECT_EQ(compare_recordings(a, a).conclusion, "The recordings give the same angles: no joint differs.");
    const Recording b = make_recording("b.c3d", 1, 100, names, {ramp(1.01), ramp(3)}, {{Side::Left, 11, 20}});
    EXPECT_EQ(compare_recordings(a, b).conclusion, "No joint differs by 0.05° or more (the largest difference is 0.01°).");
}

TEST(Compare, RanksJointsAndConcludesInThePapersStyle) {
    // Left cycle frames 11-20 in both (10 samples); A - B is 1 deg for LHip, 3 for LKnee, 2 for LAnkle.
    const std::vector<std::string> names = {"LHip", "LKnee", "LAnkle"};
    Recording a = make_recording("a.c3d", 1, 100, names, {ramp(1), ramp(3), ramp(2)}, {{Side::Left, 11, 20}});
    Recording b = make_recording("b.c3d", 1, 100, names, {ramp(0), ramp(0), ramp(0)}, {{Side::Left, 11, 20}});
    const Comparison c = compare_recordings(a, b);
    ASSERT_EQ(c.joints.size(), 3u);
    ASSERT_EQ(c.ranking.size(), 3u);
    EXPECT_EQ(c.ranking[0].joint, "LKnee");
    EXPECT_EQ(c.ranking[1].joint, "LAnkle");
    EXPECT_EQ(c.ranking[2].joint, "LHip");
    EXPECT_NEAR(c.ranking[0].mean_abs_diff_deg, 3.0, 1e-12);
    EXPECT_EQ(c.conclusion.rfind("The left knee differs most (mean 3.0°", 0), 0u) << c.conclusion;
    EXPECT_NE(c.conclusion.find("the left hip least (1.0°)."), std::string::npos) << c.conclusion;
    // Table rows every 30 frames of a 10-frame step: only the first, at the foot strike.
    ASSERT_EQ(c.joints[0].table.size(), 1u);
    EXPECT_EQ(*c.joints[0].table[0].frame_a, 11.0);
    EXPECT_EQ(c.joints[0].table[0].angle_a_deg, 11.0);  // frame 11 = index 10, ramp(1) = 11
}

TEST(Compare, TableRowsAreEvery30FramesFromTheStepStart) {
    // The paper's Tables 1-3: frames 313-466 of A against 368-521 of B (154 frames each, k = 1):
    // rows at 313, 343, ..., 463 in A and 368, 398, ..., 518 in B.
    const std::size_t n = 600;
    std::vector<double> va(n), vb(n);
    for (std::size_t i = 0; i < n; ++i) {
        va[i] = std::sin(static_cast<double>(i) / 20.0);
        vb[i] = std::cos(static_cast<double>(i) / 30.0);
    }
    Recording a = make_recording("a", 1, 100, {"LKnee"}, {va}, {{Side::Left, 313, 466}});
    Recording b = make_recording("b", 1, 100, {"LKnee"}, {vb}, {{Side::Left, 368, 521}});
    const Comparison c = compare_recordings(a, b);
    const auto& t = c.joints.at(0).table;
    ASSERT_EQ(t.size(), 6u);
    for (std::size_t r = 0; r < t.size(); ++r) {
        EXPECT_EQ(*t[r].frame_a, 313.0 + 30.0 * static_cast<double>(r));
        EXPECT_EQ(*t[r].frame_b, 368.0 + 30.0 * static_cast<double>(r));
        EXPECT_EQ(t[r].angle_a_deg, va[312 + 30 * r]);
        EXPECT_EQ(t[r].angle_b_deg, vb[367 + 30 * r]);
        EXPECT_DOUBLE_EQ(t[r].abs_diff_deg, std::abs(va[312 + 30 * r] - vb[367 + 30 * r]));
    }
    EXPECT_DOUBLE_EQ(c.joints[0].aligned.k, 1.0);
    EXPECT_EQ(c.joints[0].aligned.a_deg.size(), 154u);
}

TEST(Compare, SeveralCyclesGiveCmcAndMeanSd) {
    // Three identical cycles in A, three identical ones in B offset by 1 deg: within CMC 1, SD 0.
    const std::size_t n = 40;
    std::vector<double> va(n), vb(n);
    for (std::size_t i = 0; i < n; ++i) {
        va[i] = std::sin(2 * kPi * static_cast<double>(i % 10) / 10.0);
        vb[i] = va[i] + 1.0;
    }
    const std::vector<CycleRange> cyc = {{Side::Left, 1, 11}, {Side::Left, 11, 21}, {Side::Left, 21, 31}};
    Recording a = make_recording("a", 1, 100, {"LKnee"}, {va}, cyc);
    Recording b = make_recording("b", 1, 100, {"LKnee"}, {vb}, cyc);
    for (TimeMode mode : {TimeMode::Scale, TimeMode::Normalize}) {
        CompareOptions o;
        o.time = mode;
        const Comparison c = compare_recordings(a, b, o);
        ASSERT_TRUE(c.several_cycles);
        const auto& m = c.joints.at(0).metrics;
        EXPECT_NEAR(m.mean_signed_diff_deg, -1.0, 1e-9);
        EXPECT_NEAR(m.cmc_within_a, 1.0, 1e-12);
        EXPECT_NEAR(m.cmc_within_b, 1.0, 1e-12);
        EXPECT_NEAR(m.mean_sd_a_deg, 0.0, 1e-12);
        EXPECT_TRUE(std::isfinite(m.cmc));
        EXPECT_LT(m.cmc, 1.0);
    }
}

// Sets: a cycle with a gap in its curve cannot enter SPM (it takes whole curves): it is left out of
// that variable's SPM with a warning naming the file, the cycle and the variable, and the other
// variable keeps it.
TEST(CompareSets, ACycleWithAGapIsLeftOutOfSpmAndSaid) {
    const std::size_t n = 40;
    std::vector<double> knee(n), hip(n);
    for (std::size_t i = 0; i < n; ++i) {
        knee[i] = 30.0 * std::sin(2 * kPi * static_cast<double>(i % 10) / 10.0) + 0.1 * static_cast<double>(i % 7);
        hip[i] = 0.5 * knee[i] + 0.05 * static_cast<double>(i % 3);
    }
    const std::vector<CycleRange> cyc = {{Side::Left, 1, 11}, {Side::Left, 11, 21}, {Side::Left, 21, 31}};
    std::vector<double> knee_gap = knee;
    knee_gap[14] = knee_gap[15] = std::numeric_limits<double>::quiet_NaN();  // frames 15-16: the second cycle
    const std::vector<Recording> a = {make_recording("a.c3d", 1, 100, {"LKnee", "LHip"}, {knee, hip}, cyc)};
    std::vector<double> knee_b = knee, hip_b = hip;
    for (auto& v : knee_b) v += 2.0;
    const std::vector<Recording> b = {make_recording("b.c3d", 1, 100, {"LKnee", "LHip"}, {knee_gap, hip_b}, cyc)};
    const Comparison c = compare_conditions(a, b);
    ASSERT_EQ(c.joints.size(), 2u);
    const auto& k = c.joints[0].name == "LKnee" ? c.joints[0] : c.joints[1];
    const auto& h = c.joints[0].name == "LKnee" ? c.joints[1] : c.joints[0];
    ASSERT_EQ(k.incomplete_cycles.size(), 1u);
    EXPECT_EQ(k.incomplete_cycles[0].role, Role::B);
    EXPECT_EQ(k.incomplete_cycles[0].range.start_frame, 11);
    EXPECT_EQ(k.incomplete_cycles[0].missing_frames, 2u);
    EXPECT_TRUE(h.incomplete_cycles.empty());
    ASSERT_TRUE(k.spm && h.spm);
    EXPECT_EQ(k.spm->n_b, 2);  // the gap's cycle left out
    EXPECT_EQ(h.spm->n_b, 3);
    const std::string said = "b.c3d: the left cycle of frames 11-21 has 2 frame(s) without a value in LKnee: SPM leaves that cycle "
                             "out of that variable (the mean curves keep its other frames)";  // no normative data: no GPS
    EXPECT_NE(std::find(c.warnings.begin(), c.warnings.end(), said), c.warnings.end()) << testing::PrintToString(c.warnings);
}

// SPM per trial: each trial's cycles are f + g and f - g around its own mean curve (101 frames a
// cycle at 100 Hz, so normalising takes the samples as they are and the mean is exact). The test's
// samples are then the trials' means, two per condition, and its t is spm_ttest2's of those known
// curves; pooled, the four cycles of each condition are the samples.
TEST(CompareSets, SpmPerTrialTestsEachTrialsMeanCurve) {
    const auto f = [](double t, double shift) { return 20.0 * std::sin(2 * kPi * t) + 4.0 * std::cos(6 * kPi * t) + shift; };
    const auto g = [](double t) { return 3.0 * std::sin(4 * kPi * t) + 1.5 * std::sin(2 * kPi * t); };
    const auto bump = [](double t) { return 6.0 * std::exp(-std::pow((t - 0.6) / 0.08, 2)); };
    const auto trial = [&](const std::string& file, double shift, bool with_bump) {
        std::vector<double> v(201);
        for (std::size_t k = 0; k < v.size(); ++k) {
            const bool second = k > 100;
            const double t = static_cast<double>(second ? k - 100 : k) / 100.0;
            v[k] = f(t, shift) + (with_bump ? bump(t) : 0.0) + (second ? -g(t) : g(t));
        }
        return make_recording(file, 1, 100, {"LKnee"}, {v}, {{Side::Left, 1, 101}, {Side::Left, 101, 201}});
    };
    const std::vector<Recording> a = {trial("a1.c3d", 0.0, false), trial("a2.c3d", 1.0, false)};
    const std::vector<Recording> b = {trial("b1.c3d", 0.5, true), trial("b2.c3d", 2.5, true)};
    CompareOptions o;
    o.spm_unit = SpmUnit::Trial;
    const Comparison per_trial = compare_conditions(a, b, o);
    ASSERT_TRUE(per_trial.joints.at(0).spm) << per_trial.joints[0].spm_note;
    const SpmResult& r = *per_trial.joints[0].spm;
    Eigen::MatrixXd ma(2, 101), mb(2, 101);
    for (int p = 0; p <= 100; ++p) {
        const double t = p / 100.0;
        ma(0, p) = f(t, 0.0);
        ma(1, p) = f(t, 1.0);
        mb(0, p) = f(t, 0.5) + bump(t);
        mb(1, p) = f(t, 2.5) + bump(t);
    }
    const SpmResult expected = spm_ttest2(ma, mb);
    EXPECT_EQ(r.n_a, 2);
    EXPECT_EQ(r.n_b, 2);
    EXPECT_LT((r.t - expected.t).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_NEAR(r.df, expected.df, 1e-9);
    const Comparison pooled = compare_conditions(a, b);
    ASSERT_TRUE(pooled.joints.at(0).spm);
    EXPECT_EQ(pooled.joints[0].spm->n_a, 4);
    // One trial per condition cannot be tested per trial, whatever its cycles.
    const Comparison one = compare_conditions(std::vector<Recording>{a[0]}, b, o);
    EXPECT_FALSE(one.joints.at(0).spm);
    EXPECT_EQ(one.joints[0].spm_note,
              "condition A has 1 trial with a complete cycle on the left side (SPM needs at least 2 per condition, one mean curve per trial)");
}

TEST(Compare, MismatchedAngleNamesAreAnError) {
    std::vector<double> v(20, 1.0);
    Recording a = make_recording("a.c3d", 1, 100, {"LKnee"}, {v}, {{Side::Left, 1, 10}});
    Recording b = make_recording("b.c3d", 1, 100, {"LHip"}, {v}, {{Side::Left, 1, 10}});
    EXPECT_THROW(compare_recordings(a, b), Error);
}

TEST(Compare, CycleOutsideTheTrialIsAnError) {
    std::vector<double> v(20, 1.0);
    Recording a = make_recording("a.c3d", 1, 100, {"LKnee"}, {v}, {{Side::Left, 5, 30}});
    Recording b = make_recording("b.c3d", 1, 100, {"LKnee"}, {v}, {{Side::Left, 1, 10}});
    try {
        compare_recordings(a, b);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.file(), "a.c3d");
    }
}

TEST(Compare, NoCycleOnASideIsAnError) {
    std::vector<double> v(20, 1.0);
    Recording a = make_recording("a.c3d", 1, 100, {"RKnee"}, {v}, {{Side::Left, 1, 10}});
    Recording b = make_recording("b.c3d", 1, 100, {"RKnee"}, {v}, {{Side::Right, 1, 10}});
    EXPECT_THROW(compare_recordings(a, b), Error);
}

TEST(FrameRange, ParsesStartEnd) {
    EXPECT_EQ(parse_frame_range("313:466", "--range-a"), (std::pair<int, int>{313, 466}));
    EXPECT_THROW(parse_frame_range("466:313", "--range-a"), Error);
    EXPECT_THROW(parse_frame_range("313-466", "--range-a"), Error);
    EXPECT_THROW(parse_frame_range("a:b", "--range-a"), Error);
}

}  // namespace
}  // namespace gaitcmp
