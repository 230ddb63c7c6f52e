#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <iterator>
#include <random>

#include <nlohmann/json.hpp>
#include <utf8.h>

#include "gaitcmp/error.hpp"
#include "gaitcmp/text.hpp"

namespace gaitcmp {

std::string csv_text(std::string_view s) {
    std::string cell(s);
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
bool is_control(unsigned char c) { return c < 0x20 && c != '\t' && c != '\n'; }
}  // namespace

bool is_clean_utf8(std::string_view s) {
    for (char ch : s)
        if (is_control(static_cast<unsigned char>(ch))) return false;
    // utfcpp rejects overlong forms (C0 80), surrogates (ED A0 80) and code points above U+10FFFF.
    return utf8::is_valid(s.begin(), s.end());
}

std::string sanitize_utf8(std::string_view s) {
    if (is_clean_utf8(s)) return std::string(s);
    std::string repaired;
    repaired.reserve(s.size() + 8);
    utf8::replace_invalid(s.begin(), s.end(), std::back_inserter(repaired), 0xFFFDu);
    std::string out;
    out.reserve(repaired.size());
    for (char ch : repaired) {
        if (is_control(static_cast<unsigned char>(ch)))
            out += "\xEF\xBF\xBD";  // U+FFFD
        else
            out += ch;
    }
    return out;
}

std::string json_string(std::string_view s) { return nlohmann::json(sanitize_utf8(s)).dump(); }

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
    std::random_device rd;
    const auto tmp = path.parent_path() / fmt::format(".{}.tmp{:08x}", path.filename().string(), rd());
    std::FILE* f = std::fopen(tmp.string().c_str(), "wb");
    if (!f) throw Error(path.string(), "cannot create file for writing");
    bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size();
    ok = std::fclose(f) == 0 && ok;
    std::error_code ec;
    if (ok) std::filesystem::rename(tmp, path, ec);
    if (!ok || ec) {
        std::filesystem::remove(tmp, ec);
        throw Error(path.string(), "cannot write file");
    }
}

}  // namespace gaitcmp
