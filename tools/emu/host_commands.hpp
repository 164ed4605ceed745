// The PC-side subcommands of `emu` (decode, calibrate, fuse, score, tune, plot, motion,
// results). Each lives in its own cmd_<name>.cpp, adds its CLI11 subcommand and returns what
// to run when it is chosen; the work itself is in tools/host (no SystemC), so it runs as well
// on a real device's capture.
#pragma once

#include <functional>
#include <vector>

#include <CLI/CLI.hpp>

namespace emu::cli {

struct HostCommand {
    CLI::App* sub = nullptr;
    std::function<int()> run;  // exit code: 0 ok, 1 the data failed a check, 2 bad input
};

HostCommand add_decode_command(CLI::App& app);
HostCommand add_calibrate_command(CLI::App& app);
HostCommand add_fuse_command(CLI::App& app);
HostCommand add_score_command(CLI::App& app);
HostCommand add_plot_command(CLI::App& app);
HostCommand add_motion_command(CLI::App& app);
HostCommand add_results_command(CLI::App& app);
HostCommand add_design_space_command(CLI::App& app);  // docs/design-space.md (cmd_design_space.cpp)
HostCommand add_tune_command(CLI::App& app);
HostCommand add_faults_command(CLI::App& app);
HostCommand add_fw_command(CLI::App& app);  // `emu fw info NAME`: a firmware module's parameters (cmd_fw.cpp)  // not a PC-side command: lists the scenario fault kinds

}  // namespace emu::cli
