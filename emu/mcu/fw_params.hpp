// Firmware parameters (firmware/mcu/fw_param.h): the build-time choices a firmware module
// declares in its emu_fw_params[] table (emu_host_api.h), read here, checked against their
// limits, and written into the module after every load, before main() (FirmwareModule::load:
// a reset reloads the module, and the values with it). docs/firmware.md, "Firmware parameters".
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace emu::mcu {

class FirmwareModule;

struct FwParam {
    enum class Kind { integer, real, boolean, word };
    std::string name;
    Kind kind = Kind::integer;
    double default_value = 0;
    std::vector<double> choices;     // non-empty: the allowed values; else [min, max]
    double min = 0, max = 0;
    std::vector<std::string> words;  // word: the names of the values 0, 1, ...
    std::string unit, doc;
    void* address = nullptr;         // in the loaded module

    // Whether v is allowed (a whole number for integer/boolean/word, within the limits).
    bool accepts(double v) const;
    // What is allowed, for messages and `emu fw info`: "one of 2, 4, 8 g", "327..65535", ...
    std::string allowed() const;
    // v as a scenario writes it: "gyro_aux", "true", "12.5".
    std::string text(double v) const;
    const char* kind_name() const;
};

// A parameter refused: unknown, out of its limits, or refused by the firmware's own check;
// `param` names it (empty when the firmware's message names none).
class FwParamError : public std::runtime_error {
public:
    FwParamError(const std::string& what, std::string param, std::string why)
        : std::runtime_error(what), param(std::move(param)), why(std::move(why)) {}
    std::string param, why;  // why: the firmware's own words (its check), or what is allowed
};

// Values to set, by name, each already accepted by its parameter.
using FwParamValues = std::vector<std::pair<std::string, double>>;

// The table of the loaded module; empty if it declares no parameters. Throws FirmwareError
// for a table that makes no sense (an unknown kind, no address).
std::vector<FwParam> read_fw_params(const FirmwareModule& fw);

// Writes values into the loaded module, then asks the firmware's own check
// (emu_fw_params_check). Throws FwParamError naming the parameter for an unknown name, a value
// out of its limits, or a combination the firmware refuses.
void apply_fw_params(const FirmwareModule& fw, const FwParamValues& values);

}  // namespace emu::mcu
