// The paper's time alignment (eqs. 4-5) and the clinical 0-100 % normalisation.
#include <boost/math/interpolators/makima.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "gaitcmp/compare.hpp"
#include "gaitcmp/error.hpp"

namespace gaitcmp {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A query this close to a sample index is that sample: the aligned longer step keeps its own
// values bit for bit, and the tables show the recorded angles.
constexpr double kOnSample = 1e-9;

double duration_s(std::size_t samples, double rate_hz) {
    return samples > 1 && rate_hz > 0 ? static_cast<double>(samples - 1) / rate_hz : 0.0;
}
}  // namespace

std::string_view to_string(TimeMode m) noexcept {
    return m == TimeMode::Scale ? "scale" : "normalize";
}

double scale_factor(double longer_duration_s, double shorter_duration_s) {
    if (!(shorter_duration_s > 0) || !(longer_duration_s > 0)) return kNaN;
    return longer_duration_s / shorter_duration_s;
}

std::vector<double> resample_curve(std::span<const double> values_deg, double rate_hz, std::span<const double> at_s) {
    std::vector<double> out(at_s.size(), kNaN);
    const std::size_t n = values_deg.size();
    if (n == 0 || !(rate_hz > 0)) return out;
    std::vector<double> xs, ys;
    xs.reserve(n);
    ys.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (std::isfinite(values_deg[i])) {
            xs.push_back(static_cast<double>(i));  // in sample units: t_i = i / f
            ys.push_back(values_deg[i]);
        }
    }
    std::optional<boost::math::interpolators::makima<std::vector<double>>> spline;
    if (xs.size() >= 4) spline.emplace(std::move(xs), std::move(ys));
    const double last = static_cast<double>(n - 1);
    for (std::size_t q = 0; q < at_s.size(); ++q) {
        const double p = at_s[q] * rate_hz;
        if (!std::isfinite(p) || p < -kOnSample || p > last + kOnSample) continue;
        const double nearest = std::round(p);
        if (std::abs(p - nearest) <= kOnSample) {
            out[q] = values_deg[static_cast<std::size_t>(nearest)];
            continue;
        }
        const auto i0 = static_cast<std::size_t>(std::floor(p));
        const std::size_t i1 = i0 + 1;
        if (!spline || i1 >= n || !std::isfinite(values_deg[i0]) || !std::isfinite(values_deg[i1])) continue;
        out[q] = (*spline)(p);
    }
    return out;
}

std::vector<double> normalize_cycle(std::span<const double> values_deg, double rate_hz) {
    const double t = duration_s(values_deg.size(), rate_hz);
    std::vector<double> at(101);
    for (std::size_t p = 0; p <= 100; ++p) at[p] = t * static_cast<double>(p) / 100.0;
    return resample_curve(values_deg, rate_hz, at);
}

AlignedCurves align_cycles(std::span<const double> a_deg, double rate_a_hz, std::span<const double> b_deg,
                           double rate_b_hz, TimeMode mode) {
    const double ta = duration_s(a_deg.size(), rate_a_hz);
    const double tb = duration_s(b_deg.size(), rate_b_hz);
    if (!(ta > 0) || !(tb > 0)) throw Error("compare", "a cycle needs at least two samples and a positive rate");
    AlignedCurves out;
    out.reference = ta >= tb ? Role::A : Role::B;
    if (mode == TimeMode::Normalize) {
        out.a_deg = normalize_cycle(a_deg, rate_a_hz);
        out.b_deg = normalize_cycle(b_deg, rate_b_hz);
        out.percent.resize(101);
        for (std::size_t p = 0; p <= 100; ++p) out.percent[p] = static_cast<double>(p);
        out.k = 1.0;
        out.reference_rate_hz = out.reference == Role::A ? rate_a_hz : rate_b_hz;
        return out;
    }
    // Paper eq. 4: t_i = i / f for both steps, so both start at 0. Eq. 5: the shorter step's times are
    // scaled, t' = k t with k = t1 / t2, so its last sample lands on the longer step's last sample; it
    // is then read at the longer step's sample times t_i, i.e. at its own times t_i / k.
    const bool a_longer = out.reference == Role::A;
    const auto longer = a_longer ? a_deg : b_deg;
    const auto shorter = a_longer ? b_deg : a_deg;
    const double rate_l = a_longer ? rate_a_hz : rate_b_hz;
    const double rate_s = a_longer ? rate_b_hz : rate_a_hz;
    out.k = scale_factor(std::max(ta, tb), std::min(ta, tb));
    out.reference_rate_hz = rate_l;
    const std::size_t n = longer.size();
    out.time_s.resize(n);
    out.percent.resize(n);
    std::vector<double> source_t(n);
    for (std::size_t i = 0; i < n; ++i) {
        out.time_s[i] = static_cast<double>(i) / rate_l;
        out.percent[i] = 100.0 * static_cast<double>(i) / static_cast<double>(n - 1);
        source_t[i] = out.time_s[i] / out.k;
    }
    std::vector<double> l(longer.begin(), longer.end());
    std::vector<double> s = resample_curve(shorter, rate_s, source_t);
    out.a_deg = a_longer ? std::move(l) : std::move(s);
    out.b_deg = a_longer ? std::move(s) : std::move(l);
    return out;
}

}  // namespace gaitcmp
