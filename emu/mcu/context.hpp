// What every PIC24 peripheral model is given: the register file, the interrupt controller,
// the clocks, the pins, and where to report. One per emulated MCU.
#pragma once

#include <cstdint>
#include <vector>

#include <systemc>

#include "models/core/timed_event.hpp"

#include "models/core/diagnostics.hpp"
#include "models/core/trace.hpp"
#include "sfr.hpp"

namespace emu::mcu {

class Intc;
class Pins;
class CpuStepped;

// Sleep stops the system clock (Fosc, so Fcy); Idle stops only the CPU; peripherals with
// their xSIDL bit set stop in Idle too (PIC24F FRM, Power-Saving Features).
enum class PowerMode { run, idle, sleep };
const char* to_string(PowerMode m);

struct Clock {
    // FRC 8 MHz with no postscaler (FNOSC = FRC): Fosc 8 MHz, Fcy = Fosc/2 = 4 MHz as in the
    // seed (DS39940 "FCY denotes the instruction cycle clock frequency (FOSC/2)").
    double fosc_hz = 8e6;
    // Secondary oscillator crystal on SOSCI/SOSCO (32.768 kHz). Whether the seed board has one
    // is not known; it is a board setting. It runs only while OSCCON.SOSCEN = 1.
    bool sosc_crystal = true;
    double sosc_hz = 32768.0;

    double fcy_hz() const { return fosc_hz / 2; }
    sc_core::sc_time tcy() const { return sc_core::sc_time(1.0 / fcy_hz(), sc_core::SC_SEC); }
};

struct Context {
    SfrFile& sfrs;
    Intc& intc;
    Diagnostics& diag;
    Trace& trace;
    Clock& clock;
    Pins* pins = nullptr;  // set once the Pins peripheral exists (it needs the context)
    PowerMode power = PowerMode::run;
    // When the run ends (absolute). A poll loop whose next change lies at or beyond it can
    // only be waiting for something that never comes: the CPU reports it as stuck.
    sc_core::sc_time horizon = sc_core::sc_max_time();
    // Peripherals the CPU may step itself (CpuStepped); they register at construction.
    std::vector<CpuStepped*> cpu_stepped = {};
};

// A peripheral whose next step is a pure function of its own state and the time, so that the
// CPU can run it itself instead of synchronising with the kernel for its event (DESIGN.md,
// Time; docs/performance.md). The CPU runs such a step at an instruction boundary when it is
// due by the CPU's local time and strictly before the kernel's next activity: nothing in the
// kernel can act in between, so the result is the same as the kernel running it, minus a
// kernel round trip. Before the CPU waits in the kernel for longer, it hands the peripheral
// back (set_kernel_steps(true)) so that the kernel runs its steps in time order with
// everything else. Only for state that nothing but the CPU's thread touches (SFR accesses,
// power changes) and whose step calls out only synchronously with explicit times.
class CpuStepped {
public:
    virtual ~CpuStepped() = default;
    // Absolute time of the next step; kNoStep (sc_max_time()) when none is pending.
    virtual sc_core::sc_time next_step() const = 0;
    // Runs the steps due at or before t (t >= the kernel's time; called from the CPU thread).
    virtual void step(const sc_core::sc_time& t) = 0;
    // true: schedule the next steps as kernel events (the default, and while the CPU waits in
    // the kernel); false: the CPU steps the peripheral, no kernel event is kept.
    virtual void set_kernel_steps(bool on) = 0;

    // A poll loop of several SFR accesses (the SST25 BUSY wait: write SPIxBUF, poll SPIxSTAT,
    // read SPIxBUF, again) computed in one step (Cpu, loop skip; docs/performance.md). The CPU
    // has seen the same accesses (addresses, values, call sites) repeat with the same period;
    // `loop` is the last period's accesses, the last of them just done. A peripheral that owns
    // every address of the loop, and whose answers and state would be the same for the next n
    // periods (n <= max_n, all before anything else can act), applies those n periods (what
    // they would change: counters, the target's state) and returns n; 0: it cannot, the CPU
    // runs the loop access by access.
    struct LoopAccess {
        bool write;
        std::uint16_t address, value, mask;
        sc_core::sc_time t;  // absolute, in the last period
    };
    // The peripheral's own registers: only an access to one of them, a step, a power change,
    // a reset or the kernel can change next_step() (the CPU caches it in between).
    virtual bool owns_sfr(std::uint16_t address) const = 0;
    virtual bool repeats_loops() const { return false; }  // implements repeat_loop
    // false: no loop that includes the access just made could be repeated (repeat_loop would
    // refuse any loop whose periods began with it), so the CPU keeps no loop history across it;
    // asked after every access to the peripheral's registers. true is always safe: it only
    // costs the history (Cpu::note_access_loop).
    virtual bool loop_possible() const { return true; }
    virtual std::uint64_t repeat_loop(const LoopAccess* /*loop*/, int /*n_accesses*/,
                                      const sc_core::sc_time& /*period*/, std::uint64_t /*max_n*/) {
        return 0;
    }

protected:
    // sc_max_time() is a library call; next_step() runs at every instruction boundary.
    const sc_core::sc_time kNoStep = sc_core::sc_max_time();
};

class Peripheral {
public:
    virtual ~Peripheral() = default;
    // Device reset: the SfrFile has already put every register at its reset value; drop any
    // transfer in progress and internal state.
    virtual void reset(const sc_core::sc_time& t) = 0;
    virtual void power_changed(PowerMode /*m*/, const sc_core::sc_time& /*t*/) {}
};

// notify_at, TimedEvent and kernel_notifications live in models/core/timed_event.hpp: chip
// models use them too.
using emu::kernel_notifications;
using emu::notify_at;
using emu::TimedEvent;

}  // namespace emu::mcu
