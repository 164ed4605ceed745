// Runs one command and reports what the bench needs of it: its wall time, its CPU time and its
// peak resident memory (getrusage of the child via wait4, so nothing outside the package list is
// needed, unlike /usr/bin/time).
//
// Usage: emu_bench_measure REPORT_FILE COMMAND [ARGS...]
// The command's stdout and stderr are this program's. REPORT_FILE gets one line:
//   wall_s user_s sys_s max_rss_mb exit_code
// The exit code is the command's (128 + signal if it was killed).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: emu_bench_measure REPORT_FILE COMMAND [ARGS...]\n");
        return 2;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const pid_t pid = fork();
    if (pid < 0) {
        std::fprintf(stderr, "emu_bench_measure: fork: %s\n", std::strerror(errno));
        return 2;
    }
    if (pid == 0) {
        execvp(argv[2], argv + 2);
        std::fprintf(stderr, "emu_bench_measure: cannot run %s: %s\n", argv[2], std::strerror(errno));
        _exit(127);
    }
    int status = 0;
    rusage ru{};
    while (wait4(pid, &status, 0, &ru) < 0)
        if (errno != EINTR) {
            std::fprintf(stderr, "emu_bench_measure: wait4: %s\n", std::strerror(errno));
            return 2;
        }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto secs = [](const timeval& tv) { return static_cast<double>(tv.tv_sec) + tv.tv_usec * 1e-6; };
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::FILE* f = std::fopen(argv[1], "w");
    if (!f) {
        std::fprintf(stderr, "emu_bench_measure: cannot write %s: %s\n", argv[1], std::strerror(errno));
        return 2;
    }
    // ru_maxrss is in KiB on Linux.
    std::fprintf(f, "%.6f %.6f %.6f %.1f %d\n", wall_s, secs(ru.ru_utime), secs(ru.ru_stime), ru.ru_maxrss / 1024.0, code);
    std::fclose(f);
    return 0;
}
