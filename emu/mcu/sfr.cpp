#include "sfr.hpp"

#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "pic24fj64gb004.h"

namespace emu::mcu {

namespace {

struct DeviceSfr {
    const char* name;
    std::uint16_t address;
};

// Every SFR the device has, from the shared device header (one source of addresses for the
// firmware and the emulator).
constexpr DeviceSfr device_sfrs[] = {
#define EMU_DEVICE_SFR_(name, addr) {#name, addr},
    PIC24_SFR_LIST(EMU_DEVICE_SFR_)
#undef EMU_DEVICE_SFR_
};

const char* device_name(std::uint16_t address) {
    for (const auto& d : device_sfrs)
        if (d.address == address) return d.name;
    return nullptr;
}

std::vector<std::string> split_bits(const char* bits) {
    std::vector<std::string> out;
    if (!bits) return out;
    std::istringstream in(bits);
    std::string w;
    while (in >> w) out.push_back(w);
    return out;
}

}  // namespace

Sfr::Sfr(const SfrSpec& s) : spec(s), value(s.reset), implemented(0), names_(split_bits(s.bits)) {
    const auto& names = names_;
    if (names.empty()) {
        implemented = 0xFFFF;
    } else {
        if (names.size() != 16)
            throw std::logic_error(fmt::format("SFR {}: bit table has {} names, not 16", s.name, names.size()));
        for (int i = 0; i < 16; ++i)
            if (names[i] != "-") implemented |= static_cast<std::uint16_t>(1u << (15 - i));
    }
    if ((s.writable | s.clear_only | s.unmodelled | s.reset) & ~implemented)
        throw std::logic_error(fmt::format("SFR {}: masks name bits the table marks unimplemented", s.name));
}

std::string Sfr::bit_names(std::uint16_t mask) const {
    const auto& names = names_;  // parsed once: this runs on hot paths (I2C event names)
    std::string out;
    for (int b = 15; b >= 0; --b) {
        if (!(mask & (1u << b))) continue;
        std::string n = names.size() == 16 ? names[15 - b] : fmt::format("bit{}", b);
        out += (out.empty() ? "" : "|") + n;
    }
    return out;
}

Sfr& SfrFile::declare(const SfrSpec& spec) {
    const char* dev = device_name(spec.address);
    if (!dev)
        throw std::logic_error(fmt::format("SFR {} at 0x{:04X}: the device has no SFR there", spec.name, spec.address));
    if (std::string(dev) != spec.name)
        throw std::logic_error(fmt::format("SFR {} at 0x{:04X}: the device header calls it {}", spec.name, spec.address, dev));
    auto& slot = regs_[spec.address >> 1];
    if (slot) throw std::logic_error(fmt::format("SFR {} declared twice", spec.name));
    slot = std::make_unique<Sfr>(spec);
    return *slot;
}

Sfr& SfrFile::at(std::uint16_t address) {
    auto* r = find(address);
    if (!r) throw std::logic_error(fmt::format("no SFR declared at 0x{:04X}", address));
    return *r;
}

std::string SfrFile::name_of(std::uint16_t address) {
    const char* n = device_name(address);
    return n ? std::string(n) : fmt::format("0x{:04X}", address);
}

bool SfrFile::check_address(std::uint16_t address, const sc_core::sc_time& t, const char* what) {
    if (address & 1) {
        // A word access to an odd address is an address error trap on the PIC24 (FRM, Traps).
        diag_.error(t, name_of(address & ~1u), "address-error",
                    fmt::format("word {} at odd address 0x{:04X}: the PIC24 takes an address error trap", what, address));
        return false;
    }
    if (address >= 0x800) {
        diag_.error(t, fmt::format("0x{:04X}", address), "not-sfr",
                    fmt::format("{} of 0x{:04X}: outside the SFR space (0x0000-0x07FF)", what, address));
        return false;
    }
    return true;
}

std::uint16_t SfrFile::read_slow(std::uint16_t address, const sc_core::sc_time& t) {
    if (!check_address(address, t, "read")) return 0;
    Sfr* r = regs_[address >> 1].get();
    if (!r) {
        const char* dev = device_name(address);
        diag_.warning(t, name_of(address), dev ? "unmodelled-sfr" : "no-sfr",
                      dev ? fmt::format("read of {}: emu does not model this register; it reads 0", dev)
                          : fmt::format("read of 0x{:04X}: the PIC24FJ64GB004 has no SFR there; it reads 0", address));
        return 0;
    }
    return read_declared(*r, t);
}

void SfrFile::write(std::uint16_t address, std::uint16_t data, std::uint16_t mask, const sc_core::sc_time& t) {
    // check_address fails (and reports) only for these: test them inline first.
    if (((address & 1) || address >= 0x800) && !check_address(address, t, "write")) return;
    Sfr* r = regs_[address >> 1].get();
    if (!r) {
        const char* dev = device_name(address);
        diag_.warning(t, name_of(address), dev ? "unmodelled-sfr" : "no-sfr",
                      dev ? fmt::format("write 0x{:04X} to {}: emu does not model this register; ignored", data & mask, dev)
                          : fmt::format("write to 0x{:04X}: the PIC24FJ64GB004 has no SFR there", address));
        return;
    }
    const auto& s = r->spec;
    const std::uint16_t old = r->value;
    // Setting a bit software cannot set: read-only bits (not R/W, not R/C) written as 1 where
    // they read 0. Writing 0 over a read-only 1 is the ordinary "REG = 0" idiom and is quiet.
    const std::uint16_t read_only = r->implemented & ~s.writable & ~s.clear_only;
    const std::uint16_t ro_set = data & mask & read_only & ~old;
    if (ro_set)
        diag_.warning(t, s.name, "read-only-bit",
                      fmt::format("write sets read-only bit(s) {} of {}: no effect on the part", r->bit_names(ro_set), s.name));
    const std::uint16_t unimpl = data & mask & ~r->implemented;
    if (unimpl)
        diag_.info(t, s.name, "unimplemented-bit",
                   fmt::format("write of 1 to unimplemented bit(s) 0x{:04X} of {}: they read 0", unimpl, s.name));
    std::uint16_t v = (old & ~(mask & s.writable)) | (data & mask & s.writable);
    v &= ~(mask & s.clear_only & ~data);  // R/C: a written 0 clears
    const std::uint16_t touched_unmodelled = mask & s.unmodelled & (v ^ old);
    if (touched_unmodelled)
        diag_.warning(t, s.name, "unmodelled-bit",
                      fmt::format("{} changes {}: emu stores the bit but does not model what it does",
                                  s.name, r->bit_names(touched_unmodelled)));
    r->value = v;
    if (r->on_write) r->on_write(old, mask, t);
}

bool SfrFile::time_varying(std::uint16_t address) const {
    if (address >= 0x800) return false;
    const Sfr* r = regs_[address >> 1].get();
    return r && r->spec.time_varying;
}

void SfrFile::reset_all() {
    for (auto& r : regs_)
        if (r) r->reset();
}

}  // namespace emu::mcu
