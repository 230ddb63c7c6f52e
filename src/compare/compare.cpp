// The comparison of two recordings: per joint, alignment of the chosen cycles, metrics, the paper's
// table rows; then the ranking and the conclusion.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <set>

#include "gaitcmp/compare.hpp"
#include "gaitcmp/error.hpp"

namespace gaitcmp {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double cycle_duration_s(const CycleRange& c, double rate_hz) {
    return rate_hz > 0 ? (c.end_frame - c.start_frame) / rate_hz : 0.0;
}

// The samples of one joint over one cycle, checked against the trial's frames.
std::span<const double> cycle_samples(const Recording& r, std::size_t joint, const CycleRange& c) {
    const auto& ja = r.angles;
    const long first = static_cast<long>(c.start_frame) - ja.first_frame;
    const long last = static_cast<long>(c.end_frame) - ja.first_frame;
    if (first < 0 || last >= static_cast<long>(ja.frame_count) || last <= first) {
        throw Error(r.file, fmt::format("frames {}-{} are not within the trial's frames {}-{}", c.start_frame, c.end_frame,
                                        ja.first_frame, ja.first_frame + static_cast<long>(ja.frame_count) - 1));
    }
    const auto& v = ja.values_deg.at(joint);
    return std::span<const double>(v).subspan(static_cast<std::size_t>(first), static_cast<std::size_t>(last - first + 1));
}

std::vector<double> mean_curve(const std::vector<std::vector<double>>& curves) {
    if (curves.empty()) return {};
    std::vector<double> m(curves.front().size(), kNaN);
    for (std::size_t t = 0; t < m.size(); ++t) {
        double s = 0;
        std::size_t n = 0;
        for (const auto& c : curves) {
            if (t < c.size() && std::isfinite(c[t])) {
                s += c[t];
                ++n;
            }
        }
        if (n > 0) m[t] = s / static_cast<double>(n);
    }
    return m;
}

double interpolate_linear(const std::vector<double>& x, const std::vector<double>& y, double at) {
    if (x.empty()) return kNaN;
    auto it = std::lower_bound(x.begin(), x.end(), at);
    if (it == x.end()) return kNaN;
    const auto i = static_cast<std::size_t>(it - x.begin());
    if (*it == at || i == 0) return *it == at ? y[i] : kNaN;
    const double w = (at - x[i - 1]) / (x[i] - x[i - 1]);
    return y[i - 1] + w * (y[i] - y[i - 1]);
}

std::string lower_words(std::string_view camel) {
    std::string out;
    for (std::size_t i = 0; i < camel.size(); ++i) {
        const char ch = camel[i];
        if (std::isupper(static_cast<unsigned char>(ch))) {
            if (i > 0) out += ' ';
            out += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        } else {
            out += ch;
        }
    }
    return out;
}

std::string degrees(double v) { return std::isfinite(v) ? fmt::format("{:.1f}°", v) : std::string("n/a"); }
}  // namespace

std::vector<CycleRange> Recording::cycles_of(Side side) const {
    std::vector<CycleRange> out;
    for (const auto& c : cycles)
        if (c.side == side) out.push_back(c);
    return out;
}

std::string joint_display_name(std::string_view name) {
    const auto side = name_side(name);
    if (!side) return std::string(name);
    return std::string(side_word(*side)) + " " + lower_words(strip_side(name));
}

std::string make_conclusion(const std::vector<RankEntry>& ranking, const std::vector<JointComparison>& joints) {
    std::vector<const RankEntry*> ranked;
    for (const auto& r : ranking)
        if (std::isfinite(r.mean_abs_diff_deg)) ranked.push_back(&r);
    if (ranked.empty()) return "No joint could be compared: the chosen cycles have no finite angles.";
    auto metrics_of = [&](const std::string& name) -> const JointMetrics* {
        for (const auto& j : joints)
            if (j.name == name) return &j.metrics;
        return nullptr;
    };
    const RankEntry& most = *ranked.front();
    const JointMetrics* mm = metrics_of(most.joint);
    std::string where;
    if (mm && std::isfinite(mm->max_abs_diff_deg))
        where = fmt::format(", up to {} at {:.0f}% of the cycle", degrees(mm->max_abs_diff_deg), mm->max_abs_diff_at_pct);
    if (ranked.size() == 1)
        return fmt::format("Only the {} was compared: it differs by {} on average{}.", joint_display_name(most.joint),
                           degrees(most.mean_abs_diff_deg), where);
    const RankEntry& least = *ranked.back();
    return fmt::format("The {} differs most (mean {}{}), the {} least ({}).", joint_display_name(most.joint),
                       degrees(most.mean_abs_diff_deg), where, joint_display_name(least.joint),
                       degrees(least.mean_abs_diff_deg));
}

namespace {

// Mean curve of several cycles stretched onto the reference cycle's sample times (the paper's
// scaling, one k per cycle).
std::vector<double> scaled_mean(const std::vector<std::span<const double>>& cycles, double rate_hz, double t_ref_s,
                                std::size_t n_ref, double rate_ref_hz, std::vector<double>& ks) {
    std::vector<std::vector<double>> scaled;
    for (const auto& c : cycles) {
        const double t = static_cast<double>(c.size() - 1) / rate_hz;
        const double k = scale_factor(t_ref_s, t);
        ks.push_back(k);
        std::vector<double> at(n_ref);
        for (std::size_t i = 0; i < n_ref; ++i) at[i] = static_cast<double>(i) / rate_ref_hz / k;
        scaled.push_back(resample_curve(c, rate_hz, at));
    }
    return mean_curve(scaled);
}

JointComparison compare_joint(const Recording& a, const Recording& b, std::size_t ia, std::size_t ib,
                              const std::string& name, Side side, const CompareOptions& options,
                              std::vector<std::string>& warnings) {
    JointComparison jc;
    jc.name = name;
    jc.side = side;
    const auto ca = a.cycles_of(side), cb = b.cycles_of(side);
    const std::string_view side_name = side_word(side);
    if (ca.empty()) throw Error(a.file, fmt::format("no cycle on the {} side to compare", side_name));
    if (cb.empty()) throw Error(b.file, fmt::format("no cycle on the {} side to compare", side_name));
    const double ra = a.angles.rate_hz, rb = b.angles.rate_hz;
    std::vector<std::span<const double>> sa, sb;
    for (const auto& c : ca) sa.push_back(cycle_samples(a, ia, c));
    for (const auto& c : cb) sb.push_back(cycle_samples(b, ib, c));
    for (const auto& s : sa) jc.cycles_a_norm.push_back(normalize_cycle(s, ra));
    for (const auto& s : sb) jc.cycles_b_norm.push_back(normalize_cycle(s, rb));

    const bool single = sa.size() == 1 && sb.size() == 1;
    // The reference step: the longest chosen cycle of either recording.
    double t_ref = 0, rate_ref = ra;
    std::size_t n_ref = 0;
    char ref = 'A';
    for (std::size_t i = 0; i < ca.size(); ++i) {
        const double t = cycle_duration_s(ca[i], ra);
        if (t > t_ref) { t_ref = t; n_ref = sa[i].size(); rate_ref = ra; ref = 'A'; }
    }
    for (std::size_t i = 0; i < cb.size(); ++i) {
        const double t = cycle_duration_s(cb[i], rb);
        if (t > t_ref) { t_ref = t; n_ref = sb[i].size(); rate_ref = rb; ref = 'B'; }
    }

    if (single) {
        jc.aligned = align_cycles(sa[0], ra, sb[0], rb, options.time);
        const double k = options.time == TimeMode::Scale ? jc.aligned.k : 1.0;
        jc.k_a.push_back(jc.aligned.reference == 'A' ? 1.0 : k);
        jc.k_b.push_back(jc.aligned.reference == 'B' ? 1.0 : k);
    } else {
        AlignedCurves& al = jc.aligned;
        al.reference = ref;
        al.reference_rate_hz = rate_ref;
        if (options.time == TimeMode::Normalize) {
            al.a_deg = mean_curve(jc.cycles_a_norm);
            al.b_deg = mean_curve(jc.cycles_b_norm);
            for (int p = 0; p <= 100; ++p) al.percent.push_back(p);
        } else {
            al.a_deg = scaled_mean(sa, ra, t_ref, n_ref, rate_ref, jc.k_a);
            al.b_deg = scaled_mean(sb, rb, t_ref, n_ref, rate_ref, jc.k_b);
            for (std::size_t i = 0; i < n_ref; ++i) {
                al.time_s.push_back(static_cast<double>(i) / rate_ref);
                al.percent.push_back(100.0 * static_cast<double>(i) / static_cast<double>(n_ref - 1));
            }
        }
        al.k = 1.0;
    }
    jc.metrics = curve_metrics(jc.aligned.a_deg, jc.aligned.b_deg, jc.aligned.percent);
    if (!single) {
        std::vector<std::vector<double>> pooled = jc.cycles_a_norm;
        pooled.insert(pooled.end(), jc.cycles_b_norm.begin(), jc.cycles_b_norm.end());
        jc.metrics.cmc = kadaba_cmc(pooled);
        jc.metrics.cmc_within_a = kadaba_cmc(jc.cycles_a_norm);
        jc.metrics.cmc_within_b = kadaba_cmc(jc.cycles_b_norm);
        jc.metrics.mean_sd_a_deg = mean_sd(jc.cycles_a_norm);
        jc.metrics.mean_sd_b_deg = mean_sd(jc.cycles_b_norm);
    }

    // The paper's Tables 1-3: rows at offsets (frames from the step start) of the reference step.
    std::vector<int> offsets = options.table_offsets;
    if (offsets.empty()) {
        const int every = std::max(1, options.table_every_frames);
        for (int j = 0; j < static_cast<int>(n_ref); j += every) offsets.push_back(j);
    }
    std::vector<double> at_a, at_b;
    std::vector<int> kept;
    for (int j : offsets) {
        if (j < 0 || j >= static_cast<int>(n_ref)) {
            warnings.push_back(fmt::format("{}: table offset {} is outside the {}-frame step; row left out", name, j, n_ref));
            continue;
        }
        kept.push_back(j);
    }
    for (int j : kept) {
        const double u = n_ref > 1 ? j / static_cast<double>(n_ref - 1) : 0.0;
        TableRow row;
        row.offset_frames = j;
        row.percent = 100.0 * u;
        if (single) {
            const double na = static_cast<double>(sa[0].size() - 1), nb = static_cast<double>(sb[0].size() - 1);
            row.frame_a = ca[0].start_frame + u * na;
            row.frame_b = cb[0].start_frame + u * nb;
            at_a.push_back(u * na / ra);
            at_b.push_back(u * nb / rb);
        } else if (options.time == TimeMode::Scale) {
            row.angle_a_deg = jc.aligned.a_deg[static_cast<std::size_t>(j)];
            row.angle_b_deg = jc.aligned.b_deg[static_cast<std::size_t>(j)];
        } else {
            row.angle_a_deg = interpolate_linear(jc.aligned.percent, jc.aligned.a_deg, row.percent);
            row.angle_b_deg = interpolate_linear(jc.aligned.percent, jc.aligned.b_deg, row.percent);
        }
        jc.table.push_back(row);
    }
    if (single) {
        const auto va = resample_curve(sa[0], ra, at_a), vb = resample_curve(sb[0], rb, at_b);
        for (std::size_t r = 0; r < jc.table.size(); ++r) {
            jc.table[r].angle_a_deg = va[r];
            jc.table[r].angle_b_deg = vb[r];
        }
    }
    for (auto& row : jc.table) row.abs_diff_deg = std::abs(row.angle_a_deg - row.angle_b_deg);
    return jc;
}

}  // namespace

Comparison compare_recordings(const Recording& a, const Recording& b, const CompareOptions& options) {
    const std::set<std::string> na(a.angles.names.begin(), a.angles.names.end());
    const std::set<std::string> nb(b.angles.names.begin(), b.angles.names.end());
    if (na != nb) {
        auto join = [](const std::set<std::string>& s) {
            std::string out;
            for (const auto& x : s) out += (out.empty() ? "" : " ") + x;
            return out.empty() ? std::string("(none)") : out;
        };
        throw Error(b.file, fmt::format("its angles ({}) do not match those of {} ({}): the marker sets differ", join(nb),
                                        a.file, join(na)));
    }
    if (!a.angles.markerset.empty() && !b.angles.markerset.empty() && a.angles.markerset != b.angles.markerset)
        throw Error(b.file, fmt::format("marker set '{}' differs from '{}' used for {}", b.angles.markerset,
                                        a.angles.markerset, a.file));
    if (na.empty()) throw Error(a.file, "the marker set defines no angle to compare");

    Comparison cmp;
    cmp.options = options;
    for (const auto* r : {&a, &b})
        for (Side s : {Side::Left, Side::Right})
            if (r->cycles_of(s).size() > 1) cmp.several_cycles = true;
    for (std::size_t ia = 0; ia < a.angles.names.size(); ++ia) {
        const std::string& name = a.angles.names[ia];
        const auto ib = static_cast<std::size_t>(
            std::find(b.angles.names.begin(), b.angles.names.end(), name) - b.angles.names.begin());
        std::optional<Side> side = name_side(name);
        if (side && options.only_side && *side != *options.only_side) continue;
        if (!side) side = options.only_side ? *options.only_side
                                            : (!a.cycles_of(Side::Left).empty() ? Side::Left : Side::Right);
        cmp.joints.push_back(compare_joint(a, b, ia, ib, name, *side, options, cmp.warnings));
    }
    for (const auto& j : cmp.joints) cmp.ranking.push_back({j.name, j.metrics.mean_abs_diff_deg});
    std::stable_sort(cmp.ranking.begin(), cmp.ranking.end(), [](const RankEntry& x, const RankEntry& y) {
        const bool fx = std::isfinite(x.mean_abs_diff_deg), fy = std::isfinite(y.mean_abs_diff_deg);
        if (fx != fy) return fx;
        return fx && x.mean_abs_diff_deg > y.mean_abs_diff_deg;
    });
    cmp.conclusion = make_conclusion(cmp.ranking, cmp.joints);
    return cmp;
}

}  // namespace gaitcmp
