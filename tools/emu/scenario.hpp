// Scenario files (YAML): what firmware runs on which board, for how long, how the wearer
// moves, what the PC sends, and what the run must show. docs/scenarios.md lists every key.
// Unknown keys are errors; errors name the file, line, column and key, and say what was
// expected. `include: other.yaml` takes another scenario's keys first; `--set a.b.c=value`
// overrides any key after that.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "emu/sim/run.hpp"
#include "yaml_tree.hpp"

namespace emu::cli {

struct Scenario {
    sim::RunSpec spec;
    std::string firmware;  // as written: a name ("selftest") or a path
    std::string path;      // the file it came from
};

// Loads and validates path. Throws ScenarioError with "FILE:LINE:COL: error: key 'k': ..." text.
// firmware_override (--firmware) replaces the scenario's firmware: it is then not resolved.
// sets are "dotted.key=value" overrides (--set), applied after includes.
Scenario load_scenario(const std::string& path, const std::string& firmware_override = "",
                       const std::vector<std::string>& sets = {});

// The scenario's tree as load_scenario reads it: includes merged, then the sets applied, not yet
// validated (emu sweep takes a point's identity from it). Throws ScenarioError.
Node load_scenario_tree(const std::string& path, const std::vector<std::string>& sets = {});

// Where a firmware named in a scenario or on the command line is: a path as given (relative
// to base_dir if relative), or a name looked up beside the emu binary (bin/firmware/NAME.so).
std::string resolve_firmware(const std::string& name_or_path, const std::string& base_dir);

}  // namespace emu::cli
