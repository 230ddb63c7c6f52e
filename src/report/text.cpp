#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "gaitcmp/error.hpp"
#include "gaitcmp/export.hpp"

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

std::string sanitize_utf8(std::string_view s) {
    std::string out;
    out.reserve(s.size());
    std::size_t i = 0;
    while (i < s.size()) {
        const auto c = static_cast<unsigned char>(s[i]);
        std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
        bool ok = len > 0 && i + len <= s.size();
        for (std::size_t k = 1; ok && k < len; ++k) ok = (static_cast<unsigned char>(s[i + k]) >> 6) == 0x2;
        if (ok && len == 1 && c < 0x20 && c != '\t' && c != '\n') ok = false;  // control bytes
        if (ok) {
            out.append(s.substr(i, len));
            i += len;
        } else {
            out += "\xEF\xBF\xBD";  // U+FFFD
            ++i;
        }
    }
    return out;
}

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
