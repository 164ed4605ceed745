// The scenario's keys, section by section: typed reads with the error messages users see
// (docs/scenarios.md is the reference; keep the two in step).
#pragma once

#include <initializer_list>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scenario.hpp"
#include "yaml_tree.hpp"

namespace emu::cli {

// Typed reads of one node; `key` is the dotted path shown in errors ("device.accel.odr_hz").
double read_number(const Node& n, const std::string& key, double lo, double hi, const std::string& unit_hint);
double read_one_of(const Node& n, const std::string& key, const std::vector<double>& allowed, const std::string& unit);
std::string read_word(const Node& n, const std::string& key, const std::vector<std::string>& choices);
std::string read_text(const Node& n, const std::string& key);
bool read_bool(const Node& n, const std::string& key);
Eigen::Vector3d read_vec3(const Node& n, const std::string& key, double lo, double hi);
// Every key of map n must be one of `keys`.
void only_keys(const Node& n, const std::string& where, const std::vector<std::string>& keys);
const Node& require(const Node& map, const std::string& key, const std::string& where);

// Sections (scenario_device.cpp, scenario_motion.cpp, scenario.cpp).
void read_top(const Node& root, Scenario& sc);
void read_device(const Node& n, Scenario& sc);
void read_mount(const Node& n, Scenario& sc);
void read_motion(const Node& n, Scenario& sc);
void read_host(const Node& n, Scenario& sc);
void read_analysis(const Node& n, Scenario& sc);
void read_expect(const Node& n, Scenario& sc);
void read_faults(const Node& n, Scenario& sc);  // scenario_faults.cpp
// A list of names from host::baseline_filters() (expect.inclination_beats); an unknown or
// repeated name is an error naming the key, its index and the valid names.
std::vector<std::string> read_baselines(const Node& n, const std::string& key);

// firmware: NAME or {name: NAME, params: {...}} (scenario_firmware.cpp). read_firmware_name
// reads the name; read_firmware_params, once the module is found (spec.firmware_path), checks
// the params against the module's table, maps the device keys onto them and fills
// spec.firmware_params and the intents (spec.accel_odr_hz, ...).
std::string read_firmware_name(const Node& n);
void read_firmware_params(const Node& root, Scenario& sc);
// The device keys that set a firmware parameter of the same meaning, when the firmware declares it.
struct DeviceParam {
    std::string device_key, param;
};
const std::vector<DeviceParam>& device_params();

// The named checks a scenario's expect: may set (issue #5 evaluates them).
const std::vector<std::string>& known_checks();

}  // namespace emu::cli
