#include "test_support.hpp"

#include <fmt/format.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <sys/wait.h>

namespace gaitcmp::testing {

std::optional<std::filesystem::path> shared_data() {
    std::filesystem::path p;
    if (const char* env = std::getenv("GAITCMP_SHARED_DATA"); env && *env) p = env;
    else p = GAITCMP_SHARED_DATA_DEFAULT;
    std::error_code ec;
    if (!std::filesystem::is_directory(p / "c3d", ec)) return std::nullopt;
    return p;
}

std::optional<std::filesystem::path> shared_c3d(const std::string& relative) {
    auto root = shared_data();
    if (!root) return std::nullopt;
    auto p = *root / "c3d" / relative;
    std::error_code ec;
    if (!std::filesystem::exists(p, ec)) return std::nullopt;
    return p;
}

std::string cli_binary() {
    if (const char* env = std::getenv("GAITCMP_BIN"); env && *env) return env;
    return GAITCMP_DEFAULT_BIN;
}

std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) {
        if (c == '\'') q += "'\\''";
        else q += c;
    }
    return q + "'";
}

std::string read_text(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string cli_env() {
    return "LSAN_OPTIONS=" + shell_quote("suppressions=" + std::string(GAITCMP_SOURCE_DIR) + "/tests/compare/lsan.supp:print_suppressions=0") + " ";
}

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        std::vector<std::string> cells;
        std::size_t start = 0;
        while (true) {
            const auto comma = line.find(',', start);
            cells.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
            if (comma == std::string::npos) break;
            start = comma + 1;
        }
        rows.push_back(std::move(cells));
    }
    return rows;
}

std::map<std::string, std::vector<double>> csv_columns(const std::string& text) {
    const auto rows = csv_rows(text);
    std::map<std::string, std::vector<double>> cols;
    if (rows.empty()) return cols;
    const auto& names = rows.front();
    for (std::size_t r = 1; r < rows.size(); ++r)
        for (std::size_t i = 0; i < names.size() && i < rows[r].size(); ++i)
            cols[names[i]].push_back(rows[r][i].empty() ? std::nan("") : std::stod(rows[r][i]));
    return cols;
}

TempDir::TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() / fmt::format("gaitcmp-test-{:08x}{:08x}", rd(), rd());
    std::filesystem::create_directories(path_);
}
TempDir::~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
}

RunResult run(const std::string& command_line) {
    TempDir tmp;
    const auto out = tmp / "out", err = tmp / "err";
    const std::string full = fmt::format("{} >{} 2>{}", command_line, shell_quote(out.string()), shell_quote(err.string()));
    const int raw = std::system(full.c_str());
    RunResult r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + (WIFSIGNALED(raw) ? WTERMSIG(raw) : 0);
    r.out = read_text(out);
    r.err = read_text(err);
    return r;
}

std::string first_containing(const std::vector<std::string>& lines, std::string_view text) {
    for (const auto& l : lines)
        if (l.find(text) != std::string::npos) return l;
    return {};
}

void hide(Trial& t, std::size_t marker, int first, int last) {
    for (int f = std::max(first, t.first_frame); f <= std::min(last, t.last_frame()); ++f)
        t.set_invalid(marker, static_cast<std::size_t>(f - t.first_frame));
}

void to_treadmill(Trial& t, double belt_mm_s, double heading_deg) {
    const double c = std::cos(heading_deg * std::numbers::pi / 180.0), sn = std::sin(heading_deg * std::numbers::pi / 180.0);
    const std::size_t n = t.frame_count;
    for (std::size_t m = 0; m < t.point_labels.size(); ++m)
        for (std::size_t f = 0; f < n; ++f) {
            float* p = t.xyz.data() + (m * n + f) * 3;
            const double x = p[0] - belt_mm_s * static_cast<double>(f) / t.point_rate_hz, y = p[1];
            p[0] = static_cast<float>(c * x - sn * y);
            p[1] = static_cast<float>(sn * x + c * y);
        }
}

FifoReader::FifoReader(const std::filesystem::path& path) {
    if (::mkfifo(path.c_str(), 0600) != 0) throw std::runtime_error("mkfifo " + path.string() + ": " + std::strerror(errno));
    fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK);
    if (fd_ < 0) throw std::runtime_error("open " + path.string() + ": " + std::strerror(errno));
    thread_ = std::thread([this] {
        char buf[65536];
        int idle_after_done = 0;
        for (;;) {
            const ssize_t n = ::read(fd_, buf, sizeof buf);
            if (n > 0) {
                data_.append(buf, static_cast<std::size_t>(n));
                continue;
            }
            // 0: no writer has it open (yet, or any more); -1 EAGAIN: a writer, no data yet. After
            // finish(), stop at the first 0, or after 5 s of a writer that never closes.
            if (done_ && (n == 0 || ++idle_after_done > 5000)) break;
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
    });
}

FifoReader::~FifoReader() {
    if (thread_.joinable()) finish();
    if (fd_ >= 0) ::close(fd_);
}

std::string FifoReader::finish() {
    done_ = true;
    if (thread_.joinable()) thread_.join();
    return data_;
}

}  // namespace gaitcmp::testing
