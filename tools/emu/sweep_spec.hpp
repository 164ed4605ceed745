// `emu sweep` sweep files (docs/sweeps.md): a base scenario, fixed overrides and axes, read and
// validated with errors that name the file, line and key; and their points, expanded in a fixed
// order (a full grid, or N samples from a seeded generator whose output the C++ standard fixes),
// so that every machine and every shard sees the same list.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "yaml_tree.hpp"

namespace emu::cli {

struct SweepAxis {
    std::string key;                  // a scenario key, as --set takes it: "device.accel.odr_hz"
    std::vector<std::string> values;  // YAML text of each value (grid, or picked from at random)
    bool is_range = false;            // range: [lo, hi]
    double lo = 0, hi = 0;
    int steps = 0;                    // grid only: `steps` values from lo to hi, ends included
    bool integer = false;             // random only: whole numbers in [lo, hi]
    Where where;                      // of the axis, for errors
};

struct SweepSpec {
    std::string path;      // the sweep file
    std::string scenario;  // the base scenario, as a path usable from the current folder
    std::vector<std::pair<std::string, std::string>> fixed;  // set: KEY -> YAML text
    std::vector<SweepAxis> axes;
    bool random = false;
    std::uint64_t samples = 0, seed = 0;
    std::vector<std::string> figures;  // the figures chosen (all of them if the file names none)
    std::string out;                   // out: as a path usable from the current folder ("" if not given)
};

// One point: the value of each axis, in the axes' order.
struct SweepPoint {
    std::size_t index = 0;  // 0-based, in expansion order
    std::vector<std::string> values;
};

// Reads and validates a sweep file. Throws ScenarioError ("FILE:LINE:COL: error: key 'k': ...").
// known_figures: the names a `figures:` list may use.
SweepSpec load_sweep(const std::string& path, const std::vector<std::string>& known_figures);

// Every point: the grid in nested-loop order (the first axis varies slowest), or `samples`
// random points (each axis drawn in turn from one std::mt19937_64 seeded with `seed`).
std::vector<SweepPoint> expand_points(const SweepSpec& spec);

// The point's overrides as --set KEY=VALUE strings: set: then the axes, sorted by key so that
// the same point gives the same list (and the same scenario, and hash) however the file orders it.
std::vector<std::string> point_sets(const SweepSpec& spec, const SweepPoint& p);

// A Node as one line of YAML (flow style), as --set takes it: scalars quoted when they must be.
std::string to_yaml_text(const Node& n);

// The text of a Node tree in a fixed form (what a point's hash is taken over).
std::string canonical_text(const Node& n);

// FNV-1a, 64-bit, continued from `h`: identity of text and files, not security.
std::uint64_t fnv1a(const std::string& bytes, std::uint64_t h = 1469598103934665603ull);

// "K/N" (1-based K) -> {K, N}; throws std::invalid_argument with a message that says what is expected.
std::pair<std::size_t, std::size_t> parse_shard(const std::string& text);
// The points of shard K of N: index % N == K - 1 (round robin, so that slow corners of a grid spread).
bool in_shard(std::size_t index, std::pair<std::size_t, std::size_t> shard);

}  // namespace emu::cli
