// SPM{t} input and output: curves from CSV (one per row, no header), the result as JSON and text.
#include <fmt/format.h>

#include <charconv>
#include <clocale>
#include <cstdlib>
#include <locale.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>
#include <vector>

#include "gaitcmp/error.hpp"
#include "gaitcmp/spm.hpp"

namespace gaitcmp {

namespace {
std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
    return s;
}

std::string shown(std::string_view cell) {
    std::string s(cell.substr(0, 24));
    for (char& ch : s)
        if (static_cast<unsigned char>(ch) < 0x20 || static_cast<unsigned char>(ch) >= 0x7f) ch = '?';
    return cell.size() > 24 ? s + "..." : s;
}

std::vector<double> parse_row(std::string_view line, const std::string& path, std::size_t row) {
    std::vector<double> values;
    std::size_t column = 0;
    while (true) {
        const std::size_t comma = line.find(',');
        const std::string_view cell = trim(line.substr(0, comma));
        ++column;
        double v = 0;
        const std::string_view digits = cell.starts_with('+') ? cell.substr(1) : cell;  // from_chars refuses '+'
        auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
        const std::string where = fmt::format("row {}, column {}", row, column);
        if (cell.empty()) throw Error(path, where + " is empty");
        if (ec == std::errc::result_out_of_range && end == digits.data() + digits.size()) {
            // A number too small for a double (1e-400) is read as strtod reads it (0 or subnormal);
            // one too large is refused below as infinite.
            static const locale_t c_locale = newlocale(LC_NUMERIC_MASK, "C", static_cast<locale_t>(nullptr));
            v = c_locale ? strtod_l(std::string(digits).c_str(), nullptr, c_locale) : 0.0;  // the "C" locale's '.', whatever the process's
            ec = std::errc();
        }
        if (ec != std::errc() || end != digits.data() + digits.size())
            throw Error(path, fmt::format("{}: '{}' is not a number", where, shown(cell)));
        if (!std::isfinite(v)) throw Error(path, where + " is " + (std::isnan(v) ? "NaN" : "infinite") + " (curves must be finite)");
        values.push_back(v);
        if (comma == std::string_view::npos) break;
        line.remove_prefix(comma + 1);
    }
    return values;
}
}  // namespace

Eigen::MatrixXd read_curves_csv(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw Error(path, "is a folder, not a CSV file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path, "cannot open the file");
    // The values in one array, row after row: a vector per row cost 60 bytes a row beyond its values
    // (1.3 GB for a 40 MB file of one value per row).
    std::vector<double> values;
    std::size_t nodes = 0, curves = 0, row = 0;
    std::string line;
    while (std::getline(in, line)) {
        ++row;
        // A UTF-8 byte-order mark, as spreadsheets write one, is no part of the first number.
        if (row == 1 && line.starts_with("\xEF\xBB\xBF")) line.erase(0, 3);
        if (trim(line).empty()) continue;  // blank lines (a trailing newline) are not curves
        const std::vector<double> v = parse_row(line, path, row);
        if (curves == 0) nodes = v.size();
        if (v.size() != nodes)
            throw Error(path, fmt::format("curves of different lengths: row {} has {} values, the first curve {}", row, v.size(), nodes));
        values.insert(values.end(), v.begin(), v.end());
        ++curves;
    }
    if (in.bad()) throw Error(path, "read error");
    if (curves == 0) throw Error(path, "no curves (one curve per row, comma-separated, no header)");
    return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        values.data(), static_cast<Eigen::Index>(curves), static_cast<Eigen::Index>(nodes));
}

nlohmann::json spm_json(const SpmResult& r, bool cycle_percent) {
    nlohmann::json j;
    j["test"] = r.test == SpmTest::Paired ? "paired" : "t2";
    j["nodes"] = r.nodes;
    j["n"] = {{"A", r.n_a}, {"B", r.n_b}};
    j["t"] = std::vector<double>(r.t.data(), r.t.data() + r.t.size());
    j["df"] = r.df;
    j["fwhm"] = r.fwhm;
    j["resels"] = r.resels;
    j["t_critical"] = r.t_critical;
    j["alpha"] = r.alpha;
    j["two_tailed"] = r.two_tailed;
    j["clusters"] = nlohmann::json::array();
    const double pct_per_node = 100.0 / static_cast<double>(r.nodes - 1);
    for (const SpmCluster& c : r.clusters) {
        nlohmann::json cj = {{"start", c.start}, {"end", c.end}, {"p", c.p}, {"sign", c.sign}, {"extent_resels", c.extent_resels}};
        if (cycle_percent) {
            cj["start_pct"] = c.start * pct_per_node;
            cj["end_pct"] = c.end * pct_per_node;
        }
        j["clusters"].push_back(cj);
    }
    j["p_set"] = r.p_set;
    j["constant_nodes"] = r.constant_nodes;
    j["warnings"] = r.warnings;
    return j;
}

std::string spm_text(const SpmResult& r) {
    std::string s = fmt::format("test        {}\n", r.test == SpmTest::Paired ? "paired t test" : "two-sample t test");
    s += fmt::format("curves      A {}, B {}; {} nodes\n", r.n_a, r.n_b, r.nodes);
    s += fmt::format("df          {:.4g}\nfwhm        {:.4f} nodes\nresels      {:.4f}\n", r.df, r.fwhm, r.resels);
    s += fmt::format("t critical  {:.4f} (alpha {}, {})\n", r.t_critical, r.alpha, r.two_tailed ? "two-tailed" : "one-tailed, A > B");
    s += fmt::format("max |t|     {:.4f}\n", r.t.cwiseAbs().maxCoeff());
    if (r.clusters.empty()) {
        s += "clusters    none: no node exceeds the threshold\n";
        return s;
    }
    s += fmt::format("clusters    {} (set-level p {:.4g})\n", r.clusters.size(), r.p_set);
    s += fmt::format("  {:>8} {:>8} {:>8} {:>4}\n", "start", "end", "p", "sign");
    for (const SpmCluster& c : r.clusters)
        s += fmt::format("  {:>8.3f} {:>8.3f} {:>8.4f} {:>4}  {}\n", c.start, c.end, c.p, c.sign > 0 ? "+" : "-",
                         c.sign > 0 ? "A > B" : "A < B");
    return s;
}

}  // namespace gaitcmp
