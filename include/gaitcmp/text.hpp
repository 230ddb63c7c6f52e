#pragma once
// Text that leaves the program: escaping for CSV, HTML and JSON, UTF-8 repair, and whole-or-nothing
// file writes. Labels and descriptions come from untrusted files, so every layer that writes text
// uses these (they live in the lowest layer for that reason).
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace gaitcmp {

// A CSV cell holding text: made valid UTF-8 without control bytes (sanitize_utf8), quoted when needed,
// and prefixed with ' when it would start a formula.
std::string csv_text(std::string_view s);
// A number cell; empty when not finite.
std::string csv_number(double v);
std::string html_escape(std::string_view s);
// A JSON string literal, escaped, with invalid UTF-8 replaced.
std::string json_string(std::string_view s);

// True when s is valid UTF-8 (no overlong forms, no surrogates) without control characters other
// than tab and newline: the C0 and C1 controls, DEL, U+2028/U+2029 and the bidirectional formatting
// characters (U+061C, U+200E/F, U+202A-U+202E, U+2066-U+2069) are controls here.
bool is_clean_utf8(std::string_view s);
// s with every invalid UTF-8 sequence and every control character (other than tab and newline)
// replaced by U+FFFD, so any output format can carry it and no terminal or viewer acts on it.
std::string sanitize_utf8(std::string_view s);
// sanitize_utf8(s) with its line breaks shown as U+FFFD too: for text that must stay on its line (a
// message, a listing's field, a file name on a summary line).
std::string one_line(std::string_view s);
// The columns a terminal gives s, as fmt counts them when it pads a field ("{:<N}"): one per code
// point, two for an East Asian wide character. For aligning tables whose cells are such text.
std::size_t display_width(std::string_view s);
// "a, b, c and 4 more": the first `shown` items, then how many were left out, so that a message
// listing what a file holds stays short whatever the file holds.
std::string first_few(const std::vector<std::string>& items, std::size_t shown);

// Whether two paths name one file (its identity: through a link too); the paths compared as text
// when either cannot be checked (it does not exist).
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

// Where an output named `path` goes: the one rule every writer follows.
struct OutputTarget {
    // Written into where it is, never renamed over: a FIFO, a device (/dev/null), or an open
    // descriptor (/dev/stdout, /dev/fd/N, /proc/self/fd/N), which may be a shell's `>> log`.
    bool in_place = false;
    // Otherwise the regular file to replace: `path` itself, or the end of its chain of symbolic
    // links (so a link keeps pointing where it did; a dangling one gets its target created).
    std::filesystem::path file;
};
// Throws Error naming `path` when it is a directory.
OutputTarget resolve_output(const std::filesystem::path& path);

// The whole of a small input file (a marker set, a subject file), `what` naming its kind in the
// errors: refused before it is read when it is a folder, no regular file (a FIFO would wait for a
// writer) or larger than `max_bytes`. Throws Error naming `path`.
std::string read_small_file(const std::filesystem::path& path, std::uintmax_t max_bytes, std::string_view what);

// Writes `content` to `path` completely or not at all (a temporary file beside the target, then
// renamed onto it), following resolve_output; in-place targets are appended to (opened "ab", so a
// shell's `>> log` behind /dev/stdout is not truncated). Throws Error naming `path` and the
// system's reason.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);
// The same with the content written by `write` into the open file (false when a write failed), for
// outputs written in pieces.
void write_file_atomic(const std::filesystem::path& path, const std::function<bool(std::FILE*)>& write);

}  // namespace gaitcmp
