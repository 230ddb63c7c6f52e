// SPM{t}: the two-sample and paired t tests of spm1d 0.4 on 1-D curves, the smoothness of the
// residuals, the RFT critical threshold and the supra-threshold clusters (docs/statistics.md).
//
// The procedure and its conventions are spm1d's (Pataky TC 2012, One-dimensional statistical
// parametric mapping in Python, Computer Methods in Biomechanics and Biomedical Engineering
// 15(3):295-301; spm1d 0.4: stats/t.py, stats/_reml.py, stats/_spm.py, stats/_clusters.py,
// rft1d/geom.py). This is our own implementation of those published formulas.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "gaitcmp/error.hpp"
#include "gaitcmp/text.hpp"
#include "gaitcmp/spm.hpp"

namespace gaitcmp {

namespace {
constexpr double kEps = std::numeric_limits<double>::epsilon();

void check_set(const Eigen::MatrixXd& y, const std::string& name) {
    if (y.rows() < 2) throw Error(name, std::to_string(y.rows()) + " curve(s); SPM needs at least 2");
    if (y.cols() < 2) throw Error(name, std::to_string(y.cols()) + " node(s) per curve; SPM needs at least 2");
    for (Eigen::Index i = 0; i < y.rows(); ++i)
        for (Eigen::Index j = 0; j < y.cols(); ++j)
            if (!std::isfinite(y(i, j)))
                throw Error(name, "curve " + std::to_string(i + 1) + ", node " + std::to_string(j) + " is " +
                                      (std::isnan(y(i, j)) ? "NaN" : "infinite") + " (curves must be finite)");
    // The variance sums squares of differences: beyond 1e150 they overflow a double (1.8e308), and
    // the statistics would be NaN.
    constexpr double kLargest = 1e150;
    if (const double m = y.cwiseAbs().maxCoeff(); m > kLargest)
        throw Error(name, fmt::format("a value is {:g}: curves beyond {:g} in magnitude overflow their variance (rescale them)", m, kLargest));
}

void check_pair(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const SpmOptions& o) {
    if (!(o.alpha > 0 && o.alpha < 0.5)) throw Error("spm", "alpha must be in (0, 0.5), got " + std::to_string(o.alpha));
    check_set(a, o.name_a);
    check_set(b, o.name_b);
    if (a.cols() != b.cols())
        throw Error(o.name_b, "curves have " + std::to_string(b.cols()) + " nodes but those of " + o.name_a + " have " +
                                  std::to_string(a.cols()));
}

// ReML estimate of the two group variances and the effective degrees of freedom of spm1d's ttest2
// with equal_var=False (stats/_reml.py estimate_df_T, translated by spm1d from SPM8's spm_reml.m:
// Friston KJ et al. 2002, Classical and Bayesian inference in neuroimaging: theory, NeuroImage
// 16:465-483). The covariance model is C = h_A Q_A + h_B Q_B, Q_g the identity on group g's rows; the
// data are scaled at each node by q = sqrt(trRV / ResSS) and pooled over the s nodes (YY = Y q q' Y'/s).
// With the group-indicator design every matrix of spm_reml is block diagonal, so each Fisher-scoring
// quantity reduces to a scalar per group (P = (1/h_g + e) M_g on group g, M_g the centring matrix):
//   dF/dh_g   = -1/2 [a_g (J_g - 1) - a_g^2 S_g] - e h_g,   E[d2F/dh_g^2] = -1/2 a_g^2 (J_g - 1) - e,
//   a_g = 1/h_g + e,  S_g = tr(M_g YY_gg) (scaled residual sum of squares),  e = exp(-32) (the priors),
// and the step is the same as spm_reml's: h += -(dF/dh)/(d2F/dh2) / log(k + 3), stopping once
// dF = (dF/dh)'dh < 0.1 (at most 128 steps). spm1d stops there, before full convergence, so its df is
// reproduced only by taking the same steps. The Satterthwaite df of the residual-forming matrix R and
// V = C (traceRV): trRV^2 / trRVRV = [(J_A-1) h_A + (J_B-1) h_B]^2 / [(J_A-1) h_A^2 + (J_B-1) h_B^2].
double reml_df_two_groups(const Eigen::MatrixXd& res_a, const Eigen::MatrixXd& res_b) {
    const double ja = static_cast<double>(res_a.rows()), jb = static_cast<double>(res_b.rows());
    const double tr_rv = ja + jb - 2.0, nodes = static_cast<double>(res_a.cols());
    const Eigen::RowVectorXd ss_a = res_a.array().square().colwise().sum(), ss_b = res_b.array().square().colwise().sum();
    double s[2] = {0, 0};
    for (Eigen::Index n = 0; n < res_a.cols(); ++n) {
        const double total = ss_a(n) + ss_b(n);
        if (!(total > 0)) continue;  // a node without variance carries no information on the ratio
        s[0] += tr_rv / total * ss_a(n) / nodes;
        s[1] += tr_rv / total * ss_b(n) / nodes;
    }
    const double j[2] = {ja, jb}, e = std::exp(-32.0);
    double h[2] = {1.0, 1.0};
    for (int k = 0; k < 128; ++k) {
        double df_change = 0;
        for (int g = 0; g < 2; ++g) {
            const double a = 1.0 / h[g] + e;
            const double grad = -0.5 * (a * (j[g] - 1.0) - a * a * s[g]) - e * h[g];
            const double curv = -0.5 * a * a * (j[g] - 1.0) - e;
            const double dh = -grad / curv / std::log(k + 3.0);
            h[g] += dh;
            df_change += grad * dh;
        }
        if (df_change < 0.1) break;
    }
    const double num = (ja - 1.0) * h[0] + (jb - 1.0) * h[1];
    return num * num / ((ja - 1.0) * h[0] * h[0] + (jb - 1.0) * h[1] * h[1]);
}

struct Run {
    Eigen::Index first = 0, last = 0;
};

std::vector<Run> runs_at_or_above(const Eigen::VectorXd& z, double u) {
    std::vector<Run> runs;
    for (Eigen::Index i = 0; i < z.size(); ++i) {
        if (!(z(i) >= u)) continue;
        if (runs.empty() || runs.back().last != i - 1) runs.push_back({i, i});
        else runs.back().last = i;
    }
    return runs;
}

struct ClusterGeometry {
    SpmCluster cluster;
    double centroid = 0;  // spm1d orders clusters by this (sum x z / sum z)
};

// spm1d _SPM._cluster_geom and _Cluster._assemble (interp=True, circular=False): the cluster's nodes
// with t >= u (after the sign flip), extended at each end that is not a field end by the position
// where the straight line between two nodes crosses u. A cluster touching a field end stops at that
// node. Extent = end - start (1 if 0); height = the minimum of the cluster's values, u included.
std::vector<ClusterGeometry> cluster_geometry(const Eigen::VectorXd& t, double u, int sign) {
    const Eigen::VectorXd z = sign * t;
    const Eigen::Index last_node = z.size() - 1;
    std::vector<ClusterGeometry> out;
    for (const Run& run : runs_at_or_above(z, u)) {
        std::vector<double> xs, zs;
        if (run.first > 0) {
            xs.push_back(static_cast<double>(run.first) - (z(run.first) - u) / (z(run.first) - z(run.first - 1)));
            zs.push_back(u);
        }
        for (Eigen::Index i = run.first; i <= run.last; ++i) {
            xs.push_back(static_cast<double>(i));
            zs.push_back(z(i));
        }
        if (run.last < last_node) {
            xs.push_back(static_cast<double>(run.last) + (z(run.last) - u) / (z(run.last) - z(run.last + 1)));
            zs.push_back(u);
        }
        ClusterGeometry g;
        g.cluster.start = xs.front();
        g.cluster.end = xs.back();
        g.cluster.sign = sign;
        g.cluster.height = *std::min_element(zs.begin(), zs.end());
        double sxz = 0, sz = 0;
        for (std::size_t i = 0; i < xs.size(); ++i) {
            sxz += xs[i] * zs[i];
            sz += zs[i];
        }
        g.centroid = sxz / sz;
        out.push_back(g);
    }
    return out;
}

// spm1d _SPM.inference: threshold at alpha (alpha/2 per tail when two-tailed, withBonf=True), the
// clusters of both signs ordered left to right, their p values (doubled when two-tailed, at most 1),
// and the set-level p value.
void inference(SpmResult& r) {
    const double a = r.two_tailed ? 0.5 * r.alpha : r.alpha;
    r.t_critical = spm::rft_isf(a, r.df, r.resels, r.nodes);
    std::vector<ClusterGeometry> found = cluster_geometry(r.t, r.t_critical, +1);
    if (r.two_tailed) {
        std::vector<ClusterGeometry> negative = cluster_geometry(r.t, r.t_critical, -1);
        found.insert(found.end(), negative.begin(), negative.end());
        std::stable_sort(found.begin(), found.end(), [](const auto& x, const auto& y) { return x.centroid < y.centroid; });
    }
    r.clusters.clear();
    double min_extent = std::numeric_limits<double>::infinity();
    for (ClusterGeometry& g : found) {
        SpmCluster& c = g.cluster;
        double extent = c.end - c.start;
        if (extent == 0) extent = 1;  // spm1d: "minimum extent must be one"
        c.extent_resels = extent / r.fwhm;
        c.p = spm::rft_p_cluster(c.extent_resels, c.height, r.df, r.resels, r.nodes);
        if (r.two_tailed) c.p = std::min(1.0, 2.0 * c.p);
        min_extent = std::min(min_extent, c.extent_resels);
        r.clusters.push_back(c);
    }
    r.p_set = 1.0;
    if (!r.clusters.empty()) {
        r.p_set = spm::rft_p_set(static_cast<int>(r.clusters.size()), min_extent, r.t_critical, r.df, r.resels, r.nodes);
        if (r.two_tailed) r.p_set = std::min(1.0, 2.0 * r.p_set);
    }
}

// Residuals no larger than the rounding of the data they come from (1000 machine epsilons of the
// largest value: B = A + 1 computed in floating point leaves differences of about one epsilon) are
// no variation: t would be a ratio of rounding errors.
// A node where no residual exceeds that rounding has no variation: its gradient over a zero variance
// would make the field look infinitely rough there (FWHM towards 0, the threshold up to
// Bonferroni's), so it is left out of the smoothness estimate, with a warning.
void smoothness(SpmResult& r, const Eigen::MatrixXd& residuals, double data_scale, const std::string& name) {
    const double rounding = 1e3 * std::numeric_limits<double>::epsilon() * data_scale;
    if (!(residuals.array().abs().maxCoeff() > rounding)) throw Error(name, "the curves do not vary: SPM{t} is undefined");
    for (Eigen::Index n = 0; n < residuals.cols(); ++n)
        if (!(residuals.col(n).cwiseAbs().maxCoeff() > rounding)) r.constant_nodes.push_back(static_cast<int>(n));
    if (!r.constant_nodes.empty()) {
        std::vector<std::string> nodes;
        for (int n : r.constant_nodes) nodes.push_back(std::to_string(n));
        const bool one = nodes.size() == 1;
        r.warnings.push_back(fmt::format("{} of the {} nodes ({} {}) {} no variation, every curve equal to its group's mean "
                                         "there: the smoothness is estimated from the other nodes (spm1d would count {} as "
                                         "infinitely rough, and its threshold would rise towards Bonferroni's)",
                                         nodes.size(), r.nodes, one ? "node" : "nodes", first_few(nodes, 10), one ? "has" : "have",
                                         one ? "it" : "them"));
    }
    r.fwhm = spm::estimate_fwhm(residuals, r.constant_nodes);
    r.resels = static_cast<double>(r.nodes - 1) / r.fwhm;  // rft1d.geom.resel_counts, node-based
}
}  // namespace

namespace spm {
// rft1d.geom.estimate_fwhm (Kiebel SJ et al. 1999, Robust smoothness estimation in statistical
// parametric maps using standardized residuals from the general linear model, NeuroImage 10:756-766;
// spm1d's "Method 2"): the gradient along the nodes (central differences inside, one-sided at the
// ends, numpy.gradient), v = sum_j (dR_j)^2 / (sum_j R_j^2 + eps) per node, resels per node
// sqrt(v / (4 ln 2)), FWHM = 1 / mean(resels per node).
double estimate_fwhm(const Eigen::MatrixXd& residuals, std::span<const int> left_out) {
    const Eigen::Index q = residuals.cols();
    double sum_resels_per_node = 0;
    Eigen::Index used = 0;
    for (Eigen::Index n = 0; n < q; ++n) {
        if (std::find(left_out.begin(), left_out.end(), static_cast<int>(n)) != left_out.end()) continue;
        ++used;
        Eigen::VectorXd grad;
        if (n == 0) grad = residuals.col(1) - residuals.col(0);
        else if (n == q - 1) grad = residuals.col(q - 1) - residuals.col(q - 2);
        else grad = 0.5 * (residuals.col(n + 1) - residuals.col(n - 1));
        const double v = grad.squaredNorm() / (residuals.col(n).squaredNorm() + kEps);
        sum_resels_per_node += std::sqrt(v / (4.0 * std::numbers::ln2));
    }
    return used > 0 ? static_cast<double>(used) / sum_resels_per_node : std::numeric_limits<double>::quiet_NaN();
}
}  // namespace spm

// spm1d.stats.ttest2 -> glm: design X = [1_A 0; 0 1_B], contrast (1, -1), parameters the group means,
// residuals each curve minus its group mean, sigma^2 = RSS / (J - 2) at each node and
// t = (mean_A - mean_B) / (sqrt(sigma^2 (1/J_A + 1/J_B)) + eps). Note that with equal_var=False spm1d
// keeps this pooled-variance t and corrects only the degrees of freedom (ReML, above).
SpmResult spm_ttest2(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const SpmOptions& options) {
    check_pair(a, b, options);
    SpmResult r;
    r.test = SpmTest::TwoSample;
    r.n_a = static_cast<int>(a.rows());
    r.n_b = static_cast<int>(b.rows());
    r.nodes = static_cast<int>(a.cols());
    r.alpha = options.alpha;
    r.two_tailed = options.two_tailed;
    r.mean_a = a.colwise().mean().transpose();
    r.mean_b = b.colwise().mean().transpose();
    const Eigen::MatrixXd res_a = a.rowwise() - r.mean_a.transpose(), res_b = b.rowwise() - r.mean_b.transpose();
    const double ja = r.n_a, jb = r.n_b;
    const Eigen::ArrayXd sigma2 =
        (res_a.array().square().colwise().sum() + res_b.array().square().colwise().sum()).transpose() / (ja + jb - 2.0);
    r.t = ((r.mean_a - r.mean_b).array() / ((sigma2 * (1.0 / ja + 1.0 / jb)).sqrt() + kEps)).matrix();
    r.df = options.equal_variance ? ja + jb - 2.0 : reml_df_two_groups(res_a, res_b);
    Eigen::MatrixXd residuals(a.rows() + b.rows(), a.cols());
    residuals << res_a, res_b;
    smoothness(r, residuals, std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff()), options.name_a + " and " + options.name_b);
    inference(r);
    return r;
}

// spm1d.stats.ttest_paired -> ttest(A - B): one-sample t of the differences D,
// t = mean(D) / (sqrt(var(D) / J) + eps), df = J - 1, residuals D - mean(D).
SpmResult spm_ttest_paired(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const SpmOptions& options) {
    check_pair(a, b, options);
    if (a.rows() != b.rows())
        throw Error(options.name_b, "a paired test needs as many curves as " + options.name_a + " (" + std::to_string(a.rows()) +
                                        "), found " + std::to_string(b.rows()));
    SpmResult r;
    r.test = SpmTest::Paired;
    r.n_a = r.n_b = static_cast<int>(a.rows());
    r.nodes = static_cast<int>(a.cols());
    r.alpha = options.alpha;
    r.two_tailed = options.two_tailed;
    r.mean_a = a.colwise().mean().transpose();
    r.mean_b = b.colwise().mean().transpose();
    const Eigen::MatrixXd d = a - b;
    const Eigen::VectorXd mean_d = d.colwise().mean().transpose();
    const Eigen::MatrixXd residuals = d.rowwise() - mean_d.transpose();
    const double j = r.n_a;
    const Eigen::ArrayXd sigma2 = residuals.array().square().colwise().sum().transpose() / (j - 1.0);
    r.t = (mean_d.array() / ((sigma2 / j).sqrt() + kEps)).matrix();
    r.df = j - 1.0;
    smoothness(r, residuals, std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff()), options.name_a + " minus " + options.name_b);
    inference(r);
    return r;
}

}  // namespace gaitcmp
