#include "tools/host/process_pool.hpp"

#include <sstream>

#include <sys/wait.h>

#include <csignal>
#include <cerrno>
#include <cstring>
#include <map>

#include "tools/host/spawn.hpp"

namespace emu::host {

bool run_pool(std::size_t n, unsigned jobs, const std::function<PoolTask(std::size_t)>& make,
              const std::function<void(std::size_t, const PoolEnd&)>& done, const std::function<bool()>& stop) {
    std::vector<PoolEnd> ends(n);
    std::vector<bool> ended(n, false);
    std::map<pid_t, std::size_t> running;
    std::size_t next_start = 0, next_report = 0;
    const auto stop_all = [&] {
        for (const auto& [pid, i] : running) kill(pid, SIGTERM);
        for (const auto& [pid, i] : running) {
            int status = 0;
            while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
            }
        }
        return false;
    };
    while (next_report < n) {
        if (stop()) return stop_all();
        while (running.size() < jobs && next_start < n) {
            const std::size_t i = next_start++;
            const PoolTask t = make(i);
            pid_t pid = -1;
            if (const int rc = spawn_process(t.args, t.stdout_path, t.stderr_path, pid); rc != 0) {
                ends[i].spawn_error = "cannot start " + t.args[0] + ": " + std::strerror(rc);
                ended[i] = true;
            } else {
                running[pid] = i;
            }
        }
        // Report every ended task at the head of the list, in order.
        while (next_report < next_start && ended[next_report]) {
            done(next_report, ends[next_report]);
            ++next_report;
        }
        if (running.empty()) continue;
        int status = 0;
        const pid_t pid = waitpid(-1, &status, 0);
        if (pid < 0) {
            if (errno == EINTR) continue;
            // No child left that we know of (ECHILD): those still listed cannot be waited for.
            for (const auto& [p, i] : running) {
                ends[i].spawn_error = std::string("waitpid: ") + std::strerror(errno);
                ended[i] = true;
            }
            running.clear();
            continue;
        }
        const auto it = running.find(pid);
        if (it == running.end()) continue;  // not one of ours
        ends[it->second].exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        ended[it->second] = true;
        running.erase(it);
    }
    return true;
}

std::string without_asan_stack_warning(const std::string& stderr_text) {
    std::istringstream in(stderr_text);
    std::string out, line;
    while (std::getline(in, line)) {
        if (line.find("WARNING: ASan is ignoring requested __asan_handle_no_return") != std::string::npos ||
            line == "False positive error reports may follow" ||
            line == "For details see https://github.com/google/sanitizers/issues/189")
            continue;
        out += line + "\n";
    }
    return out;
}

}  // namespace emu::host
