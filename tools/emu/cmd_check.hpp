// `emu check`: runs scenarios in parallel (-j) and reports their expect: checks in the order
// given (tools/emu/cmd_check.cpp).
#pragma once

#include "host_commands.hpp"

namespace emu::cli {

HostCommand add_check_command(CLI::App& app);

}  // namespace emu::cli
