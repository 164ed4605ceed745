#include "emu/sim/live_uart.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "tools/host/signal_cleanup.hpp"

namespace emu::sim {

using sc_core::sc_time;

LiveUartSpec::Mode parse_live_uart(const std::string& text, LiveUartSpec& spec) {
    const auto bad = [&](const std::string& why) {
        return std::invalid_argument(fmt::format("--uart {}: {}; give pty (a pseudo-terminal, its path printed), "
                                                 "pty:LINK (and a symlink LINK to it), tcp:PORT (127.0.0.1:PORT, 0 for "
                                                 "a free one; the run waits for the client) or stdio (this terminal)",
                                                 text, why));
    };
    if (text == "pty") return spec.mode = LiveUartSpec::Mode::pty;
    if (text.rfind("pty:", 0) == 0) {
        spec.pty_link = text.substr(4);
        if (spec.pty_link.empty()) throw bad("the link's path is empty");
        return spec.mode = LiveUartSpec::Mode::pty;
    }
    if (text == "stdio") return spec.mode = LiveUartSpec::Mode::stdio;
    if (text.rfind("tcp:", 0) == 0) {
        const std::string port = text.substr(4);
        char* end = nullptr;
        errno = 0;
        const long p = std::strtol(port.c_str(), &end, 10);
        if (port.empty() || *end != '\0' || errno != 0 || p < 0 || p > 65535)
            throw bad(fmt::format("'{}' is not a port number 0-65535", port));
        spec.tcp_port = static_cast<int>(p);
        return spec.mode = LiveUartSpec::Mode::tcp;
    }
    throw bad("not an endpoint emu knows");
}

namespace {

void set_nonblocking(int fd) {
    const int flags = fcntl(fd, F_GETFL);
    if (flags >= 0) fcntl(fd, F_SETFL, flags | O_NONBLOCK);
}

[[noreturn]] void fail(const std::string& what) {
    throw std::runtime_error(fmt::format("--uart: {}: {}", what, std::strerror(errno)));
}

}  // namespace

LiveUart::LiveUart(sc_core::sc_module_name name, const LiveUartSpec& spec, board::SerialPeer* peer)
    : sc_module(name), spec_(spec), peer_(peer) {
    using Mode = LiveUartSpec::Mode;
    if (spec_.mode != Mode::none && !peer_) throw std::runtime_error("--uart: this board has no UART link to a PC");
    if (spec_.mode == Mode::pty) {
        in_fd_ = posix_openpt(O_RDWR | O_NOCTTY);
        if (in_fd_ < 0 || grantpt(in_fd_) != 0 || unlockpt(in_fd_) != 0) fail("cannot open a pseudo-terminal");
        const char* path = ptsname(in_fd_);
        if (!path) fail("cannot name the pseudo-terminal");
        where_ = path;
        // Raw on the slave side: bytes pass as they are (no echo, no CR/LF translation, no
        // line editing), as on a serial port that a terminal program opens. Our own handle on
        // the slave keeps the pty up between clients: what the board sends before a program
        // opens it waits in the pty (up to the kernel's buffer), as on a real port.
        slave_fd_ = open(path, O_RDWR | O_NOCTTY);
        if (slave_fd_ < 0) fail(fmt::format("cannot open {}", where_));
        termios t{};
        if (tcgetattr(slave_fd_, &t) == 0) {
            cfmakeraw(&t);
            tcsetattr(slave_fd_, TCSANOW, &t);
        }
        out_fd_ = in_fd_;
        set_nonblocking(in_fd_);
        if (!spec_.pty_link.empty()) {
            std::remove(spec_.pty_link.c_str());
            if (symlink(path, spec_.pty_link.c_str()) != 0) fail(fmt::format("cannot make the link {}", spec_.pty_link));
        }
        std::fprintf(stderr, "emu run: UART to the PC on %s%s\n", path,
                     spec_.pty_link.empty() ? "" : fmt::format(" (link {})", spec_.pty_link).c_str());
    } else if (spec_.mode == Mode::tcp) {
        const int ls = socket(AF_INET, SOCK_STREAM, 0);
        if (ls < 0) fail("cannot make a socket");
        const int one = 1;
        setsockopt(ls, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // loopback only: a board's UART is nobody else's
        a.sin_port = htons(static_cast<std::uint16_t>(spec_.tcp_port));
        if (bind(ls, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || listen(ls, 1) != 0) {
            const int e = errno;
            close(ls);
            errno = e;
            fail(fmt::format("cannot listen on 127.0.0.1:{}", spec_.tcp_port));
        }
        socklen_t len = sizeof a;
        getsockname(ls, reinterpret_cast<sockaddr*>(&a), &len);
        where_ = fmt::format("127.0.0.1:{}", ntohs(a.sin_port));
        std::fprintf(stderr, "emu run: UART to the PC on tcp %s: waiting for a client\n", where_.c_str());
        const int c = accept(ls, nullptr, nullptr);
        close(ls);  // one client: the PC end of one cable
        if (c < 0) fail("accept");
        setsockopt(c, IPPROTO_TCP, 1 /* TCP_NODELAY */, &one, sizeof one);
        set_nonblocking(c);
        in_fd_ = out_fd_ = c;
        std::fprintf(stderr, "emu run: client connected\n");
    } else if (spec_.mode == Mode::stdio) {
        in_fd_ = 0;
        out_fd_ = 1;
        where_ = "stdio";
        std::signal(SIGPIPE, SIG_IGN);  // `emu run --uart stdio | head`: the run goes on when the reader leaves
        if (isatty(0)) {
            // Keys go through one at a time and unechoed (the firmware echoes if it wants);
            // Ctrl-C still interrupts (ISIG kept), and a signal puts the terminal back.
            termios t{};
            if (tcgetattr(0, &t) == 0) {
                saved_tty_.reset(new unsigned char[sizeof t]);
                std::memcpy(saved_tty_.get(), &t, sizeof t);
                host::SignalCleanup::restore_terminal(0, saved_tty_.get(), sizeof t);
                termios raw = t;
                cfmakeraw(&raw);
                raw.c_lflag |= ISIG;
                raw.c_oflag |= OPOST | ONLCR;  // the summary after the run prints as usual
                tcsetattr(0, TCSANOW, &raw);
                restore_tty_ = true;
            }
        }
        set_nonblocking(0);
    }
    if (peer_ && out_fd_ >= 0) {
        auto previous = peer_->on_byte;
        peer_->on_byte = [this, previous](const board::SerialPeer::Byte& b) {
            if (previous) previous(b);
            if (!b.is_break) to_endpoint(static_cast<std::uint8_t>(b.data));
        };
    }
    input_open_ = in_fd_ >= 0;
    wall0_ = std::chrono::steady_clock::now();
    SC_THREAD(poll_thread);
}

LiveUart::~LiveUart() { close_endpoint(); }

void LiveUart::close_endpoint() {
    if (restore_tty_) {
        tcsetattr(0, TCSANOW, reinterpret_cast<const termios*>(saved_tty_.get()));
        host::SignalCleanup::restore_terminal(-1, nullptr, 0);
        restore_tty_ = false;
    }
    if (spec_.mode == LiveUartSpec::Mode::stdio) {
        const int flags = fcntl(0, F_GETFL);
        if (flags >= 0) fcntl(0, F_SETFL, flags & ~O_NONBLOCK);  // the shell's stdin as it was
    } else if (in_fd_ >= 0) {
        close(in_fd_);
    }
    if (slave_fd_ >= 0) close(slave_fd_);
    if (!spec_.pty_link.empty()) std::remove(spec_.pty_link.c_str());
    in_fd_ = out_fd_ = slave_fd_ = -1;
}

void LiveUart::to_endpoint(std::uint8_t byte) {
    ++to_pc_;
    if (out_fd_ < 0) return;
    // A client gone (a closed socket or pipe) must not end the run with SIGPIPE: the byte is
    // dropped and counted. MSG_NOSIGNAL for the socket; stdio ignores SIGPIPE (constructor).
    const ssize_t n = spec_.mode == LiveUartSpec::Mode::tcp ? send(out_fd_, &byte, 1, MSG_NOSIGNAL) : write(out_fd_, &byte, 1);
    if (n != 1) ++dropped_;  // full (EAGAIN) or gone (EPIPE, EIO): never wait for a reader
}

// Waits until the wall clock has caught up with simulated time / factor; input that arrives
// meanwhile ends the wait early (it is taken at this simulated time).
void LiveUart::pace(const sc_time& now) {
    if (spec_.realtime <= 0) return;
    const auto due = wall0_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>(now.to_seconds() / spec_.realtime));
    for (;;) {
        const auto left = due - std::chrono::steady_clock::now();
        if (left <= std::chrono::steady_clock::duration::zero()) return;
        const int ms = static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(left).count()) + 1;
        if (!input_open_) {
            std::this_thread::sleep_for(left);
            return;
        }
        pollfd p{in_fd_, POLLIN, 0};
        const int r = poll(&p, 1, ms);
        if (r > 0) return;  // input (or a hang-up) to look at now
        if (r < 0 && errno != EINTR) return;
    }
}

void LiveUart::poll_thread() {
    const sc_time period(kPollPeriod_s, sc_core::SC_SEC);
    std::vector<std::uint8_t> buf(4096);
    for (;;) {
        wait(period);
        const sc_time now = sc_core::sc_time_stamp();
        pace(now);
        if (!input_open_) continue;
        const ssize_t n = read(in_fd_, buf.data(), buf.size());
        if (n > 0) {
            from_pc_ += static_cast<std::uint64_t>(n);
            peer_->send_at(now, std::vector<std::uint8_t>(buf.begin(), buf.begin() + n));
        } else if (n == 0 && spec_.mode != LiveUartSpec::Mode::pty) {
            input_open_ = false;  // end of input (a pipe closed, the client left): the run goes on
        } else if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR && errno != EIO) {
            input_open_ = false;
        }
        // pty: EIO or 0 while no program has the slave open; it may open it later.
    }
}

nlohmann::ordered_json LiveUart::summary() const {
    static const char* const kModes[] = {"none", "pty", "tcp", "stdio"};
    nlohmann::ordered_json j;
    j["endpoint"] = kModes[static_cast<int>(spec_.mode)];
    if (!where_.empty()) j["at"] = where_;
    j["realtime_factor"] = spec_.realtime;
    j["bytes_from_pc"] = from_pc_;
    j["bytes_to_pc"] = to_pc_;
    j["bytes_to_pc_dropped"] = dropped_;
    return j;
}

}  // namespace emu::sim
