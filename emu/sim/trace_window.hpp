// emu run --trace-window FROM:TO (seconds): the part of the run the trace files cover. Both
// ends are included; the files start with every signal's value at FROM.
#pragma once

#include <cstdint>
#include <limits>
#include <string>

namespace emu::sim {

struct TraceWindow {
    std::uint64_t from_ps = 0;
    std::uint64_t to_ps = std::numeric_limits<std::uint64_t>::max();
    bool contains(std::uint64_t t_ps) const { return t_ps >= from_ps && t_ps <= to_ps; }
};

// "FROM:TO" with 0 <= FROM < TO, in seconds ("10:20", "0.5:1.25"). Throws std::invalid_argument
// with a message that says what is valid.
TraceWindow parse_trace_window(const std::string& text);

}  // namespace emu::sim
