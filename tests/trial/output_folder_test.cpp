// OutputFolder (output_folder.hpp): complete or absent, and never over a file gaitcmp did not write.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "gaitcmp/error.hpp"
#include "gaitcmp/output_folder.hpp"
#include "test_support.hpp"

namespace gaitcmp {
namespace {

namespace fs = std::filesystem;
using testing::read_text;
using testing::TempDir;

std::size_t entries_in(const fs::path& dir) {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        (void)e;
        ++n;
    }
    return n;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// A previous output of `kind`, holding `files` (written through an OutputFolder).
void make_output(const fs::path& out, const std::string& kind, const std::vector<std::string>& files) {
    OutputFolder f(out, kind);
    for (const auto& name : files) {
        fs::create_directories((f.path() / name).parent_path());
        write(f.path() / name, name);
    }
    f.commit();
}

TEST(OutputFolder, UnwritableDestinationIsAnErrorAndLeavesNothing) {
    TempDir tmp;
    write(tmp / "file", "x");
    EXPECT_THROW(OutputFolder(tmp / "file" / "out", "compare"), Error);
    EXPECT_THROW(OutputFolder(tmp / "file", "compare"), Error);  // exists and is not a folder
    EXPECT_EQ(entries_in(tmp.path()), 1u);
}

TEST(OutputFolder, UncommittedFolderIsRemovedAndCommitReplacesThePreviousOutput) {
    TempDir tmp;
    const fs::path out = tmp / "out";
    {
        OutputFolder s(out, "compare");
        write(s.path() / "summary.json", "{}");
        EXPECT_FALSE(fs::exists(out));
    }  // an error before commit
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(entries_in(tmp.path()), 0u);
    make_output(out, "compare", {"summary.json", "plots/a.png"});
    {
        OutputFolder s(out, "compare");
        write(s.path() / "summary.json", "2");
        write(s.path() / "report.html", "<p>");
        s.commit();
    }
    EXPECT_EQ(read_text(out / "summary.json"), "2");
    EXPECT_TRUE(fs::exists(out / "report.html"));
    EXPECT_FALSE(fs::exists(out / "plots"));  // the previous output is replaced whole
    EXPECT_EQ(read_text(out / ".gaitcmp-output"), "gaitcmp output: compare\nreport.html\nsummary.json\n");
    EXPECT_EQ(entries_in(tmp.path()), 1u);  // no staging or old folder left
}

// Only an empty folder, or an output of the same kind holding only what its manifest lists, is
// replaced: a folder without a manifest (a user's, or one that merely has a summary.json), a file
// added into a previous output (at any depth), and another kind of output are refused, and their
// files are kept.
TEST(OutputFolder, NeverReplacesWhatGaitcmpDidNotWrite) {
    TempDir tmp;
    fs::create_directories(tmp / "mine");
    write(tmp / "mine" / "summary.json", "my own");
    EXPECT_THROW(OutputFolder(tmp / "mine", "compare"), Error);
    EXPECT_EQ(read_text(tmp / "mine" / "summary.json"), "my own");

    const fs::path out = tmp / "out";
    make_output(out, "compare", {"summary.json", "plots/a.png"});
    write(out / "plots" / "thesis.docx", "keep");
    try {
        OutputFolder again(out, "compare");
        ADD_FAILURE() << "a folder with a file gaitcmp did not write was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("holds plots/thesis.docx, which gaitcmp did not write"), std::string::npos) << e.what();
    }
    fs::remove(out / "plots" / "thesis.docx");
    fs::create_directories(out / "plots" / "keep");
    EXPECT_THROW(OutputFolder(out, "compare"), Error);  // an empty folder of the user's, too
    fs::remove(out / "plots" / "keep");
    EXPECT_THROW(OutputFolder(out, "batch"), Error);
    EXPECT_NO_THROW(OutputFolder(out, "compare"));

    fs::create_directories(tmp / "empty");
    EXPECT_NO_THROW(OutputFolder(tmp / "empty", "batch"));
}

// A link to a folder: the folder it points to is the output (as a link's target is the file a
// single output replaces), and the link stays a link. A link to nothing is refused.
TEST(OutputFolder, ALinkToAFolderWritesTheFolderItPointsTo) {
    TempDir tmp;
    make_output(tmp / "real", "compare", {"summary.json"});
    fs::create_directory_symlink("real", tmp / "link");
    make_output(tmp / "link", "compare", {"summary.json", "report.html"});
    EXPECT_TRUE(fs::is_symlink(tmp / "link"));
    EXPECT_EQ(read_text(tmp / "real" / "report.html"), "report.html");
    fs::create_directory_symlink("nowhere", tmp / "dangling");
    EXPECT_THROW(OutputFolder(tmp / "dangling", "compare"), Error);
}

// The manifest lists any file name exactly: a line break or bytes that are not UTF-8 in a name do
// not make a previous output unrecognisable.
TEST(OutputFolder, NamesWithLineBreaksAndInvalidUtf8AreListedExactly) {
    TempDir tmp;
    const fs::path out = tmp / "out";
    make_output(out, "batch", {"trials.csv", "angles/a\nb.c3d.csv", "angles/bad\xff%.c3d.csv"});
    EXPECT_NE(read_text(out / ".gaitcmp-output").find("angles/a%0Ab.c3d.csv\n"), std::string::npos);
    EXPECT_NE(read_text(out / ".gaitcmp-output").find("angles/bad%FF%25.c3d.csv\n"), std::string::npos);
    EXPECT_NO_THROW(make_output(out, "batch", {"trials.csv"}));
}

}  // namespace
}  // namespace gaitcmp
