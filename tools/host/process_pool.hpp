// Running many child processes, up to `jobs` at a time, and handing their ends back in the order
// they were listed (not the order they finished), so that what a caller prints or writes for
// -j 8 is what it does for -j 1. emu check and emu sweep run their scenarios through it (each
// `emu run` in its own process: SystemC elaborates once per process).
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace emu::host {

struct PoolTask {
    std::vector<std::string> args;    // args[0]: the program
    std::string stdout_path = "/dev/null", stderr_path = "/dev/null";
};

struct PoolEnd {
    int exit_code = -1;       // the child's exit code, 128 + N if signal N ended it, -1 if it did not start
    std::string spawn_error;  // why it did not start ("cannot start X: ...")
};

// Runs tasks 0..n-1: make(i) gives task i just before it starts; done(i, end) is called for
// every task in index order (task i only after every task before it). Returns false, after
// sending SIGTERM to the children still running and waiting for them, if stop() says so
// (checked whenever a child ends or a signal interrupts the wait); tasks not reported by then are not.
// A child emu's stderr without the three lines an ASan build may print once about SystemC's
// coroutine stacks (google/sanitizers#189; no option turns them off): not emu's message, and
// they hold the child's PID, so a report quoting them would differ from run to run.
std::string without_asan_stack_warning(const std::string& stderr_text);

bool run_pool(std::size_t n, unsigned jobs, const std::function<PoolTask(std::size_t)>& make,
              const std::function<void(std::size_t, const PoolEnd&)>& done,
              const std::function<bool()>& stop = [] { return false; });

}  // namespace emu::host
