#include "emu/sim/progress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fmt/format.h>

namespace emu::sim {

using sc_core::sc_time;

namespace {

std::string duration_text(double s) {
    if (s < 60) return fmt::format("{:.0f} s", s);
    if (s < 3600) return fmt::format("{:.0f} min {:02.0f} s", std::floor(s / 60), std::fmod(s, 60));
    return fmt::format("{:.0f} h {:02.0f} min", std::floor(s / 3600), std::floor(std::fmod(s, 3600) / 60));
}

}  // namespace

Progress::Progress(sc_core::sc_module_name name, const sc_time& end, bool terminal,
                   std::function<std::uint64_t()> received)
    : sc_module(name), end_(end), terminal_(terminal), received_(std::move(received)),
      wall0_(std::chrono::steady_clock::now()) {
    SC_METHOD(tick);
    sensitive << tick_event_;
    dont_initialize();
    tick_event_.notify(step());
}

// A look at the wall clock every thousandth of the run, in simulated time: the events fall at
// the same simulated instants on every machine (a schedule from the measured speed would not),
// and a thousand of them cost nothing; at 5 000x an 8 h night is looked at every 6 ms of wall.
sc_time Progress::step() const { return std::max(end_ / 1000.0, sc_time(1, sc_core::SC_MS)); }

std::string Progress::line(double t_s, double end_s, double wall_s, std::uint64_t received_bytes) {
    const double speed = wall_s > 0 ? t_s / wall_s : 0;
    if (t_s <= end_s) {
        const std::string left = speed > 0 ? duration_text((end_s - t_s) / speed) : std::string("?");
        return fmt::format("emu: t = {:.1f} / {:.1f} s ({:.0f} %), {:.0f}x real time, about {} left", t_s, end_s,
                           end_s > 0 ? 100.0 * t_s / end_s : 100.0, speed, left);
    }
    // The scenario's time is over; the run goes on while the transfer the PC asked for comes in.
    return fmt::format("emu: t = {:.1f} s, recording done at {:.1f} s; transfer: {:.0f} kB received, {:.0f}x real time",
                       t_s, end_s, received_bytes / 1000.0, speed);
}

void Progress::tick() {
    const double t = sc_core::sc_time_stamp().to_seconds();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
    const double period = terminal_ ? kTerminalPeriod_s : kLogPeriod_s;
    if (wall - last_print_wall_s_ >= period) {
        const std::string l = line(t, end_.to_seconds(), wall, received_ ? received_() : 0);
        if (terminal_) std::fprintf(stderr, "\r%-100s", l.c_str());
        else std::fprintf(stderr, "%s\n", l.c_str());
        std::fflush(stderr);
        drawn_ = terminal_;
        last_print_wall_s_ = wall;
    }
    tick_event_.notify(step());
}

void Progress::clear() {
    if (drawn_) std::fprintf(stderr, "\r%100s\r", "");
    drawn_ = false;
}

void Progress::stage(const std::string& what) {
    clear();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
    std::fprintf(stderr, "emu: %s (%.1f s)\n", what.c_str(), wall);
    std::fflush(stderr);
}

}  // namespace emu::sim
