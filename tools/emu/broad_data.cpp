#include "broad_data.hpp"

#include <unistd.h>

#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "tools/host/spawn.hpp"
#include "tools/host/broad.hpp"

namespace emu::cli {

namespace fs = std::filesystem;

std::string shipped_broad_dir() {
    std::vector<fs::path> tried;
    auto holds = [&](const fs::path& dir) {
        tried.push_back(dir);
        return fs::exists(host::broad_trial_file(dir.string(), host::broad_trials().front()));
    };
    std::string exe;
    try {
        exe = host::self_exe();
    } catch (const std::runtime_error&) {
    }
    if (!exe.empty()) {
        // bin/ → the build folder → build/ → the clone; a few levels for other build layouts.
        fs::path p = fs::path(exe).parent_path();
        for (int up = 0; up < 4 && p.has_relative_path(); ++up, p = p.parent_path())
            if (holds(p / "data" / "broad")) return (p / "data" / "broad").lexically_normal().string();
    }
    const fs::path src = fs::path(EMU_SOURCE_DIR) / "data" / "broad";
    if (holds(src)) return src.string();
    std::string where;
    for (const auto& d : tried) where += (where.empty() ? "" : ", ") + d.string();
    throw std::runtime_error(fmt::format(
        "the BROAD trials are not where the repository keeps them ({} missing; looked in {}): run emu from a "
        "clone of the repository (git checkout -- data/broad restores them), or give a trial's file",
        host::broad_trials().front() + ".cols.gz", where));
}

std::vector<std::string> resolve_broad_args(const std::vector<std::string>& given) {
    const auto& names = host::broad_trials();
    // CLI11 gives `--broad` with no value as one empty string.
    std::vector<std::string> args;
    for (const auto& a : given)
        if (!a.empty()) args.push_back(a);
    std::vector<std::string> out;
    if (args.empty()) {
        const std::string dir = shipped_broad_dir();
        for (const auto& name : names) out.push_back(host::broad_trial_file(dir, name));
        return out;
    }
    for (const auto& a : args) {
        if (fs::is_regular_file(a)) {
            out.push_back(a);
            continue;
        }
        std::string match;
        for (const auto& name : names)
            if (name == a || name.substr(0, name.find('_')) == a) match = name;
        if (match.empty()) {
            std::string list;
            for (const auto& name : names) list += "\n  " + name;
            throw std::invalid_argument(fmt::format(
                "--broad {}: no such file, and not a shipped trial; give a trial's file, its number or its name, "
                "or no argument for all eight:{}", a, list));
        }
        out.push_back(host::broad_trial_file(shipped_broad_dir(), match));
    }
    return out;
}

}  // namespace emu::cli
