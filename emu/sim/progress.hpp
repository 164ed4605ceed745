// The progress line of `emu run` on stderr (not with -q): where the run is, how fast it goes and
// when it will be done, at a steady pace of the wall clock whatever the run's speed.
//
// - On a terminal one line is redrawn in place about twice a second and cleared at the end;
//   on anything else (a CI log, a pipe) a whole line is written every kLogPeriod_s, so a long
//   run shows it is alive without flooding the log.
// - Up to the scenario's duration it shows the share done and the time left; past it (the PC
//   asked for a transfer, and the run goes on until it has come in) it says so and counts the
//   bytes received instead of a share above 100 %.
// - The PC side after the simulation (decode, fuse, score, plots) says each stage as it starts.
//
// The line is paced by the wall clock; it looks at the clock at fixed simulated instants (a
// thousandth of the duration), so its kernel events are the same on every machine. They change
// no simulated behaviour (tests/cli/test_progress.cpp: the outputs with and without it match).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

#include <systemc>

namespace emu::sim {

class Progress : public sc_core::sc_module {
public:
    static constexpr double kTerminalPeriod_s = 0.5;
    static constexpr double kLogPeriod_s = 5.0;

    SC_HAS_PROCESS(Progress);
    // end: the scenario's duration; received: bytes the PC has received so far (for the
    // transfer after the end).
    Progress(sc_core::sc_module_name name, const sc_core::sc_time& end, bool terminal,
             std::function<std::uint64_t()> received);

    void clear();                             // the terminal's line, before the summary
    void stage(const std::string& what);      // "PC side: decoding" and the like

    // The line for simulated time t_s after wall_s seconds (public for its test).
    static std::string line(double t_s, double end_s, double wall_s, std::uint64_t received_bytes);

private:
    void tick();
    sc_core::sc_time step() const;

    sc_core::sc_time end_;
    bool terminal_;
    std::function<std::uint64_t()> received_;
    std::chrono::steady_clock::time_point wall0_;
    double last_print_wall_s_ = 0;
    bool drawn_ = false;
    sc_core::sc_event tick_event_;
};

}  // namespace emu::sim
