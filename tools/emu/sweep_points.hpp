// A sweep's points made concrete: each one's --set list, whether the scenario loader accepts it,
// and its identity, the hash its folder OUT/points/<hash>/ is named by (docs/sweeps.md, Points).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sweep_spec.hpp"

namespace emu::cli {

struct ResolvedPoint {
    SweepPoint point;
    std::vector<std::string> sets;  // point_sets()
    std::string hash;               // 16 hex digits
    std::string error;              // the loader's message if it refuses the point (then it is not run)
};

// Loads every point's scenario as `emu run` would (without running it): a point the loader
// refuses keeps its message. The hash covers the merged scenario tree (includes and overrides
// applied), the firmware module's bytes and the emu binary's bytes, so a rebuilt firmware or
// emu is a new point. Throws ScenarioError if the base scenario itself cannot be read.
std::vector<ResolvedPoint> resolve_points(const SweepSpec& spec, const std::string& emu_exe);

// OUT/points/<hash>/point.json (written last: the folder is renamed into place whole) says how
// the run ended: {"hash", "sets", "status": ok|fail|error, "exit_code", "error", "figures"}.
// Returns null if the file is missing or unreadable.
nlohmann::ordered_json read_point(const std::string& out, const std::string& hash);

// A point is done (a re-run skips it) when its point.json exists and its status is not error.
bool point_done(const std::string& out, const std::string& hash);

}  // namespace emu::cli
