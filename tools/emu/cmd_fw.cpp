// `emu fw info NAME`: the parameters a firmware module declares (firmware/mcu/fw_param.h), with
// their defaults, limits, units and meaning, and the device key that sets each, so that a
// scenario's firmware.params can be written without reading the firmware's source.
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "emu/mcu/firmware_module.hpp"
#include "emu/mcu/fw_params.hpp"
#include "host_commands.hpp"
#include "scenario.hpp"
#include "scenario_keys.hpp"

namespace emu::cli {

namespace {

int fw_info(const std::string& name) {
    std::string path;
    try {
        path = resolve_firmware(name, "");
    } catch (const ScenarioError& e) {
        std::fprintf(stderr, "emu fw info: %s\n", e.what());
        return 2;
    }
    mcu::FirmwareModule fw(path, nullptr);
    std::vector<mcu::FwParam> table;
    try {
        fw.load();
        table = mcu::read_fw_params(fw);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "emu fw info: %s\n", e.what());
        return 2;
    }
    std::printf("%s (%s)\n", name.c_str(), path.c_str());
    if (table.empty()) {
        std::printf("  declares no parameters (firmware/mcu/fw_param.h; docs/firmware.md, \"Firmware parameters\")\n");
        return 0;
    }
    std::printf("  %zu parameters; a scenario sets them with firmware: {name: %s, params: {NAME: VALUE, ...}}\n"
                "  or --set firmware.params.NAME=VALUE\n",
                table.size(), name.c_str());
    for (const auto& p : table) {
        std::string by;
        for (const auto& d : device_params())
            if (d.param == p.name) by = fmt::format("; also set by {}", d.device_key);
        std::printf("  %-22s %-4s default %-10s %s%s\n      %s\n", p.name.c_str(), p.kind_name(),
                    p.text(p.default_value).c_str(), p.allowed().c_str(), by.c_str(), p.doc.c_str());
    }
    return 0;
}

}  // namespace

HostCommand add_fw_command(CLI::App& app) {
    HostCommand c;
    c.sub = app.add_subcommand("fw", "firmware modules: `emu fw info NAME` lists the parameters a module declares");
    c.sub->require_subcommand(1);
    auto* info = c.sub->add_subcommand("info", "list a firmware module's parameters: defaults, limits, units, meaning");
    auto name = std::make_shared<std::string>();
    info->add_option("firmware", *name, "A module name (logger) or the path of a .so built with emu_add_firmware()")
        ->required();
    info->footer("Example: emu fw info logger");
    c.run = [name] { return fw_info(*name); };
    return c;
}

}  // namespace emu::cli
