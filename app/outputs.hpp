#pragma once
// The output files of one command, complete together or not at all (README: "written completely or
// not at all"): each is written to a temporary file beside it, and all are renamed onto their names
// only once every one is written. A command that fails half-way leaves none of them. Two limits:
// an output written in place (a FIFO, a device, /dev/stdout) is written when it is staged, before
// the others; and the renames are one after another, so a rename failing (a disk error between
// them) can leave the outputs renamed before it.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "gaitcmp/error.hpp"

namespace gaitcmp::cli {

class OutputFiles {
public:
    OutputFiles() = default;
    OutputFiles(const OutputFiles&) = delete;
    OutputFiles& operator=(const OutputFiles&) = delete;
    ~OutputFiles();  // removes what was staged and not committed

    // Writes the output named `path` with `writer(where)`: `where` is a temporary file in its
    // folder, with its extension (the figure writer goes by the extension). A path that exists and
    // is not a regular file (a FIFO, /dev/null) is written in place, there being nothing to rename.
    // A writer's Error about the file it writes is rethrown naming `path`, not the temporary file;
    // one about what it was given to write (a trial the C3D writer cannot store names the trial's
    // input file) keeps that file's name and adds which output it was writing.
    template <typename Writer>
    void write(const std::string& path, Writer&& writer) {
        const std::filesystem::path where = stage(path);
        try {
            writer(where);
        } catch (const Error& e) {
            if (e.file().empty() || e.file() == where.string()) throw Error(path, e.problem());
            throw Error(e.file(), e.problem() + " (writing " + path + ")");
        }
    }
    // Renames every staged file onto its name.
    void commit();

private:
    std::filesystem::path stage(const std::string& path);
    std::vector<std::pair<std::filesystem::path, std::filesystem::path>> staged_;  // temporary, final
};

// Marks an option whose values name files the command writes (-o/--output, --plot, --write-c3d) or
// reads (FILE and the other file positionals, --static, --subject, --vs, --markerset, ...), for
// refuse_clashing_paths; each command marks its own options where it adds them. Returns `o`.
CLI::Option* writes_file(CLI::Option* o);
CLI::Option* reads_file(CLI::Option* o);

// The values of the command's input options (reads_file), in the order the options were added.
std::vector<std::string> input_files(const CLI::App& command);

// A file option (reads_file, writes_file) whose value is one of the command's option names, and no
// file: the option took the next word, as CLI11 does for an option that needs a value (`--vs
// --no-plots`). Throws CLI::ValidationError (status 1) naming both, not a "cannot open file" (2).
void refuse_option_names_as_files(const CLI::App& command);

// The command's outputs (options marked by writes_file) against its inputs (reads_file) and each
// other: an output that is an input file (by its file identity, so through a link too) would destroy
// it, and two outputs at one path would overwrite each other. Throws CLI::ValidationError (a bad
// command line, status 1) naming both. FIFOs and devices, written in place, are not compared.
void refuse_clashing_paths(const CLI::App& command);

}  // namespace gaitcmp::cli
