// The output folder of `gaitcmp compare` (an OutputFolder: complete or absent, and never over files
// gaitcmp did not write).
#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "gaitcmp/error.hpp"
#include "gaitcmp/export.hpp"
#include "gaitcmp/output_folder.hpp"
#include "gaitcmp/report.hpp"
#include "report_internal.hpp"

namespace gaitcmp {

namespace fs = std::filesystem;

namespace {

// One file of the folder; a failure names the file where it was to be (not the staging folder,
// which is removed) and the system's reason.
void write_plain(const OutputFolder& folder, const std::string& name, std::string_view content) {
    std::ofstream out(folder.path() / name, std::ios::binary);
    errno = 0;
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) throw Error((folder.destination() / name).string(), fmt::format("cannot write: {}", errno ? std::strerror(errno) : "write failed"));
}

}  // namespace

void write_compare_outputs(const fs::path& dir, const Conditions& in, const Comparison& cmp, const ReportContext& ctx,
                           bool plots) {
    OutputFolder staged(dir, "compare");
    const fs::path& out = staged.path();
    write_plain(staged, "summary.json", summary_json(in, cmp, ctx).dump(2) + "\n");
    write_plain(staged, "differences.csv", differences_csv(cmp));
    write_plain(staged, "tables.md", tables_markdown(in, cmp));
    write_plain(staged, "tables.csv", tables_csv(cmp));
    std::vector<FigureFile> figures;
    if (plots) {
        fs::create_directory(out / "plots");
        figures = write_figures(out / "plots", in, cmp);
    }
    write_plain(staged, "report.html", report_html(in, cmp, ctx, figures));
    staged.commit();
}

}  // namespace gaitcmp
