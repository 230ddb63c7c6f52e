// SPM{t} on null data: smooth Gaussian random curves with no effect. Random field theory promises a
// family-wise false-positive rate of alpha: here 5 %, within the issue's +/- 1.5 % (3 standard
// errors for 2000 simulations: sqrt(0.05 * 0.95 / 2000) = 0.49 %; each test runs 4000).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "gaitcmp/spm.hpp"

namespace {

using namespace gaitcmp;

// Smooth Gaussian fields: white noise convolved with a Gaussian kernel whose FWHM is given in nodes
// (sigma = FWHM / sqrt(8 ln 2)), on a line padded by 4 sigma at each end and then cropped, so every
// node has the same variance (the field is stationary), as rft1d.random.randn1d builds them.
class FieldGenerator {
public:
    FieldGenerator(int nodes, double fwhm, std::uint64_t seed) : nodes_(nodes), rng_(seed) {
        const double sigma = fwhm / std::sqrt(8.0 * std::numbers::ln2);
        half_ = static_cast<int>(std::ceil(4.0 * sigma));
        for (int k = -half_; k <= half_; ++k) kernel_.push_back(std::exp(-0.5 * k * k / (sigma * sigma)));
        noise_.resize(static_cast<std::size_t>(nodes + 2 * half_));
    }

    Eigen::MatrixXd fields(int n) {
        Eigen::MatrixXd y(n, nodes_);
        for (int i = 0; i < n; ++i) {
            for (double& x : noise_) x = normal_(rng_);
            for (int j = 0; j < nodes_; ++j) {
                double s = 0;
                for (std::size_t k = 0; k < kernel_.size(); ++k) s += kernel_[k] * noise_[static_cast<std::size_t>(j) + k];
                y(i, j) = s;
            }
        }
        return y;
    }

private:
    int nodes_, half_ = 0;
    std::mt19937_64 rng_;
    std::normal_distribution<double> normal_;
    std::vector<double> kernel_, noise_;
};

constexpr int kSimulations = 4000;
constexpr int kNodes = 101;
constexpr double kFwhm = 15.0;

TEST(SpmNull, TwoSampleFamilyWiseFalsePositiveRateIsFivePercent) {
    FieldGenerator gen(kNodes, kFwhm, 20240611);
    int rejected = 0;
    double fwhm_sum = 0;
    for (int s = 0; s < kSimulations; ++s) {
        const SpmResult r = spm_ttest2(gen.fields(8), gen.fields(12));
        rejected += r.clusters.empty() ? 0 : 1;
        fwhm_sum += r.fwhm;
    }
    const double fpr = static_cast<double>(rejected) / kSimulations;
    std::printf("two-sample 8 vs 12, %d nodes, FWHM %.0f: FPR %.4f over %d simulations (mean estimated FWHM %.2f)\n", kNodes,
                kFwhm, fpr, kSimulations, fwhm_sum / kSimulations);
    EXPECT_NEAR(fpr, 0.05, 0.015);
}

TEST(SpmNull, PairedFamilyWiseFalsePositiveRateIsFivePercent) {
    FieldGenerator gen(kNodes, kFwhm, 19960101);
    int rejected = 0;
    for (int s = 0; s < kSimulations; ++s) rejected += spm_ttest_paired(gen.fields(10), gen.fields(10)).clusters.empty() ? 0 : 1;
    const double fpr = static_cast<double>(rejected) / kSimulations;
    std::printf("paired 10 pairs, %d nodes, FWHM %.0f: FPR %.4f over %d simulations\n", kNodes, kFwhm, fpr, kSimulations);
    EXPECT_NEAR(fpr, 0.05, 0.015);
}

// Groups of equal size whose variances differ (SD 1 and 2): the pooled t equals Welch's t, and the
// ReML-corrected df keeps the rate at alpha (with df = J - 2 it is about 6.5 %). With unequal sizes
// spm1d's pooled t is not protected (docs/statistics.md gives the measured rates).
TEST(SpmNull, UnequalVariancesInEqualGroupsKeepTheRateWithTheCorrectedDf) {
    FieldGenerator gen(kNodes, kFwhm, 777);
    int rejected = 0;
    for (int s = 0; s < kSimulations; ++s) rejected += spm_ttest2(gen.fields(10), 2.0 * gen.fields(10)).clusters.empty() ? 0 : 1;
    const double fpr = static_cast<double>(rejected) / kSimulations;
    std::printf("two-sample 10 (SD 1) vs 10 (SD 2): FPR %.4f over %d simulations\n", fpr, kSimulations);
    EXPECT_NEAR(fpr, 0.05, 0.015);
}

}  // namespace
