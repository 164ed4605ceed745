// PIC24F interrupt controller (PIC24F FRM section 8, Interrupts; DS39940 section 7): per
// source a flag (IFSx), an enable (IECx) and a 3-bit priority (IPCx, reset value 4); the CPU
// takes the highest-priority pending enabled request whose priority is above its IPL; among
// equal priorities the lower IRQ number (natural order) wins. INTCON1.NSTDIS disables nesting,
// INTCON2.ALTIVT selects the alternate vector table, INTTREG shows the pending vector.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include <systemc>

#include "context.hpp"

namespace emu::mcu {

struct IrqInfo {
    int irq = -1;
    const char* short_name = nullptr;  // "T1"
    const char* isr_name = nullptr;    // "_T1Interrupt"
    std::string alt_isr_name;          // "_AltT1Interrupt"
};

class Intc : public Peripheral {
public:
    Intc(SfrFile& sfrs, Diagnostics& diag);

    // A peripheral's hardware event sets the source's flag.
    void raise(int irq, const sc_core::sc_time& t);
    bool flag(int irq) const;
    bool enabled(int irq) const;
    int priority(int irq) const;

    struct Request {
        int irq = -1;
        int priority = 0;  // 0: nothing pending
    };
    // Highest-priority pending enabled request (cached; updated on every IFS/IEC/IPC change).
    Request highest() const { return best_; }
    // Any pending enabled source with priority > 0: what wakes Sleep and Idle.
    bool wake_request() const { return best_.priority > 0; }
    // Notified when a wake request appears while the CPU waits for one in the kernel
    // (set_cpu_waiting): a Sleep or Idle the CPU cannot end by itself. While the CPU runs, or
    // waits through its own Idle without the kernel (Cpu::api_pwrsav), it tests
    // wake_request() itself; a notification then would only be a kernel activity at the
    // current time, which forces the CPU to synchronise (one kernel round trip per character
    // of an interrupt-driven UART transmission).
    const sc_core::sc_event& request_event() const { return request_event_; }
    void set_cpu_waiting(bool on) { cpu_waiting_ = on; }

    // When the source's request last became pending and enabled (flag and enable both 1): the
    // start of its interrupt latency, which ends at the ISR's first instruction.
    sc_core::sc_time pending_since(int irq) const { return pending_since_[irq]; }

    bool nesting_disabled() const;   // INTCON1.NSTDIS
    bool alternate_vectors() const;  // INTCON2.ALTIVT
    // INTCON2.DISI mirrors an active DISI instruction (set by the CPU).
    void set_disi_status(bool active);
    void set_current_vector(int irq, int level) { current_irq_ = irq; current_level_ = level; }

    const IrqInfo* info(int irq) const;
    const std::vector<IrqInfo>& sources() const { return sources_; }
    // Any enabled source at all (IE = 1 and priority > 0): for the "sleep forever" warning.
    bool any_enabled() const;

    void reset(const sc_core::sc_time& t) override;

private:
    void update(const sc_core::sc_time& t);

    SfrFile& sfrs_;
    Diagnostics& diag_;
    std::vector<IrqInfo> sources_;
    std::vector<const IrqInfo*> by_irq_;
    std::deque<std::string> bit_tables_;  // storage for generated SfrSpec::bits strings
    Sfr* ifs_[6] = {};
    Sfr* iec_[6] = {};
    Sfr* ipc_[32] = {};
    Sfr* intcon1_ = nullptr;
    Sfr* intcon2_ = nullptr;
    Request best_;
    std::uint16_t pending_[6] = {};             // IFS & IEC at the last update
    std::vector<sc_core::sc_time> pending_since_;
    sc_core::sc_event request_event_;
    bool cpu_waiting_ = false;
    int current_irq_ = -1, current_level_ = 0;
};

}  // namespace emu::mcu
