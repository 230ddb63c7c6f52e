#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <random>

#include <nlohmann/json.hpp>
#include <utf8.h>

#include "gaitcmp/error.hpp"
#include "gaitcmp/output_folder.hpp"
#include "gaitcmp/text.hpp"

namespace gaitcmp {

std::string csv_text(std::string_view s) {
    std::string cell = sanitize_utf8(s);  // valid UTF-8, no control byte but tab and line break
    // OWASP "CSV injection": a cell starting with = + - @ (or a tab / carriage return) is run as a
    // formula by spreadsheets. A leading apostrophe makes it text.
    if (!cell.empty() && std::string_view("=+-@\t\r").find(cell.front()) != std::string_view::npos) cell.insert(0, "'");
    if (cell.find_first_of(",\"\n\r") != std::string::npos) {
        std::string q = "\"";
        for (char ch : cell) {
            if (ch == '"') q += '"';
            q += ch;
        }
        q += '"';
        return q;
    }
    return cell;
}

std::string csv_number(double v) {
    if (!std::isfinite(v)) return {};
    return fmt::format("{:.9g}", v);
}

std::string html_escape(std::string_view s) {
    std::string out;
    out.reserve(s.size());
    for (char ch : s) {
        switch (ch) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            case '\'': out += "&#39;"; break;
            default: out += ch;
        }
    }
    return out;
}

namespace {
// A code point that would act on a terminal or on how text is shown rather than be shown: the C0
// controls but tab and line feed, DEL, the C1 controls (U+009B is a terminal's CSI), the line and
// paragraph separators, and the bidirectional marks, embeddings, overrides and isolates (U+202E
// shows "\u202Egpj.c3d" as "c3d.jpg"; Unicode UAX #9).
bool is_control(char32_t cp) {
    if (cp < 0x20) return cp != '\t' && cp != '\n';
    if (cp < 0x7F) return false;
    if (cp <= 0x9F) return true;
    return cp == 0x061C || cp == 0x200E || cp == 0x200F || cp == 0x2028 || cp == 0x2029 || (cp >= 0x202A && cp <= 0x202E) ||
           (cp >= 0x2066 && cp <= 0x2069);
}

bool is_ascii(std::string_view s) {
    return std::all_of(s.begin(), s.end(), [](char ch) { return static_cast<unsigned char>(ch) < 0x80; });
}
}  // namespace

bool is_clean_utf8(std::string_view s) {
    if (is_ascii(s)) return std::none_of(s.begin(), s.end(), [](char ch) { return is_control(static_cast<unsigned char>(ch)); });
    // utfcpp rejects overlong forms (C0 80), surrogates (ED A0 80) and code points above U+10FFFF.
    if (!utf8::is_valid(s.begin(), s.end())) return false;
    for (auto it = s.begin(); it != s.end();)
        if (is_control(utf8::unchecked::next(it))) return false;
    return true;
}

std::string sanitize_utf8(std::string_view s) {
    if (is_clean_utf8(s)) return std::string(s);
    std::string repaired;
    repaired.reserve(s.size() + 8);
    utf8::replace_invalid(s.begin(), s.end(), std::back_inserter(repaired), 0xFFFDu);
    std::string out;
    out.reserve(repaired.size());
    for (auto it = repaired.begin(); it != repaired.end();) {
        const auto start = it;
        const char32_t cp = utf8::unchecked::next(it);
        if (is_control(cp))
            out += "\xEF\xBF\xBD";  // U+FFFD
        else
            out.append(start, it);
    }
    return out;
}

std::string one_line(std::string_view s) {
    std::string out;
    for (const char ch : sanitize_utf8(s)) {
        if (ch == '\n')
            out += "\xEF\xBF\xBD";
        else
            out += ch;
    }
    return out;
}

std::size_t display_width(std::string_view s) {
    // fmt pads a string to N columns by its own width count (code points, wide characters twice):
    // the padding it adds tells that count without repeating its table of wide characters.
    const std::size_t n = 2 * s.size() + 1;
    return n - (fmt::format("{:<{}}", s, n).size() - s.size());
}

std::string first_few(const std::vector<std::string>& items, std::size_t shown) {
    std::string out;
    for (std::size_t i = 0; i < items.size() && i < shown; ++i) out += (i ? ", " : "") + items[i];
    if (items.size() > shown) out += fmt::format(" and {} more", items.size() - shown);
    return out;
}

bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
    std::error_code ec;
    const bool same = std::filesystem::equivalent(a, b, ec);
    return ec ? a == b : same;
}

std::string json_string(std::string_view s) { return nlohmann::json(sanitize_utf8(s)).dump(); }

namespace {

// The system's reason for the last failure; errno is cleared before each write, so a failure that
// set none (a short write without an error) is not given a stale reason.
std::string os_reason() { return errno ? std::strerror(errno) : std::string("write failed"); }

// Runs `write` on the open stream and closes it; false on any failure.
bool write_and_close(std::FILE* f, const std::function<bool(std::FILE*)>& write) {
    bool ok = false;
    try {
        ok = write(f);
    } catch (...) {  // the writer's own failure (out of memory): the file is closed all the same
        std::fclose(f);
        throw;
    }
    ok = std::fclose(f) == 0 && ok;
    return ok;
}

}  // namespace

std::string read_small_file(const std::filesystem::path& path, std::uintmax_t max_bytes, std::string_view what) {
    namespace fs = std::filesystem;
    const std::string name = path.string();
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (fs::is_directory(st)) throw Error(name, fmt::format("is a folder, not a {}", what));
    if (!ec && fs::exists(st) && !fs::is_regular_file(st))
        throw Error(name, fmt::format("not a regular file (a FIFO or device): a {} is read from disk", what));
    if (const auto size = fs::file_size(path, ec); !ec && size > max_bytes)
        throw Error(name, fmt::format("{:.1f} MB is no {} (at most {} MB): not read", static_cast<double>(size) / 1e6, what,
                                      max_bytes >> 20));
    std::FILE* f = std::fopen(name.c_str(), "rb");
    if (!f) throw Error(name, fmt::format("cannot open {}: {}", what, std::strerror(errno)));
    std::string text;
    char buf[65536];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0 && text.size() <= max_bytes) text.append(buf, n);
    const bool failed = std::ferror(f) != 0;
    std::fclose(f);
    if (failed) throw Error(name, fmt::format("cannot read {}: {}", what, std::strerror(errno)));
    if (text.size() > max_bytes) throw Error(name, fmt::format("no {}: it grew past {} MB while read", what, max_bytes >> 20));
    return text;
}

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
    write_file_atomic(path, [&](std::FILE* f) { return std::fwrite(content.data(), 1, content.size(), f) == content.size(); });
}

OutputTarget resolve_output(const std::filesystem::path& path) {
    namespace fs = std::filesystem;
    // Follow the links one at a time: /dev/stdout -> /proc/self/fd/1 -> the file a shell redirected
    // to must stop at the descriptor, or the output would replace that file. 40 hops, as the
    // kernel's limit on nested links.
    fs::path p = path;
    for (int hop = 0; hop < 40; ++hop) {
        const std::string s = p.lexically_normal().string();
        if (s.starts_with("/proc/") || s.starts_with("/dev/fd/") || s == "/dev/stdout" || s == "/dev/stderr") return {true, path};
        std::error_code ec;
        if (!fs::is_symlink(fs::symlink_status(p, ec))) break;
        const fs::path next = fs::read_symlink(p, ec);
        if (ec) break;
        p = next.is_absolute() ? next : p.parent_path() / next;
    }
    std::error_code ec;
    const fs::file_status st = fs::status(p, ec);
    if (fs::is_directory(st)) throw Error(path.string(), "is a directory, not a file to write");
    if (fs::exists(st) && !fs::is_regular_file(st)) return {true, path};
    return {false, p};
}

void write_file_atomic(const std::filesystem::path& path, const std::function<bool(std::FILE*)>& write) {
    if (path.empty()) throw Error("", "cannot write file: the path is empty");
    namespace fs = std::filesystem;
    const OutputTarget target = resolve_output(path);
    if (target.in_place) {
        // A FIFO, a device or an open descriptor: renaming a temporary file over it would replace
        // the node (or the file behind the descriptor), and its reader would get nothing.
        std::FILE* f = std::fopen(path.string().c_str(), "ab");
        if (!f) throw Error(path.string(), "cannot open for writing: " + os_reason());
        errno = 0;
        if (!write_and_close(f, write)) throw Error(path.string(), "cannot write: " + os_reason());
        return;
    }
    std::random_device rd;
    const auto tmp = target.file.parent_path() / fmt::format(".{}.tmp{:08x}", target.file.filename().string(), rd());
    register_temporary(tmp);  // removed if a signal ends the process (output_folder.hpp)
    std::FILE* f = std::fopen(tmp.string().c_str(), "wb");
    if (!f) {
        const std::string reason = os_reason();
        release_temporary(tmp);
        throw Error(path.string(), "cannot create file for writing: " + reason);
    }
    errno = 0;
    bool ok = false;
    try {
        ok = write_and_close(f, write);
    } catch (...) {
        std::error_code ignored;
        fs::remove(tmp, ignored);
        release_temporary(tmp);
        throw;
    }
    const std::string reason = ok ? std::string() : os_reason();
    std::error_code ec;
    {
        const auto lock = temporaries_lock();
        if (ok) fs::rename(tmp, target.file, ec);
        if (!ok || ec) {
            std::error_code ignored;
            fs::remove(tmp, ignored);
        }
        release_temporary(tmp);
    }
    if (!ok || ec) throw Error(path.string(), "cannot write file: " + (ok ? ec.message() : reason));
}

}  // namespace gaitcmp
