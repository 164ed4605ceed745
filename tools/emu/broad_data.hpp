// Where `emu score --broad` and `emu results` find the BROAD trials shipped in the repository
// (data/broad, tools/host/broad.hpp), and how a --broad argument names one.
#pragma once

#include <string>
#include <vector>

namespace emu::cli {

// The repository's data/broad: looked for above the emu binary (build/release/bin/emu sits in
// the clone), then in the source tree CMake was configured from. Throws std::runtime_error
// naming the places looked at, and what to do, when neither holds the trials.
std::string shipped_broad_dir();

// What a --broad argument names: an existing file as it is, else a shipped trial by its
// number ("10") or its name ("10_undisturbed_slow_translation_A"). No arguments: all eight.
// Throws std::invalid_argument listing the shipped trials for anything else.
std::vector<std::string> resolve_broad_args(const std::vector<std::string>& args);

}  // namespace emu::cli
