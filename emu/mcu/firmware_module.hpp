// A firmware built for the host (cmake/EmuFirmware.cmake) is a shared module: dlopen'd, its
// emu_host pointer set to the emulator's table, its main() and ISR(...) handlers found by
// name. A device reset closes and reopens it so every C global starts fresh, as after a real
// reset's C start-up code (DESIGN.md, The firmware boundary).
#pragma once

#include <map>
#include <stdexcept>
#include <string>

#include "emu_host_api.h"
#include "fw_params.hpp"

namespace emu::mcu {

class FirmwareError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class FirmwareModule {
public:
    using Entry = int (*)(void);
    using Handler = void (*)(void);

    explicit FirmwareModule(std::string path, const emu_host_api* api);
    ~FirmwareModule();
    FirmwareModule(const FirmwareModule&) = delete;
    FirmwareModule& operator=(const FirmwareModule&) = delete;

    // (Re)loads the module: fresh statics, then the parameter values set_params gave (before
    // main() runs). Throws FirmwareError with what to do.
    void load();
    // The firmware parameters to set (fw_params.hpp): applied now if the module is loaded, and
    // after every later load (a reset). Throws FirmwareError for a name or value it refuses.
    void set_params(FwParamValues values);
    const FwParamValues& params() const { return params_; }
    void unload();
    bool loaded() const { return handle_ != nullptr; }

    Entry main_entry() const { return main_; }
    // The handler named name ("_T1Interrupt"), or nullptr when the firmware defines none.
    Handler handler(const std::string& name);
    // Any exported symbol of the loaded module (tests read firmware globals this way).
    void* symbol(const std::string& name) const;
    const std::string& path() const { return path_; }
    std::uint64_t loads() const { return loads_; }

private:
    std::string path_;
    const emu_host_api* api_;
    void* handle_ = nullptr;
    Entry main_ = nullptr;
    std::map<std::string, Handler> handlers_;
    std::uint64_t loads_ = 0;
    FwParamValues params_;
};

}  // namespace emu::mcu
