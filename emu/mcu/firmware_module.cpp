#include "firmware_module.hpp"

#include <dlfcn.h>

#include <fmt/format.h>

namespace emu::mcu {

FirmwareModule::FirmwareModule(std::string path, const emu_host_api* api) : path_(std::move(path)), api_(api) {}

FirmwareModule::~FirmwareModule() { unload(); }

void FirmwareModule::load() {
    unload();
    // RTLD_LOCAL: two firmware modules never see each other's symbols. RTLD_NOW: a missing
    // symbol is an error now, not a crash in the middle of a run.
    handle_ = dlopen(path_.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle_)
        throw FirmwareError(fmt::format("cannot load firmware module {}: {}\n  build it with "
                                        "emu_add_firmware() (cmake/EmuFirmware.cmake)",
                                        path_, dlerror()));
    auto* version = static_cast<const std::uint32_t*>(dlsym(handle_, "emu_host_api_version"));
    auto** host = static_cast<const emu_host_api**>(dlsym(handle_, "emu_host"));
    main_ = reinterpret_cast<Entry>(dlsym(handle_, "main"));
    if (!version || !host)
        throw FirmwareError(fmt::format("{} is not an emu firmware module (no emu_host): link "
                                        "firmware/mcu/emu_host_runtime.c, e.g. with emu_add_firmware()",
                                        path_));
    if (*version != EMU_HOST_API_VERSION)
        throw FirmwareError(fmt::format("{} was built against emu host API v{}, this emu speaks v{}: rebuild it",
                                        path_, *version, EMU_HOST_API_VERSION));
    if (!main_) throw FirmwareError(fmt::format("{} defines no main()", path_));
    *host = api_;
    handlers_.clear();
    ++loads_;
    // Every load, as the C start-up code would initialise them in a build with these values.
    apply_fw_params(*this, params_);
}

void FirmwareModule::set_params(FwParamValues values) {
    params_ = std::move(values);
    if (handle_) apply_fw_params(*this, params_);
}

void FirmwareModule::unload() {
    if (!handle_) return;
    dlclose(handle_);
    handle_ = nullptr;
    main_ = nullptr;
    handlers_.clear();
}

void* FirmwareModule::symbol(const std::string& name) const {
    return handle_ ? dlsym(handle_, name.c_str()) : nullptr;
}

FirmwareModule::Handler FirmwareModule::handler(const std::string& name) {
    auto it = handlers_.find(name);
    if (it != handlers_.end()) return it->second;
    auto h = handle_ ? reinterpret_cast<Handler>(dlsym(handle_, name.c_str())) : nullptr;
    handlers_.emplace(name, h);
    return h;
}

}  // namespace emu::mcu
