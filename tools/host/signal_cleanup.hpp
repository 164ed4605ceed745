// Files and folders a command is writing that must not outlive it when a user or a CI runner
// ends it (SIGINT from Ctrl-C, SIGTERM from a timeout, SIGHUP from a closed terminal): emu
// run's staging folder (tools/emu/staging_guard.hpp), the PC-side commands' NAME.partial-PID
// files (output_file.hpp). While a path is registered, such a signal removes it (and, if it is
// a folder, everything in it), then ends the process as the signal would have (default action,
// so the exit status still says which signal). The handler uses only async-signal-safe calls
// (openat, getdents64, unlinkat).
#pragma once

#include <string>

namespace emu::host {

class SignalCleanup {
public:
    static constexpr int kSlots = 16;  // paths registered at once (a command writes a few)
    // Registers path; returns its slot (to release), or -1 when every slot is taken (the path
    // is then not removed on a signal: a command with more outputs than this is a bug to fix).
    static int add(const std::string& path);
    // Forgets the slot (the path was committed or removed).
    static void release(int slot);
    // Blocks the three signals (they stay pending) while outputs move into place, and lets them
    // act again: a half-moved set of outputs is worse than either.
    static void hold();
    static void unhold();
    // A terminal put in raw mode (emu run --uart stdio): on such a signal its settings are put
    // back (tcsetattr is async-signal-safe) before the process dies, so the shell is usable.
    // `termios_bytes` is a struct termios; fd -1 forgets it.
    static void restore_terminal(int fd, const void* termios_bytes, unsigned size);
};

}  // namespace emu::host
