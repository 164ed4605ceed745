#include "tools/host/signal_cleanup.hpp"

#include <dirent.h>
#include <termios.h>
#include <fcntl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>

namespace emu::host {
namespace {

constexpr int kSignals[3] = {SIGINT, SIGTERM, SIGHUP};
constexpr std::size_t kPathMax = 4096;
char g_paths[SignalCleanup::kSlots][kPathMax];   // "" = free
volatile std::sig_atomic_t g_used[SignalCleanup::kSlots];
std::atomic<bool> g_installed{false};
struct termios g_terminal;                      // restore_terminal's settings
volatile std::sig_atomic_t g_terminal_fd = -1;  // -1: none

struct LinuxDirent64 {
    ino64_t d_ino;
    off64_t d_off;
    unsigned short d_reclen;
    unsigned char d_type;
    char d_name[];
};

// Removes name (in dirfd) and, if it is a folder, everything in it. Async-signal-safe.
void remove_tree(int dirfd, const char* name, int depth) {
    if (unlinkat(dirfd, name, 0) == 0 || errno == ENOENT) return;
    if (depth > 16) return;
    const int fd = openat(dirfd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) return;
    alignas(8) char buf[4096];
    for (bool removed = true; removed;) {  // again until a pass removes nothing (entries move as they go)
        removed = false;
        lseek(fd, 0, SEEK_SET);
        for (;;) {
            const long n = syscall(SYS_getdents64, fd, buf, sizeof buf);
            if (n <= 0) break;
            for (long off = 0; off < n;) {
                const auto* d = reinterpret_cast<const LinuxDirent64*>(buf + off);
                off += d->d_reclen;
                if (std::strcmp(d->d_name, ".") == 0 || std::strcmp(d->d_name, "..") == 0) continue;
                remove_tree(fd, d->d_name, depth + 1);
                removed = true;
            }
        }
    }
    close(fd);
    unlinkat(dirfd, name, AT_REMOVEDIR);
}

extern "C" void on_signal(int sig) {
    const int saved = errno;
    for (int i = 0; i < SignalCleanup::kSlots; ++i)
        if (g_used[i]) remove_tree(AT_FDCWD, g_paths[i], 0);
    if (g_terminal_fd >= 0) tcsetattr(g_terminal_fd, TCSANOW, &g_terminal);
    errno = saved;
    signal(sig, SIG_DFL);  // then die of it, as without the cleanup
    raise(sig);
}

void install_once() {
    if (g_installed.exchange(true)) return;
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    for (int s : kSignals) sigaddset(&sa.sa_mask, s);  // one cleanup at a time
    for (int s : kSignals) {
        struct sigaction old {};
        sigaction(s, nullptr, &old);
        if (old.sa_handler == SIG_IGN) continue;  // a signal the caller ignores stays ignored (nohup)
        sigaction(s, &sa, nullptr);
    }
}

sigset_t the_signals() {
    sigset_t s;
    sigemptyset(&s);
    for (int sig : kSignals) sigaddset(&s, sig);
    return s;
}

}  // namespace

int SignalCleanup::add(const std::string& path) {
    if (path.size() + 1 > kPathMax) return -1;
    install_once();
    for (int i = 0; i < kSlots; ++i)
        if (!g_used[i]) {
            std::memcpy(g_paths[i], path.c_str(), path.size() + 1);
            g_used[i] = 1;  // after the path is whole: a signal now removes it
            return i;
        }
    return -1;
}

void SignalCleanup::restore_terminal(int fd, const void* termios_bytes, unsigned size) {
    g_terminal_fd = -1;
    if (fd < 0 || size != sizeof g_terminal) return;
    install_once();
    std::memcpy(&g_terminal, termios_bytes, sizeof g_terminal);
    g_terminal_fd = fd;  // after the settings are whole
}

void SignalCleanup::release(int slot) {
    if (slot >= 0 && slot < kSlots) g_used[slot] = 0;
}

void SignalCleanup::hold() {
    const sigset_t s = the_signals();
    sigprocmask(SIG_BLOCK, &s, nullptr);
}

void SignalCleanup::unhold() {
    const sigset_t s = the_signals();
    sigprocmask(SIG_UNBLOCK, &s, nullptr);
}

}  // namespace emu::host
