#include "sweep_points.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "scenario.hpp"

namespace emu::cli {

namespace fs = std::filesystem;

namespace {

std::string file_bytes(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

}  // namespace

std::vector<ResolvedPoint> resolve_points(const SweepSpec& spec, const std::string& emu_exe) {
    {
        std::vector<std::string> fixed;
        for (const auto& [k, v] : spec.fixed) fixed.push_back(k + "=" + v);
        load_scenario_tree(spec.scenario, fixed);  // a base scenario that does not load stops the sweep
    }
    const std::string emu_id = fmt::format("{:016x}", fnv1a(file_bytes(emu_exe)));
    std::map<std::string, std::string> firmware_ids;  // path -> hash of its bytes
    std::vector<ResolvedPoint> out;
    for (const auto& p : expand_points(spec)) {
        ResolvedPoint r;
        r.point = p;
        r.sets = point_sets(spec, p);
        std::string identity = "emu-sweep-point 1\nemu " + emu_id + "\n";
        try {
            identity += canonical_text(load_scenario_tree(spec.scenario, r.sets));
            const Scenario sc = load_scenario(spec.scenario, "", r.sets);
            auto [it, fresh] = firmware_ids.emplace(sc.spec.firmware_path, "");
            if (fresh) it->second = fmt::format("{:016x}", fnv1a(file_bytes(sc.spec.firmware_path)));
            identity += "\nfirmware " + it->second;
        } catch (const std::exception& e) {
            r.error = e.what();
            for (const auto& s : r.sets) identity += "\n" + s;  // still a distinct name
        }
        r.hash = fmt::format("{:016x}", fnv1a(identity));
        out.push_back(std::move(r));
    }
    return out;
}

nlohmann::ordered_json read_point(const std::string& out, const std::string& hash) {
    std::ifstream f(fs::path(out) / "points" / hash / "point.json");
    if (!f) return nullptr;
    try {
        return nlohmann::ordered_json::parse(f);
    } catch (const std::exception&) {
        return nullptr;
    }
}

bool point_done(const std::string& out, const std::string& hash) {
    const auto j = read_point(out, hash);
    return j.is_object() && j.contains("status") && j["status"] != "error";
}

}  // namespace emu::cli
