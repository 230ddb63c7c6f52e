// The output folder of `gaitcmp compare`: built in a temporary sibling and renamed at the end, so it
// is complete or absent.
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <set>

#include "gaitcmp/error.hpp"
#include "gaitcmp/export.hpp"
#include "gaitcmp/report.hpp"
#include "report_internal.hpp"

namespace gaitcmp {

namespace fs = std::filesystem;

namespace {
std::atomic<unsigned> g_staging_counter{0};

// What a previous compare run leaves: only such a folder may be replaced.
bool is_replaceable(const fs::path& dir) {
    static const std::set<std::string> known = {"summary.json", "differences.csv", "tables.md", "tables.csv",
                                                "report.html", "plots"};
    std::error_code ec;
    bool has_summary = false, empty = true;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        empty = false;
        const std::string name = e.path().filename().string();
        if (!known.contains(name)) return false;
        if (name == "summary.json") has_summary = true;
    }
    return !ec && (empty || has_summary);
}

void write_plain(const fs::path& p, std::string_view content) {
    std::ofstream out(p, std::ios::binary);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) throw Error(p.string(), "cannot write the file");
}
}  // namespace

StagedDir::StagedDir(fs::path destination) {
    std::error_code ec;
    fs::path d = fs::absolute(destination, ec).lexically_normal();
    if (ec) d = destination;
    if (!d.has_filename()) d = d.parent_path();
    destination_ = d;
    const std::string shown = destination.string();
    const fs::file_status st = fs::status(destination_, ec);
    if (fs::exists(st)) {
        if (!fs::is_directory(st)) throw Error(shown, "the output folder exists and is not a folder");
        if (!is_replaceable(destination_))
            throw Error(shown, "the output folder exists and is not a previous compare output; refusing to replace it");
    }
    const fs::path parent = destination_.parent_path();
    fs::create_directories(parent, ec);
    if (ec) throw Error(shown, fmt::format("cannot create the output folder's parent: {}", ec.message()));
    staging_ = parent / fmt::format(".{}.tmp-{}-{}", destination_.filename().string(), static_cast<long>(::getpid()),
                                    g_staging_counter++);
    if (!fs::create_directory(staging_, ec) || ec)
        throw Error(shown, fmt::format("cannot create the output folder: {}", ec ? ec.message() : "it already exists"));
    // Writable? (as root, permissions do not stop create_directory but may stop nothing else.)
    const fs::path probe = staging_ / ".probe";
    {
        std::ofstream p(probe);
        if (!p) {
            fs::remove_all(staging_, ec);
            throw Error(shown, "cannot write into the output folder");
        }
    }
    fs::remove(probe, ec);
}

StagedDir::~StagedDir() {
    if (committed_) return;
    std::error_code ec;
    fs::remove_all(staging_, ec);
}

void StagedDir::commit() {
    std::error_code ec;
    const fs::path parent = destination_.parent_path();
    fs::path old;
    if (fs::exists(destination_, ec)) {
        old = parent / fmt::format(".{}.old-{}-{}", destination_.filename().string(), static_cast<long>(::getpid()),
                                   g_staging_counter++);
        fs::rename(destination_, old, ec);
        if (ec) throw Error(destination_.string(), fmt::format("cannot replace the previous output: {}", ec.message()));
    }
    fs::rename(staging_, destination_, ec);
    if (ec) {
        std::error_code ec2;
        if (!old.empty()) fs::rename(old, destination_, ec2);
        throw Error(destination_.string(), fmt::format("cannot move the output folder into place: {}", ec.message()));
    }
    committed_ = true;
    if (!old.empty()) fs::remove_all(old, ec);
}

void write_compare_outputs(const fs::path& dir, const Conditions& in, const Comparison& cmp, const ReportContext& ctx,
                           bool plots) {
    StagedDir staged(dir);
    const fs::path& out = staged.path();
    write_plain(out / "summary.json", summary_json(in, cmp, ctx).dump(2) + "\n");
    write_plain(out / "differences.csv", differences_csv(cmp));
    write_plain(out / "tables.md", tables_markdown(in, cmp));
    write_plain(out / "tables.csv", tables_csv(cmp));
    std::vector<FigureFile> figures;
    if (plots) {
        fs::create_directory(out / "plots");
        figures = write_figures(out / "plots", in, cmp);
    }
    write_plain(out / "report.html", report_html(in, cmp, ctx, figures));
    staged.commit();
}

}  // namespace gaitcmp
