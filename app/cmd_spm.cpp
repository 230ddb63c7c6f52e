// `gaitcmp spm A.csv B.csv`: SPM{t} of two sets of curves (docs/statistics.md).
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "cli.hpp"
#include "cli_options.hpp"
#include "gaitcmp/spm.hpp"

namespace gaitcmp::cli {

void add_spm(CLI::App& app) {
    struct Opts {
        std::string a, b, format = "text", out;
        bool paired = false, one_tailed = false, equal_variance = false;
        double alpha = 0.05;
    };
    auto o = std::make_shared<Opts>();
    auto* cmd = app.add_subcommand("spm", "SPM{t} of two sets of curves, like spm1d: t test, RFT threshold, clusters");
    reads_file(cmd->add_option("A", o->a, "CSV file: one curve per row, comma-separated, no header"))->required();
    reads_file(cmd->add_option("B", o->b, "CSV file of the other set (the same number of nodes per curve)"))->required();
    cmd->add_flag("--paired", o->paired, "Paired t test (row i of A with row i of B); default: two-sample t test");
    cmd->add_option("--alpha", o->alpha, "Family-wise type I error rate")->check(alpha_rate())->capture_default_str();
    cmd->add_flag("--one-tailed", o->one_tailed, "One-tailed test of A > B (default: two-tailed)");
    cmd->add_flag("--equal-variance", o->equal_variance, "Two-sample test assuming equal variances (df = J - 2)");
    cmd->add_option("--format", o->format, "Output: text or json")->check(CLI::IsMember({"text", "json"}))->capture_default_str();
    writes_file(cmd->add_option("-o,--output", o->out, "Output file (default: stdout)"));
    cmd->callback([o] {
        const Eigen::MatrixXd a = read_curves_csv(o->a), b = read_curves_csv(o->b);
        SpmOptions opt;
        opt.alpha = o->alpha;
        opt.two_tailed = !o->one_tailed;
        opt.equal_variance = o->equal_variance;
        opt.name_a = o->a;
        opt.name_b = o->b;
        const SpmResult r = o->paired ? spm_ttest_paired(a, b, opt) : spm_ttest2(a, b, opt);
        warn(o->a + " and " + o->b, r.warnings);
        emit(o->out, o->format == "json" ? spm_json(r).dump(1) + "\n" : spm_text(r));
    });
}

}  // namespace gaitcmp::cli
