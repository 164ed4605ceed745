// What `emu run --uart` and `--realtime` ask for (emu/sim/live_uart.hpp does it).
#pragma once

#include <string>

namespace emu::sim {

struct LiveUartSpec {
    enum class Mode { none, pty, tcp, stdio };
    Mode mode = Mode::none;
    std::string pty_link;     // pty: also a symlink to the pty here ("" = none)
    int tcp_port = 0;         // tcp: 127.0.0.1:port; 0 = a free port, printed
    double realtime = 0;      // simulated seconds per wall second; 0 = as fast as possible
};

// "pty", "pty:LINK", "tcp:PORT", "stdio"; throws std::invalid_argument saying what is valid.
LiveUartSpec::Mode parse_live_uart(const std::string& text, LiveUartSpec& spec);

}  // namespace emu::sim
