#include "staging_guard.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace emu::cli {
namespace {

constexpr int kSignals[3] = {SIGINT, SIGTERM, SIGHUP};
char g_staging[4096];  // the folder to remove, set before the handlers are installed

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
    remove_tree(AT_FDCWD, g_staging, 0);
    errno = saved;
    signal(sig, SIG_DFL);  // then die of it, as without the guard
    raise(sig);
}

}  // namespace

StagingGuard::StagingGuard(const std::string& staging_dir) {
    std::strncpy(g_staging, staging_dir.c_str(), sizeof g_staging - 1);
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    for (int s : kSignals) sigaddset(&sa.sa_mask, s);  // one cleanup at a time
    for (int i = 0; i < 3; ++i) sigaction(kSignals[i], &sa, &old_[i]);
    sigprocmask(SIG_BLOCK, nullptr, &old_mask_);
}

void StagingGuard::hold() {
    sigset_t s;
    sigemptyset(&s);
    for (int sig : kSignals) sigaddset(&s, sig);
    sigprocmask(SIG_BLOCK, &s, nullptr);
    held_ = true;
}

StagingGuard::~StagingGuard() {
    for (int i = 0; i < 3; ++i) sigaction(kSignals[i], &old_[i], nullptr);
    if (held_) sigprocmask(SIG_SETMASK, &old_mask_, nullptr);  // a pending signal now acts as it would have
}

}  // namespace emu::cli
