// emu run writes into a staging folder (OUT.partial-PID) and moves the files into OUT at the end,
// so that a failed run leaves OUT as it was. StagingGuard extends that to the signals a user or a
// CI runner sends (SIGINT from Ctrl-C, SIGTERM from a timeout, SIGHUP from a closed terminal):
// while it lives, such a signal removes the staging folder, then ends the process as the signal
// would have (default action, so the exit status still says which signal). The removal uses only
// async-signal-safe calls (openat, getdents64, unlinkat).
#pragma once

#include <csignal>
#include <string>

namespace emu::cli {

class StagingGuard {
public:
    explicit StagingGuard(const std::string& staging_dir);
    ~StagingGuard();  // restores the previous handlers; a signal held by hold() acts now
    StagingGuard(const StagingGuard&) = delete;
    StagingGuard& operator=(const StagingGuard&) = delete;
    // Holds the signals back (they stay pending) while the outputs move from staging into place:
    // a half-moved set is worse than either.
    void hold();

private:
    struct sigaction old_[3];
    sigset_t old_mask_;
    bool held_ = false;
};

}  // namespace emu::cli
