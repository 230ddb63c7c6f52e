// Random field theory for 1-D t fields: the probabilities behind the SPM{t} critical threshold and
// the cluster-level and set-level p values.
//
// Sources (the formulas; the behaviour at the edges follows rft1d 0.4, rft1d/prob.py, which itself
// follows spm_P_RF.m of SPM8/SPM12):
// - Worsley KJ, Marrett S, Neelin P, Vandal AC, Friston KJ, Evans AC (1996). A unified statistical
//   approach for determining significant signals in images of cerebral activation. Human Brain
//   Mapping 4:58-73. The Euler-characteristic (EC) densities of a t field with v degrees of freedom:
//     rho0(u) = P(T_v > u),   rho1(u) = sqrt(4 ln 2) / (2 pi) * (1 + u^2 / v)^(-(v - 1) / 2).
//   For a 1-D field of R0 = 1 segment and R1 = (nodes - 1) / FWHM resels the expected number of
//   upcrossings of u is E[c] = R0 rho0(u) + R1 rho1(u).
// - Friston KJ, Worsley KJ, Frackowiak RSJ, Mazziotta JC, Evans AC (1994). Assessing the significance
//   of focal activations using their spatial extent. Human Brain Mapping 1:210-220. The extent of an
//   upcrossing is approximately exponential in 1-D: P(k > x) = exp(-beta x^2/D) with D = 1,
//   beta = (Gamma(D/2 + 1) / E[k])^(2/D), E[k] = R1 rho0(u) / (R1 rho1(u)) (expected resels per
//   upcrossing); the number of clusters is Poisson with mean E[c] P(k > x), so
//   P(c or more clusters of extent >= x) = 1 - PoissonCDF(c - 1; E[c] P(k > x)).
// - Pataky TC (2016). rft1d: Smooth one-dimensional random field upcrossing probabilities. Journal of
//   Statistical Software 71(7):1-22 (the 1-D case, the Bonferroni bound for rough fields).
// The special functions are Boost.Math's (Student's t, gamma, Poisson).
#include <fmt/format.h>

#include <algorithm>
#include <boost/math/distributions/poisson.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "gaitcmp/error.hpp"
#include "gaitcmp/spm.hpp"

namespace gaitcmp::spm {

namespace {
// rft1d keeps each EC density at least machine epsilon (spm12's "max(EC, eps)") and adds eps to the
// Poisson mean, so probabilities stay defined when a density underflows.
constexpr double kEps = std::numeric_limits<double>::epsilon();

double t_sf(double u, double df) {
    const boost::math::students_t_distribution<double> dist(df);
    return boost::math::cdf(boost::math::complement(dist, u));
}

struct EcDensity {
    double rho0 = 0, rho1 = 0;
};

EcDensity ec_density_t(double u, double df) {
    const double rho1 = std::sqrt(4.0 * std::numbers::ln2) / (2.0 * std::numbers::pi) * std::pow(1.0 + u * u / df, (1.0 - df) / 2.0);
    return {std::max(t_sf(u, df), kEps), std::max(rho1, kEps)};
}

// rft1d.prob.rft for one t field (n = 1) on an unbroken 1-D search region (R0 = 1): the probability
// of c or more upcrossings of height u, each of at least k resels. nodes > 0 enables the Bonferroni
// comparison of rft1d's withBonf (only for c = 1, k = 0, the field maximum).
double rft_probability(int c, double k, double u, double df, double resels, int nodes) {
    const double r1 = resels > 0 ? resels : kEps;  // an infinitely smooth field (rft1d: R[1] == 0)
    const EcDensity ec = ec_density_t(u, df);
    const double expected_clusters = ec.rho0 + r1 * ec.rho1;
    const double expected_resels_per_cluster = ec.rho0 * r1 / (r1 * ec.rho1);
    double p_extent = 1.0;  // P(an upcrossing's extent >= k); D = 1
    if (k != 0) {
        const double beta = std::pow(boost::math::tgamma(1.5) / expected_resels_per_cluster, 2.0);
        p_extent = std::exp(-beta * k * k);
    }
    double p = 0;
    if (p_extent != 0) {
        const double mean = (expected_clusters + kEps) * p_extent;
        if (mean > 0) p = 1.0 - boost::math::cdf(boost::math::poisson_distribution<double>(mean), static_cast<double>(c - 1));
    }
    if (c == 1 && k == 0) {
        const double p0 = std::min(t_sf(u, df), 1.0);  // the 0-D probability at one node
        if (nodes > 0) p = std::min(p, std::min(static_cast<double>(nodes) * p0, 1.0));
        p = std::max(p, p0);
    }
    return p;
}
}  // namespace

double expected_upcrossings(double u, double df, double resels) {
    const EcDensity ec = ec_density_t(u, df);
    return ec.rho0 + resels * ec.rho1;
}

double rft_sf(double u, double df, double resels, int nodes) { return rft_probability(1, 0.0, u, df, resels, nodes); }

double rft_isf(double alpha, double df, double resels, int nodes) {
    // rft_sf decreases with u and is at least P(T > 0) = 0.5 at u = 0, so for alpha < 0.5 the root is
    // positive. rft1d minimises (sf(u) - alpha)^2 with Nelder-Mead (xtol 1e-9) from the Bonferroni
    // guess; a bracketing root finder reaches the same root to full double precision.
    const auto f = [&](double u) { return rft_sf(u, df, resels, nodes) - alpha; };
    double lo = 0.0, hi = 1.0;
    // With one or two degrees of freedom the t tail is heavy: p = 1e-5 at df = 1 needs t near 3e6.
    while (f(hi) > 0 && hi < 1e300) {
        lo = hi;
        hi *= 2.0;
    }
    // Past 1e300 (an alpha below what a double's t field can reach): said, rather than left to the
    // root finder.
    if (f(hi) > 0)
        throw Error("spm", fmt::format("alpha is too small for {:g} degrees of freedom: the critical t of p = {:g} passes {:g}",
                                       df, alpha, hi));
    std::uintmax_t iterations = 200;
    const auto [a, b] = boost::math::tools::toms748_solve(f, lo, hi, boost::math::tools::eps_tolerance<double>(50), iterations);
    return 0.5 * (a + b);
}

double rft_p_cluster(double extent_resels, double u, double df, double resels, int nodes) {
    return rft_probability(1, extent_resels, u, df, resels, nodes);
}

double rft_p_set(int c, double min_extent_resels, double u, double df, double resels, int nodes) {
    return rft_probability(c, min_extent_resels, u, df, resels, nodes);
}

}  // namespace gaitcmp::spm
