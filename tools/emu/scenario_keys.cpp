#include "scenario_keys.hpp"

#include "emu/sim/checks.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include <filesystem>

#include "tools/host/calibration.hpp"
#include "tools/host/filters/filter.hpp"
#include "tools/host/pipeline.hpp"
#include <yaml-cpp/yaml.h>

namespace emu::cli {

namespace {

std::string shown(const Node& n) {
    if (n.is_scalar()) return "'" + n.scalar + "'";
    return n.is_map() ? "a map" : n.is_list() ? "a list" : "nothing";
}

bool parse_double(const std::string& s, double& v) {
    YAML::Node y(s);
    try {
        v = y.as<double>();
    } catch (const YAML::Exception&) {
        return false;
    }
    return std::isfinite(v);
}

std::string join(const std::vector<std::string>& v) {
    std::string out;
    for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
    return out;
}

// The self-test board has no sensors, no flash, no battery model, no wearer and no PC side:
// those keys would be accepted and do nothing there.
void reject_imu_keys(const Node& root) {
    auto no = [](const Node& n, const std::string& key) {
        fail_at(n.key_where, fmt::format("key '{}' has no effect on board: selftest (the self-test board has an I2C "
                                         "register target, a JEDEC SPI device and an LED; docs/firmware.md): remove "
                                         "it, or use board: imu",
                                         key));
    };
    for (const char* k : {"mount", "motion", "analysis", "faults"})
        if (const Node* n = root.find(k)) no(*n, k);
    if (const Node* d = root.find("device"); d && d->is_map())
        for (const auto& kv : d->map)
            if (kv.first != "pc") no(kv.second, "device." + kv.first);
}

}  // namespace

double read_number(const Node& n, const std::string& key, double lo, double hi, const std::string& unit_hint) {
    double v = 0;
    if (!n.is_scalar() || !parse_double(n.scalar, v))
        fail_at(n.where, fmt::format("key '{}': expected a number ({}), got {}", key, unit_hint, shown(n)));
    if (v < lo || v > hi)
        fail_at(n.where, fmt::format("key '{}': {} is out of range: expected {} to {} ({})", key, n.scalar, lo, hi,
                                     unit_hint));
    return v;
}

double read_one_of(const Node& n, const std::string& key, const std::vector<double>& allowed, const std::string& unit) {
    double v = 0;
    std::vector<std::string> names;
    for (double a : allowed) names.push_back(fmt::format("{}", a));
    if (!n.is_scalar() || !parse_double(n.scalar, v))
        fail_at(n.where, fmt::format("key '{}': expected one of {} ({}), got {}", key, join(names), unit, shown(n)));
    for (double a : allowed)
        if (std::abs(a - v) < 1e-9 * std::max(1.0, std::abs(a))) return a;
    fail_at(n.where, fmt::format("key '{}': {} {} is not a value the part has: valid values are {}", key, n.scalar,
                                 unit, join(names)));
}

std::string read_word(const Node& n, const std::string& key, const std::vector<std::string>& choices) {
    if (!n.is_scalar())
        fail_at(n.where, fmt::format("key '{}': expected one of {}, got {}", key, join(choices), shown(n)));
    for (const auto& c : choices)
        if (c == n.scalar) return c;
    fail_at(n.where, fmt::format("key '{}': '{}' is not one of {}", key, n.scalar, join(choices)));
}

std::string read_text(const Node& n, const std::string& key) {
    if (!n.is_scalar() || n.scalar.empty())
        fail_at(n.where, fmt::format("key '{}': expected a non-empty string, got {}", key, shown(n)));
    return n.scalar;
}

bool read_bool(const Node& n, const std::string& key) {
    if (n.is_scalar()) {
        if (n.scalar == "true" || n.scalar == "yes" || n.scalar == "on") return true;
        if (n.scalar == "false" || n.scalar == "no" || n.scalar == "off") return false;
    }
    fail_at(n.where, fmt::format("key '{}': expected true or false, got {}", key, shown(n)));
}

Eigen::Vector3d read_vec3(const Node& n, const std::string& key, double lo, double hi) {
    if (!n.is_list() || n.list.size() != 3)
        fail_at(n.where, fmt::format("key '{}': expected a list of three numbers [x, y, z], got {}", key,
                                     n.is_list() ? fmt::format("{} items", n.list.size()) : shown(n)));
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = read_number(n.list[i], fmt::format("{}[{}]", key, i), lo, hi, "");
    return v;
}

void only_keys(const Node& n, const std::string& where, const std::vector<std::string>& keys) {
    if (!n.is_map()) fail_at(n.where, fmt::format("key '{}': expected a map of {}", where, join(keys)));
    for (const auto& kv : n.map) {
        bool ok = false;
        for (const auto& k : keys) ok = ok || k == kv.first;
        if (!ok)
            fail_at(kv.second.key_where,
                    fmt::format("unknown key '{}{}{}': expected one of {} (docs/scenarios.md)", where,
                                where.empty() ? "" : ".", kv.first, join(keys)));
    }
}

const Node& require(const Node& map, const std::string& key, const std::string& where) {
    if (const Node* n = map.find(key)) return *n;
    fail_at(map.where, fmt::format("key '{}{}{}' is missing", where, where.empty() ? "" : ".", key));
}

const std::vector<std::string>& known_checks() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> v;
        for (const auto& c : sim::checks()) v.push_back(c.name);
        v.push_back(sim::kInclinationBeats);
        return v;
    }();
    return names;
}

void read_top(const Node& root, Scenario& sc) {
    only_keys(root, "",
              {"name", "duration_s", "seed", "firmware", "board", "device", "mount", "motion", "host", "analysis",
               "expect", "faults", "include"});
    auto& s = sc.spec;
    s.name = read_text(require(root, "name", ""), "name");
    // The name is the output folder's (out/NAME): a path in it would write elsewhere.
    if (s.name.find('/') != std::string::npos || s.name.find('\\') != std::string::npos || s.name[0] == '.' ||
        s.name.size() > 100)
        fail_at(require(root, "name", "").where,
                fmt::format("key 'name': '{}' is not a plain name: it names the output folder out/NAME, so it may not "
                            "contain '/' or '\\', start with '.' or be longer than 100 characters (to write "
                            "elsewhere, use --out)",
                            s.name.size() > 100 ? s.name.substr(0, 40) + "..." : s.name));
    s.duration_s = read_number(require(root, "duration_s", ""), "duration_s", 1e-6, 1e7, "seconds, > 0");
    if (const Node* n = root.find("seed")) {
        const double v = read_number(*n, "seed", 0, 9.007199254740992e15, "a whole number >= 0");
        if (v != std::floor(v)) fail_at(n->where, "key 'seed': expected a whole number >= 0");
        s.seed = static_cast<std::uint64_t>(v);
    }
    sc.firmware = read_firmware_name(require(root, "firmware", ""));
    if (const Node* n = root.find("board"))
        s.board = read_word(*n, "board", {"imu", "selftest"}) == "imu" ? sim::BoardKind::imu : sim::BoardKind::selftest;
    if (s.board == sim::BoardKind::selftest) reject_imu_keys(root);
    if (const Node* n = root.find("device")) read_device(*n, sc);
    else read_device(Node{Node::Kind::map, "", {}, {}, root.where, root.where}, sc);  // the preset's defaults
    if (const Node* n = root.find("mount")) read_mount(*n, sc);
    if (const Node* n = root.find("motion")) read_motion(*n, sc);
    if (const Node* n = root.find("host")) read_host(*n, sc);
    const auto& r = s.mount.rotation;
    s.pipeline.mount = {r.roll_deg, r.pitch_deg, r.yaw_deg};
    if (const Node* n = root.find("analysis")) read_analysis(*n, sc);
    if (const Node* n = root.find("expect")) read_expect(*n, sc);
    if (const Node* n = root.find("faults")) read_faults(*n, sc);  // after duration_s and seed
}

void read_analysis(const Node& n, Scenario& sc) {
    only_keys(n, "analysis", {"enabled", "source", "timebase", "calibration", "filter", "params", "motion", "score_from_s"});
    auto& s = sc.spec;
    auto& p = s.pipeline;
    if (const Node* v = n.find("enabled")) s.analysis = read_bool(*v, "analysis.enabled");
    if (const Node* v = n.find("source")) p.source = read_word(*v, "analysis.source", {"auto", "uart", "flash"});
    if (const Node* v = n.find("timebase"))
        p.timebase = read_word(*v, "analysis.timebase", {"resample", "seed"}) == "seed" ? host::Timebase::seed
                                                                                       : host::Timebase::resample;
    if (const Node* v = n.find("calibration")) {
        std::filesystem::path c = read_text(*v, "analysis.calibration");
        // Relative to the file that says it (an included scenario's own folder), as `include:`.
        // (A --set value is relative to the current folder.)
        const bool from_set = v->where.file.rfind("--set", 0) == 0;
        const std::string from = from_set ? std::string(".") : std::filesystem::path(v->where.file).parent_path().string();
        if (c.is_relative()) c = std::filesystem::path(from.empty() ? s.base_dir : from) / c;
        if (!std::filesystem::exists(c))
            fail_at(v->where, fmt::format("key 'analysis.calibration': no such file {} (write one with emu calibrate)", c.string()));
        // Read now, so that a bad file stops the run before it starts instead of its PC side.
        try {
            (void)host::read_calibration(c.string());
        } catch (const std::exception& e) {
            fail_at(v->where, fmt::format("key 'analysis.calibration': {}", e.what()));
        }
        p.calibration_path = c.string();
        p.calibration_label = v->scalar;
    }
    std::vector<std::string> names;
    for (const auto& f : host::filter_registry()) names.push_back(f.name);
    if (const Node* v = n.find("filter")) p.filter = read_word(*v, "analysis.filter", names);
    if (const Node* v = n.find("params")) {
        const auto& info = host::find_filter(p.filter);
        std::vector<std::string> pnames;
        for (const auto& ps : info.params) pnames.push_back(ps.name);
        only_keys(*v, "analysis.params (of filter " + p.filter + ")", pnames);
        for (const auto& kv : v->map) {
            const auto spec = std::find_if(info.params.begin(), info.params.end(), [&](const host::ParamSpec& ps) { return ps.name == kv.first; });
            const double x = read_number(kv.second, "analysis.params." + kv.first, -1e300, 1e300, spec->meaning);
            if (const std::string why = spec->refuses(x); !why.empty())
                fail_at(kv.second.where, fmt::format("key 'analysis.params.{}': {} is {}", kv.first, kv.second.scalar, why));
            p.params.values[kv.first] = x;
        }
    }
    if (const Node* v = n.find("motion")) p.motion = read_bool(*v, "analysis.motion");
    if (const Node* v = n.find("score_from_s")) p.score_from_s = read_number(*v, "analysis.score_from_s", 0, 1e7, "seconds");
}

void read_host(const Node& host, Scenario& sc) {
    if (!host.is_list()) fail_at(host.where, "key 'host': expected a list of {at_s: SECONDS, send: TEXT}");
    double last = -1;
    for (std::size_t i = 0; i < host.list.size(); ++i) {
        const Node& item = host.list[i];
        const std::string where = fmt::format("host[{}]", i);
        only_keys(item, where, {"at_s", "send"});
        const Node& a = require(item, "at_s", where);
        const double at = read_number(a, where + ".at_s", 0, 1e7, "a time in seconds >= 0");
        if (at < last)
            fail_at(a.where, fmt::format("key '{}.at_s': {} comes before the previous entry ({}); list host entries "
                                         "in time order",
                                         where, at, last));
        // Sent even after duration_s (the run goes on for it), but not past the 12 h a run may
        // go on for a transfer (emu/sim/run.cpp, kTransferCap).
        if (at > sc.spec.duration_s + 12 * 3600.0)
            fail_at(a.where, fmt::format("key '{}.at_s': {} s is more than 12 h after duration_s ({} s), as far as a "
                                         "run goes on for the PC: make duration_s longer",
                                         where, at, sc.spec.duration_s));
        last = at;
        const std::string text = read_text(require(item, "send", where), where + ".send");
        sc.spec.host.push_back({at, std::vector<std::uint8_t>(text.begin(), text.end())});
    }
}

void read_expect(const Node& n, Scenario& sc) {
    only_keys(n, "expect", known_checks());
    for (const auto& kv : n.map) {
        if (kv.first == sim::kInclinationBeats) {
            sc.spec.inclination_beats = read_baselines(kv.second, std::string("expect.") + sim::kInclinationBeats);
            continue;
        }
        sc.spec.expect[kv.first] = read_number(kv.second, "expect." + kv.first, -1e12, 1e12, "a threshold");
    }
}

std::vector<std::string> read_baselines(const Node& n, const std::string& key) {
    const auto& names = host::baseline_filters();
    if (!n.is_list())
        fail_at(n.where, fmt::format("key '{}': expected a list of baseline names from {}, e.g. [gyro, madgwick], got {}",
                                     key, join(names), shown(n)));
    std::vector<std::string> out;
    for (std::size_t i = 0; i < n.list.size(); ++i) {
        const Node& item = n.list[i];
        const std::string at = fmt::format("{}[{}]", key, i);
        if (!item.is_scalar() || std::find(names.begin(), names.end(), item.scalar) == names.end())
            fail_at(item.where, fmt::format("key '{}': {} is not a baseline: valid names are {}", at, shown(item),
                                            join(names)));
        if (std::find(out.begin(), out.end(), item.scalar) != out.end())
            fail_at(item.where, fmt::format("key '{}': '{}' is named twice", at, item.scalar));
        out.push_back(item.scalar);
    }
    return out;
}

}  // namespace emu::cli
