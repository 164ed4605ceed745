// firmware: NAME, or {name: NAME, params: {PARAM: VALUE, ...}}: the module and the values of the
// parameters it declares (firmware/mcu/fw_param.h; `emu fw info NAME` lists them). The device
// keys that say what the firmware is to configure (device.accel.odr_hz, ...) set the parameter
// of the same meaning when the firmware declares one, so that the intent check
// (emu/sim/intent_check.hpp) then verifies the firmware really configured the part that way;
// for firmware without it they keep their meaning of an intent only.
#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "emu/mcu/firmware_module.hpp"
#include "emu/mcu/fw_params.hpp"
#include "scenario_keys.hpp"

namespace emu::cli {

namespace {

const Node* find_path(const Node& root, const std::string& dotted) {
    const Node* n = &root;
    std::size_t from = 0;
    for (;;) {
        const std::size_t dot = dotted.find('.', from);
        if (!n->is_map()) return nullptr;
        n = n->find(dotted.substr(from, dot == std::string::npos ? std::string::npos : dot - from));
        if (!n || dot == std::string::npos) return n;
        from = dot + 1;
    }
}

const mcu::FwParam* find_param(const std::vector<mcu::FwParam>& table, const std::string& name) {
    for (const auto& p : table)
        if (p.name == name) return &p;
    return nullptr;
}

std::string names_of(const std::vector<mcu::FwParam>& table) {
    std::vector<std::string> n;
    for (const auto& p : table) n.push_back(p.name);
    return fmt::format("{}", fmt::join(n, ", "));
}

// A value as the parameter's kind reads it: a word is its index, a bool 0/1.
double read_param_value(const Node& v, const std::string& key, const mcu::FwParam& p) {
    double x = 0;
    switch (p.kind) {
    case mcu::FwParam::Kind::boolean: return read_bool(v, key) ? 1 : 0;
    case mcu::FwParam::Kind::word: {
        const std::string w = read_word(v, key, p.words);
        for (std::size_t i = 0; i < p.words.size(); ++i)
            if (p.words[i] == w) x = static_cast<double>(i);
        return x;
    }
    default: x = read_number(v, key, -1e300, 1e300, p.allowed());
    }
    if (!p.accepts(x))
        fail_at(v.where, fmt::format("key '{}': {} is not a value of parameter {}: expected {}", key, v.scalar, p.name,
                                     p.allowed()));
    return x;
}

double spec_value(const Scenario& sc, const std::string& param) {
    const auto& s = sc.spec;
    if (param == "accel_odr_hz") return s.accel_odr_hz;
    if (param == "accel_range_g") return s.accel_range_g;
    if (param == "gyro_rate_hz") return s.gyro_rate_hz;
    return s.gyro_range_dps;
}

void set_spec_value(Scenario& sc, const std::string& param, double v) {
    auto& s = sc.spec;
    if (param == "accel_odr_hz") s.accel_odr_hz = v;
    else if (param == "accel_range_g") s.accel_range_g = v;
    else if (param == "gyro_rate_hz") s.gyro_rate_hz = v;
    else if (param == "gyro_range_dps") s.gyro_range_dps = v;
}

}  // namespace

const std::vector<DeviceParam>& device_params() {
    static const std::vector<DeviceParam> map = {{"device.accel_bus", "accel_bus"},
                                                 {"device.accel.odr_hz", "accel_odr_hz"},
                                                 {"device.accel.range_g", "accel_range_g"},
                                                 {"device.gyro.rate_hz", "gyro_rate_hz"},
                                                 {"device.gyro.range_dps", "gyro_range_dps"}};
    return map;
}

std::string read_firmware_name(const Node& n) {
    if (!n.is_map()) return read_text(n, "firmware");
    only_keys(n, "firmware", {"name", "params"});
    const std::string name = read_text(require(n, "name", "firmware"), "firmware.name");
    if (const Node* p = n.find("params"); p && !p->is_map())
        fail_at(p->where, fmt::format("key 'firmware.params': expected a map of PARAMETER: VALUE (`emu fw info {}` "
                                      "lists them)",
                                      name));
    return name;
}

void read_firmware_params(const Node& root, Scenario& sc) {
    const Node& fw_node = *root.find("firmware");
    const Node* params = fw_node.is_map() ? fw_node.find("params") : nullptr;
    if (params && params->map.empty()) params = nullptr;
    const std::string name = sc.firmware;

    // The module's table. A module that does not load is the run's error to report (as without
    // parameters) unless the scenario sets parameters in it.
    mcu::FirmwareModule fw(sc.spec.firmware_path, nullptr);
    std::vector<mcu::FwParam> table;
    try {
        fw.load();
        table = mcu::read_fw_params(fw);
    } catch (const std::exception& e) {
        if (params) fail_at(fw_node.where, fmt::format("key 'firmware': {}", e.what()));
        return;
    }

    mcu::FwParamValues values;
    std::map<std::string, std::pair<const Node*, std::string>> given;  // parameter: its node and key
    if (params)
        for (const auto& [k, v] : params->map) {
            const std::string key = "firmware.params." + k;
            const mcu::FwParam* p = find_param(table, k);
            if (!p)
                fail_at(v.key_where.line ? v.key_where : v.where,
                        table.empty() ? fmt::format("key '{}': firmware '{}' declares no parameters", key, name)
                                      : fmt::format("key '{}': firmware '{}' has no parameter '{}'; its parameters: {} "
                                                    "(`emu fw info {}`)",
                                                    key, name, k, names_of(table), name));
            values.emplace_back(k, read_param_value(v, key, *p));
            given[k] = {&v, key};
        }

    // The device keys, onto the parameters of the same meaning.
    for (const auto& d : device_params()) {
        const mcu::FwParam* p = find_param(table, d.param);
        const Node* dn = find_path(root, d.device_key);
        if (!p || !dn) continue;
        double x = 0;
        if (d.param == "accel_bus") {
            const std::string w = sc.spec.imu.accel_bus == board::AccelBus::mcu ? "mcu" : "gyro_aux";
            x = -1;
            for (std::size_t i = 0; i < p->words.size(); ++i)
                if (p->words[i] == w) x = static_cast<double>(i);
        } else {
            x = spec_value(sc, d.param);
        }
        if (x < 0 || !p->accepts(x))
            fail_at(dn->where, fmt::format("key '{}': firmware '{}' cannot be built for {} (its parameter {}: expected "
                                           "{})",
                                           d.device_key, name, dn->scalar, p->name, p->allowed()));
        auto it = std::find_if(values.begin(), values.end(), [&](const auto& v) { return v.first == d.param; });
        if (it != values.end()) {
            if (std::abs(it->second - x) > 1e-9 * std::max(1.0, std::abs(x)))
                fail_at(dn->where, fmt::format("key '{}' is {} and key 'firmware.params.{}' is {}: one setting given "
                                               "twice, with different values; give it once",
                                               d.device_key, dn->scalar, d.param, p->text(it->second)));
            continue;
        }
        values.emplace_back(d.param, x);
        given[d.param] = {dn, d.device_key};
    }

    // What the firmware will configure is what the scenario intends (the intent check compares);
    // the board's jumper follows firmware.params.accel_bus when device.accel_bus is not given.
    for (const auto& d : device_params()) {
        const mcu::FwParam* p = find_param(table, d.param);
        if (!p) continue;
        double v = p->default_value;
        for (const auto& [n, x] : values)
            if (n == d.param) v = x;
        if (d.param == "accel_bus") {
            const std::string w = p->text(v);
            if (!find_path(root, d.device_key) && (w == "mcu" || w == "gyro_aux"))
                sc.spec.imu.accel_bus = w == "mcu" ? board::AccelBus::mcu : board::AccelBus::gyro_aux;
        } else {
            set_spec_value(sc, d.param, v);
        }
    }

    // The firmware's own check of the combination (and of each value once more).
    try {
        mcu::apply_fw_params(fw, values);
    } catch (const mcu::FwParamError& e) {
        const auto it = given.find(e.param);
        const Where& w = it != given.end() ? it->second.first->where : fw_node.where;
        const std::string key = it != given.end() ? it->second.second : std::string("firmware");
        std::vector<std::string> set;
        for (const auto& [n, x] : values)
            if (const mcu::FwParam* p = find_param(table, n)) set.push_back(fmt::format("{} = {}", n, p->text(x)));
        fail_at(w, fmt::format("key '{}': firmware '{}' refuses it: {}{}", key, name, e.why,
                               set.empty() ? std::string() : fmt::format(" (set: {})", fmt::join(set, ", "))));
    }
    sc.spec.firmware_params = values;
    // The PC side times ticks by the firmware's tick period, which the log does not record.
    if (const mcu::FwParam* pr = find_param(table, "tick_pr1")) {
        double v = pr->default_value;
        for (const auto& [n, x] : values)
            if (n == "tick_pr1") v = x;
        sc.spec.pipeline.tick_period_s = (v + 1.0) / host::kTimer1Hz;
    }
    // And reads the counts at the full scales the firmware configured (the log has no units).
    for (const char* name : {"accel_range_g", "gyro_range_dps"})
        if (const mcu::FwParam* pr = find_param(table, name)) {
            double v = pr->default_value;
            for (const auto& [n, x] : values)
                if (n == name) v = x;
            (std::string(name) == "accel_range_g" ? sc.spec.pipeline.accel_range_g : sc.spec.pipeline.gyro_range_dps) = v;
        }
}

}  // namespace emu::cli
