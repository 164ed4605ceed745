#include "scenario.hpp"
#include "did_you_mean.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include <fmt/format.h>

#include "scenario_keys.hpp"
#include "tools/host/input_file.hpp"
#include "tools/host/spawn.hpp"

namespace emu::cli {

namespace fs = std::filesystem;

namespace {
// exists() without the exception a name too long for the file system throws.
bool exists_quietly(const fs::path& p) {
    std::error_code ec;
    return fs::exists(p, ec);
}
}  // namespace

namespace {
// The firmware folder beside the emu binary (bin/firmware), "" if the binary cannot be found.
fs::path own_firmware_dir() {
    try {
        return fs::path(host::self_exe()).parent_path() / "firmware";
    } catch (const std::runtime_error&) {
        return {};
    }
}

// The modules there, by name, sorted: what a user may give instead of a mistyped one.
std::vector<std::string> own_modules(const fs::path& dir) {
    std::vector<std::string> modules;
    std::error_code ec;
    if (!dir.empty())
        for (const auto& e : fs::directory_iterator(dir, ec))
            if (e.path().extension() == ".so") modules.push_back(e.path().stem().string());
    std::sort(modules.begin(), modules.end());
    return modules;
}

std::string joined(const std::vector<std::string>& names) {
    std::string list;
    for (const auto& m : names) list += (list.empty() ? "" : ", ") + m;
    return list;
}
}  // namespace

std::string resolve_firmware(const std::string& name, const std::string& base_dir) {
    if (name.size() > 255 && name.find('/') == std::string::npos)
        throw ScenarioError(fmt::format("firmware '{}...': a name of {} characters; a module's name is its file's "
                                        "(at most 255 characters)",
                                        name.substr(0, 40), name.size()));
    const fs::path dir = own_firmware_dir();
    const bool is_path = name.find('/') != std::string::npos || fs::path(name).extension() == ".so";
    if (is_path) {
        fs::path p(name);
        if (p.is_relative() && !base_dir.empty() && !exists_quietly(p)) p = fs::path(base_dir) / p;
        std::error_code ec;
        if (!fs::exists(p, ec)) {
            // A module name given with its .so (nope.so): say which modules emu has.
            std::string known;
            const auto modules = own_modules(dir);
            if (p.parent_path() == fs::path(name).parent_path() && !modules.empty())
                known = fmt::format(". emu's own modules (give the name alone):{} {}",
                                    did_you_mean(fs::path(name).stem().string(), modules), joined(modules));
            throw ScenarioError(fmt::format("firmware '{}' not found (looked at {}{}){}", name, p.string(),
                                            ec ? ": " + ec.message() : std::string(), known));
        }
        if (!fs::is_regular_file(p, ec))
            throw ScenarioError(fmt::format("firmware '{}': {} is not a file; expected a module (.so) built with "
                                            "emu_add_firmware()",
                                            name, p.string()));
        return fs::absolute(p).string();
    }
    if (!dir.empty() && exists_quietly(dir / (name + ".so"))) return (dir / (name + ".so")).string();
    // What is there, so that a typo shows itself.
    const auto modules = own_modules(dir);
    throw ScenarioError(fmt::format("firmware '{}' not found: no {}.so in {}.{} Modules there: {}. Build it (cmake "
                                    "--build --preset release) or give the path of a module built with emu_add_firmware()",
                                    name, name, dir.empty() ? std::string("bin/firmware") : dir.string(),
                                    did_you_mean(name, modules), modules.empty() ? std::string("none") : joined(modules)));
}

namespace {

// Reads path and everything it includes, merged: the included file's keys first, then the
// including file's over them.
Node load_with_includes(const std::string& path, int depth) {
    if (depth > 8) throw ScenarioError(fmt::format("{}: error: include nesting deeper than 8 (a cycle?)", path));
    Node root = parse_yaml_file(path);
    if (!root.is_map()) fail_at(root.where, "a scenario is a map of keys (name:, duration_s:, motion:, ...)");
    const Node* inc = root.find("include");
    if (!inc) return root;
    if (!inc->is_scalar() || inc->scalar.empty())
        fail_at(inc->where, "key 'include': expected the path of another scenario file");
    fs::path other(inc->scalar);
    if (other.is_relative()) other = fs::path(path).parent_path() / other;
    try {
        host::check_input_file(other.string(), kMaxScenarioBytes, "a scenario file (YAML) to include");
    } catch (const host::InputFileError& e) {
        fail_at(inc->where, fmt::format("key 'include': {}", e.what()));
    }
    Node base = load_with_includes(other.string(), depth + 1);
    // The including file's keys win; 'include' itself is consumed.
    Node over = root;
    over.map.erase(std::remove_if(over.map.begin(), over.map.end(), [](const auto& kv) { return kv.first == "include"; }),
                   over.map.end());
    merge_into(base, over);
    base.where = root.where;
    return base;
}

}  // namespace

Node load_scenario_tree(const std::string& path, const std::vector<std::string>& sets) {
    Node root = load_with_includes(path, 0);
    for (const auto& s : sets) {
        const auto eq = s.find('=');
        const Where w{fmt::format("--set {}", s), 0, 0};
        if (eq == std::string::npos || eq == 0)
            fail_at(w, "expected --set KEY=VALUE, e.g. --set device.accel.clock_ppm=20000");
        // Includes are read before the --set values: an include set here would do nothing.
        if (s.substr(0, eq) == "include")
            fail_at(w, "key 'include' cannot be set with --set (includes are merged before --set values apply): "
                       "write it in the scenario file");
        // firmware.params.X on `firmware: NAME`: the name stays (firmware: {name: NAME, params: ...}).
        if (s.rfind("firmware.", 0) == 0)
            if (Node* f = root.find("firmware"); f && f->is_scalar()) {
                Node name = *f;
                f->kind = Node::Kind::map;
                f->scalar.clear();
                f->map.emplace_back("name", name);
            }
        set_path(root, s.substr(0, eq), parse_yaml_value(s.substr(eq + 1), w));
    }
    return root;
}

Scenario load_scenario(const std::string& path, const std::string& firmware_override,
                       const std::vector<std::string>& sets) {
    const Node root = load_scenario_tree(path, sets);
    Scenario sc;
    sc.path = path;
    sc.spec.base_dir = fs::path(path).parent_path().string();
    read_top(root, sc);

    // Firmware: --firmware replaces the scenario's (then the scenario's need not exist).
    if (!firmware_override.empty()) {
        sc.firmware = firmware_override;
        try {
            sc.spec.firmware_path = resolve_firmware(firmware_override, "");
        } catch (const ScenarioError& e) {
            throw ScenarioError(fmt::format("emu run: --firmware: {}", e.what()));
        }
    } else {
        try {
            sc.spec.firmware_path = resolve_firmware(sc.firmware, sc.spec.base_dir);
        } catch (const ScenarioError& e) {
            fail_at(root.find("firmware")->where, fmt::format("key 'firmware': {}", e.what()));
        }
    }
    sc.spec.firmware_label = sc.firmware;
    read_firmware_params(root, sc);
    return sc;
}

}  // namespace emu::cli
