// `gaitcmp angles --plot` and `--write-c3d` outputs: the figure files decode as PNG / SVG, and the
// angle points written to C3D hold the same values as the JSON output.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <thread>
#include <vector>

#include "gaitcmp/c3d.hpp"
#include "test_support.hpp"

namespace gaitcmp {
namespace {

using testing::run;
using testing::shell_quote;

TEST(AnglesCli, PlotWritesDecodablePngAndSvg) {
    testing::TempDir dir;
    const std::string bin = shell_quote(testing::cli_binary());
    const auto c3d = (dir / "walk.c3d").string();
    ASSERT_EQ(run(bin + " synth --cycles 3 -o " + shell_quote(c3d)).status, 0);
    const auto png = dir / "angles.png", svg = dir / "angles.svg";
    auto r = run(bin + " angles " + shell_quote(c3d) + " --plot " + shell_quote(png.string()) + " -o " + shell_quote((dir / "a.csv").string()));
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string p = testing::read_text(png);
    ASSERT_GT(p.size(), 24u);
    EXPECT_EQ(p.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));  // PNG signature
    EXPECT_EQ(p.substr(12, 4), "IHDR");
    const auto be32 = [&](std::size_t at) {
        return (static_cast<unsigned>(static_cast<unsigned char>(p[at])) << 24) | (static_cast<unsigned>(static_cast<unsigned char>(p[at + 1])) << 16) |
               (static_cast<unsigned>(static_cast<unsigned char>(p[at + 2])) << 8) | static_cast<unsigned>(static_cast<unsigned char>(p[at + 3]));
    };
    EXPECT_GE(be32(16), 400u);  // width
    EXPECT_GE(be32(20), 300u);  // height
    r = run(bin + " angles " + shell_quote(c3d) + " --plot " + shell_quote(svg.string()) + " -o " + shell_quote((dir / "b.csv").string()));
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string s = testing::read_text(svg);
    EXPECT_NE(s.find("<svg"), std::string::npos);
    EXPECT_NE(s.find("</svg>"), std::string::npos);
    // A figure into a FIFO is written into it (a rename would replace the node); into a folder that
    // does not exist, a one-line error (PLplot, left to open it, ends the process with status 1).
    const auto fifo = dir / "fifo.svg";
    testing::FifoReader reader(fifo);
    r = run(bin + " angles " + shell_quote(c3d) + " --plot " + shell_quote(fifo.string()) + " -o " + shell_quote((dir / "c.csv").string()));
    const std::string piped = reader.finish();
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(std::filesystem::is_fifo(fifo));
    EXPECT_NE(piped.find("</svg>"), std::string::npos);
    const auto nowhere = dir / "no-such-folder" / "p.png";
    r = run(bin + " angles " + shell_quote(c3d) + " --plot " + shell_quote(nowhere.string()) + " -o " + shell_quote((dir / "d.csv").string()));
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.err, "gaitcmp: error: " + nowhere.string() + ": cannot create file for writing: No such file or directory\n");
    EXPECT_FALSE(std::filesystem::exists(dir / "d.csv"));
    // An unknown figure type is a bad command line (status 1), refused before anything is read or written.
    r = run(bin + " angles " + shell_quote(c3d) + " --plot " + shell_quote((dir / "x.bmp").string()));
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("gaitcmp angles: --plot: must end in .png, .svg or .pdf"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "x.bmp"));
}

// A command with several outputs that fails on its last one leaves none of them (and no temporary
// file): the figure and the C3D written before are not left behind.
TEST(AnglesCli, AFailedOutputLeavesNoneOfTheCommandsOutputs) {
    testing::TempDir dir;
    const std::string bin = shell_quote(testing::cli_binary());
    const auto c3d = (dir / "walk.c3d").string();
    ASSERT_EQ(run(bin + " synth --cycles 3 -o " + shell_quote(c3d)).status, 0);
    const std::string outputs = " --plot " + shell_quote((dir / "p.svg").string()) + " --write-c3d " +
                                shell_quote((dir / "w.c3d").string());
    for (const std::string& command : {" angles " + shell_quote(c3d) + outputs, " events " + shell_quote(c3d) + " --write-c3d " +
                                                                                   shell_quote((dir / "w.c3d").string())}) {
        SCOPED_TRACE(command);
        const auto bad = dir / "no-such-folder" / "out.txt";
        const auto r = run(bin + command + " -o " + shell_quote(bad.string()));
        EXPECT_EQ(r.status, 2);
        EXPECT_NE(r.err.find(bad.string() + ": cannot create file for writing: No such file or directory"), std::string::npos)
            << r.err;
        for (const auto& e : std::filesystem::directory_iterator(dir.path()))
            EXPECT_EQ(e.path().filename(), "walk.c3d") << "left behind: " << e.path();
    }
    // The same outputs into a folder that exists: all written.
    const auto r = run(bin + " angles " + shell_quote(c3d) + outputs + " -o " + shell_quote((dir / "a.csv").string()));
    ASSERT_EQ(r.status, 0) << r.err;
    for (const char* f : {"p.svg", "w.c3d", "a.csv"}) EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
}

// PLplot does not report a failed write: under a file-size limit (as on a full disk) it used to
// leave a truncated figure, with status 0. The figure is checked for its end: status 2, no file.
// A non-UTF-8 file name in the title is drawn with U+FFFD, not refused by PLplot.
TEST(AnglesCli, ATruncatedFigureIsAnErrorAndATitleNeedNotBeUtf8) {
    testing::TempDir dir;
    const std::string bin = shell_quote(testing::cli_binary());
    const auto c3d = (dir / "walk\xff.c3d").string();
    ASSERT_EQ(run(bin + " synth --cycles 3 -o " + shell_quote(c3d)).status, 0);
    for (const char* name : {"p.png", "p.svg"}) {
        SCOPED_TRACE(name);
        const auto figure = dir / name;
        const auto full = run(bin + " angles " + shell_quote(c3d) + " --plot " + shell_quote(figure.string()) + " -o /dev/null");
        ASSERT_EQ(full.status, 0) << full.err;
        EXPECT_EQ(full.err.find("PLPLOT"), std::string::npos) << full.err;
        const auto size = std::filesystem::file_size(figure);
        std::filesystem::remove(figure);
        // A limit of half the figure (bash's ulimit -f counts 1024-byte blocks).
        const auto limited = run("bash -c " + shell_quote("trap '' XFSZ; ulimit -f " + std::to_string(size / 2048) + "; " + bin +
                                                          " angles " + shell_quote(c3d) + " --plot " + shell_quote(figure.string()) +
                                                          " -o /dev/null"));
        EXPECT_EQ(limited.status, 2) << limited.err;
        EXPECT_NE(limited.err.find("PLplot could not write the whole figure"), std::string::npos) << limited.err;
        EXPECT_FALSE(std::filesystem::exists(figure));
    }
}

// A command ended by a signal (Ctrl-C, kill) leaves none of its temporary files: the process is
// stopped while its figure and C3D are staged (its CSV goes to a FIFO nobody reads, so it waits
// there), and after SIGTERM and SIGINT the folder holds what it held before.
TEST(AnglesCli, ASignalLeavesNoTemporaryFileBehind) {
    testing::TempDir dir;
    const std::string bin = shell_quote(testing::cli_binary());
    const auto c3d = dir / "walk.c3d";
    ASSERT_EQ(run(bin + " synth --cycles 3 -o " + shell_quote(c3d.string())).status, 0);
    const auto fifo = dir / "fifo";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const auto only_inputs = [&] {
        std::vector<std::string> names;
        for (const auto& e : std::filesystem::directory_iterator(dir.path())) names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    };
    const std::vector<std::string> before = only_inputs();
    for (const char* signal : {"TERM", "INT"}) {
        SCOPED_TRACE(signal);
        // (A shell starts a background job with SIGINT ignored; env restores its default, as a
        // command run from a terminal has it.)
        const auto started = run("cd " + shell_quote(dir.path().string()) + " && { env --default-signal=INT " + bin +
                                 " angles walk.c3d --plot p.svg --write-c3d w.c3d -o fifo > /dev/null 2>&1 < /dev/null & echo $!; }");
        ASSERT_EQ(started.status, 0);
        const std::string pid = started.out.substr(0, started.out.find('\n'));
        // Wait (at most 20 s) until both staged outputs exist, then signal.
        bool staged = false;
        for (int i = 0; i < 400 && !staged; ++i) {
            std::size_t parts = 0;
            for (const auto& e : std::filesystem::directory_iterator(dir.path()))
                parts += e.path().filename().string().find(".part") != std::string::npos;
            staged = parts == 2;
            if (!staged) std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        ASSERT_TRUE(staged);
        ASSERT_EQ(run(std::string("kill -") + signal + " " + pid).status, 0);
        const auto running = [&] {  // a zombie (ended, not yet reaped) has ended
            std::string stat;
            std::getline(std::ifstream("/proc/" + pid + "/stat"), stat);
            const auto paren = stat.rfind(')');
            return paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] != 'Z';
        };
        for (int i = 0; i < 400 && running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
        EXPECT_EQ(only_inputs(), before);
    }
}

// A signal the parent set to be ignored (nohup, a background job of a script) stays ignored: the
// command goes on, and finishes when its FIFO is read.
TEST(AnglesCli, AnIgnoredSignalStaysIgnored) {
    testing::TempDir dir;
    const std::string bin = shell_quote(testing::cli_binary());
    ASSERT_EQ(run(bin + " synth --cycles 3 -o " + shell_quote((dir / "walk.c3d").string())).status, 0);
    const auto fifo = dir / "fifo";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const std::string cd = "cd " + shell_quote(dir.path().string()) + " && ";
    const auto started = run(cd + "{ (trap '' HUP INT; exec " + bin + " angles walk.c3d --plot p.svg -o fifo > /dev/null 2>&1 < /dev/null) & echo $!; }");
    ASSERT_EQ(started.status, 0);
    const std::string pid = started.out.substr(0, started.out.find('\n'));
    for (int i = 0; i < 400 && !std::filesystem::exists("/proc/" + pid + "/fd/1"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // in its wait for the FIFO's reader
    ASSERT_EQ(run("kill -HUP " + pid + " && kill -INT " + pid).status, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_TRUE(std::filesystem::exists("/proc/" + pid)) << "ended by an ignored signal";
    const auto read = run(cd + "cat fifo");
    EXPECT_EQ(read.out.rfind("frame,time_s,", 0), 0u) << read.out.substr(0, 80);
    for (int i = 0; i < 100 && !std::filesystem::exists(dir / "p.svg"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_TRUE(std::filesystem::exists(dir / "p.svg"));
}

TEST(AnglesCli, WriteC3dStoresEachAngleAsAPointLikePlugInGait) {
    testing::TempDir dir;
    const std::string bin = shell_quote(testing::cli_binary());
    const auto c3d = (dir / "walk.c3d").string(), out = (dir / "angles.c3d").string();
    ASSERT_EQ(run(bin + " synth --cycles 3 -o " + shell_quote(c3d)).status, 0);
    const auto r = run(bin + " angles " + shell_quote(c3d) + " --format json --write-c3d " + shell_quote(out));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    const Trial t = read_c3d(out);
    for (const char* name : {"LHip", "LKnee", "LAnkle", "RHip", "RKnee", "RAnkle"}) {
        SCOPED_TRACE(name);
        const MarkerView m = t.marker(name);
        const auto& values = j["angles"][name];
        ASSERT_EQ(values.size(), t.frame_count);
        for (std::size_t f = 0; f < t.frame_count; ++f) {
            if (values[f].is_null()) {
                EXPECT_FALSE(m.is_valid(f));
                continue;
            }
            ASSERT_TRUE(m.is_valid(f));
            // x = angle; the JSON prints angles to 0.001 deg, the C3D point is a float.
            EXPECT_NEAR(m.xyz(0, static_cast<Eigen::Index>(f)), values[f].get<double>(), 6e-4);
            EXPECT_EQ(m.xyz(1, static_cast<Eigen::Index>(f)), 0.0f);                           // y = z = 0
            EXPECT_EQ(m.xyz(2, static_cast<Eigen::Index>(f)), 0.0f);
        }
    }
}

}  // namespace
}  // namespace gaitcmp
