// Special function registers declared as data (DESIGN.md, Models): each peripheral declares
// its registers with name, address, reset value, which bits exist, which software may write,
// which it may only clear, and which exist on the silicon but are not modelled. The file
// routes CPU accesses to them and reports, with the simulated time and register name, every
// access to an unmodelled SFR or bit and every attempt to set a read-only bit.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <systemc>

#include "models/core/diagnostics.hpp"

namespace emu::mcu {

struct SfrSpec {
    const char* name;
    std::uint16_t address;
    std::uint16_t reset = 0;
    // Bit names MSB (bit 15) first, space separated, "-" where the bit is unimplemented (reads
    // 0), as in the datasheet's register tables: "TON - TSIDL - - - - - - TGATE TCKPS1 ...".
    const char* bits = nullptr;
    std::uint16_t writable = 0;     // R/W bits
    std::uint16_t clear_only = 0;   // R/C bits: software may write 0, a written 1 does nothing
    std::uint16_t unmodelled = 0;   // implemented on the part, behaviour not modelled by emu
    // The value can change without a simulation event (a running timer count): the CPU's
    // poll-loop fast-forward must not skip over reads of it.
    bool time_varying = false;
};

class Sfr {
public:
    explicit Sfr(const SfrSpec& s);

    SfrSpec spec;
    std::uint16_t value;
    std::uint16_t implemented;  // from spec.bits

    // Optional behaviour. on_read returns the value the CPU sees (it may also update value:
    // reading UxRXREG pops the FIFO). on_write runs after the writable bits were stored; it
    // gets the previous value and which bits the instruction wrote.
    std::function<std::uint16_t(const sc_core::sc_time&)> on_read;
    std::function<void(std::uint16_t old, std::uint16_t written, const sc_core::sc_time&)> on_write;

    std::string bit_names(std::uint16_t mask) const;  // "SEN|PEN"
    bool test(std::uint16_t mask) const { return (value & mask) != 0; }
    void set(std::uint16_t mask, bool on) { value = on ? (value | mask) : (value & ~mask); }
    void reset() { value = spec.reset; }

private:
    std::vector<std::string> names_;  // spec.bits split, MSB first
};

class SfrFile {
public:
    explicit SfrFile(Diagnostics& diag) : diag_(diag) {}
    SfrFile(const SfrFile&) = delete;
    SfrFile& operator=(const SfrFile&) = delete;

    // Declares a register at spec.address (which must be on the device's SFR list).
    Sfr& declare(const SfrSpec& spec);
    Sfr& at(std::uint16_t address);
    Sfr* find(std::uint16_t address) { return address < 0x800 ? regs_[address >> 1].get() : nullptr; }

    // A word access by the CPU. mask = the bits the instruction writes (0xFFFF for MOV,
    // one bit for BSET/BCLR).
    // The common case inline (an even address of a declared register: every access the
    // firmware's drivers make); the odd, out-of-range and undeclared cases, which report a
    // finding, go through read_slow with the same result as before.
    std::uint16_t read(std::uint16_t address, const sc_core::sc_time& t) {
        Sfr* r = (address & 1) || address >= 0x800 ? nullptr : regs_[address >> 1].get();
        return r ? read_declared(*r, t) : read_slow(address, t);
    }
    void write(std::uint16_t address, std::uint16_t data, std::uint16_t mask, const sc_core::sc_time& t);
    bool time_varying(std::uint16_t address) const;

    // Every declared register to its reset value (peripherals reset their own state).
    void reset_all();

    // The datasheet name of the SFR at address, or "0x0ABC" if the part has none there.
    static std::string name_of(std::uint16_t address);

private:
    static std::uint16_t read_declared(Sfr& r, const sc_core::sc_time& t) {
        const std::uint16_t v = r.on_read ? r.on_read(t) : r.value;
        return v & r.implemented;
    }
    std::uint16_t read_slow(std::uint16_t address, const sc_core::sc_time& t);
    bool check_address(std::uint16_t address, const sc_core::sc_time& t, const char* what);

    Diagnostics& diag_;
    std::array<std::unique_ptr<Sfr>, 0x400> regs_{};
};

}  // namespace emu::mcu
