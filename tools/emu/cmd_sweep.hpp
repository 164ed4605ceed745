// `emu sweep` and `emu sweep merge` (tools/emu/cmd_sweep.cpp, docs/sweeps.md).
#pragma once

#include "host_commands.hpp"

namespace emu::cli {

HostCommand add_sweep_command(CLI::App& app);

}  // namespace emu::cli
