#pragma once
// Outputs in progress and output folders: every output is written completely or not at all
// (README), and no file that gaitcmp did not write is ever deleted.
#include <filesystem>
#include <mutex>
#include <string>

namespace gaitcmp {

// The temporary files and folders outputs are built in are registered while they exist, so that a
// process ended by a signal can remove them first (the CLI does, app/main.cpp). A rename that ends a
// temporary's life is made under temporaries_lock(), so the removal never runs in the middle of it.
void register_temporary(const std::filesystem::path& p);
void release_temporary(const std::filesystem::path& p);  // renamed into place, or removed
std::unique_lock<std::recursive_mutex> temporaries_lock();
// Removes every registered temporary and then holds the lock for good, so that nothing is moved into
// place afterwards: for a process about to end. Not async-signal-safe: call it from a thread that
// waits for the signal (sigwait), not from a signal handler.
void remove_temporaries_and_hold() noexcept;

// An output folder (`compare -o DIR`, `batch -o OUT`): built in a sibling ".NAME.tmp-PID-N" (a
// registered temporary), renamed onto its destination by commit(), removed with its contents when
// destroyed uncommitted. commit() first writes the manifest DESTINATION/.gaitcmp-output, which names
// the kind of output and every file and folder in it. An existing destination is replaced only when
// it is an empty folder, or when its manifest is of the same kind and it holds nothing the manifest
// does not list: a file added by the user (or a folder another program wrote) is never deleted.
// Otherwise the constructor throws gaitcmp::Error naming the destination and the reason, as it does
// when the parent folder cannot be written.
class OutputFolder {
public:
    OutputFolder(std::filesystem::path destination, std::string kind);
    ~OutputFolder();
    OutputFolder(const OutputFolder&) = delete;
    OutputFolder& operator=(const OutputFolder&) = delete;

    const std::filesystem::path& path() const noexcept { return staging_; }  // where to write
    const std::filesystem::path& destination() const noexcept { return destination_; }
    void commit();

private:
    std::filesystem::path destination_;
    std::filesystem::path staging_;
    std::string kind_;
    bool committed_ = false;
};

}  // namespace gaitcmp
