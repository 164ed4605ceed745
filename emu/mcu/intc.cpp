#include "intc.hpp"

#include <fmt/format.h>

#include "pic24fj64gb004.h"

namespace emu::mcu {

namespace {
struct IrqRow {
    int irq;
    const char* short_name;
    const char* isr;
};
constexpr IrqRow irq_rows[] = {
#define EMU_IRQ_ROW_(n, s, isr) {n, #s, #isr},
    PIC24_IRQ_LIST(EMU_IRQ_ROW_)
#undef EMU_IRQ_ROW_
};
}  // namespace

Intc::Intc(SfrFile& sfrs, Diagnostics& diag)
    : sfrs_(sfrs), diag_(diag), by_irq_(IRQ_COUNT_, nullptr), pending_since_(IRQ_COUNT_) {
    for (const auto& r : irq_rows) {
        IrqInfo i;
        i.irq = r.irq;
        i.short_name = r.short_name;
        i.isr_name = r.isr;
        // AIVT handler names: _AltT1Interrupt for _T1Interrupt (XC16 convention).
        i.alt_isr_name = std::string("_Alt") + (r.isr + 1);
        sources_.push_back(i);
    }
    for (const auto& s : sources_) by_irq_[s.irq] = &s;

    auto on_change = [this](std::uint16_t, std::uint16_t, const sc_core::sc_time& t) { update(t); };
    // An IFS or IEC write that leaves every word's pending set (IFS & IEC) as the last update
    // left it changes nothing update() computes: the request depends only on the pending sets
    // and the priorities, pending_since only on bits that became pending, the event only on a
    // request appearing. A driver arms and disarms its source around each wait (the logger's
    // transfer: IFS0.U1TXIF cleared, IEC0.U1TXIE set and cleared, per character), most often
    // without a pending change.
    auto on_flag_or_enable = [this](std::uint16_t, std::uint16_t, const sc_core::sc_time& t) {
        for (int w = 0; w < 6; ++w)
            if ((ifs_[w]->value & iec_[w]->value) != pending_[w]) return update(t);
    };

    // IFSx / IECx: one bit per source that exists (IRQ n -> word n/16, bit n%16).
    for (int w = 0; w < 6; ++w) {
        std::string ifs_bits, iec_bits;
        std::uint16_t impl = 0;
        for (int b = 15; b >= 0; --b) {
            const IrqInfo* src = by_irq_[w * 16 + b];
            ifs_bits += src ? std::string(src->short_name) + "IF " : "- ";
            iec_bits += src ? std::string(src->short_name) + "IE " : "- ";
            if (src) impl |= static_cast<std::uint16_t>(1u << b);
        }
        bit_tables_.push_back(ifs_bits);
        const char* ifs_tbl = bit_tables_.back().c_str();
        bit_tables_.push_back(iec_bits);
        const char* iec_tbl = bit_tables_.back().c_str();
        static const char* ifs_names[] = {"IFS0", "IFS1", "IFS2", "IFS3", "IFS4", "IFS5"};
        static const char* iec_names[] = {"IEC0", "IEC1", "IEC2", "IEC3", "IEC4", "IEC5"};
        ifs_[w] = &sfrs.declare({ifs_names[w], static_cast<std::uint16_t>(SFR_IFS0 + 2 * w), 0, ifs_tbl, impl});
        iec_[w] = &sfrs.declare({iec_names[w], static_cast<std::uint16_t>(SFR_IEC0 + 2 * w), 0, iec_tbl, impl});
        ifs_[w]->on_write = on_flag_or_enable;
        iec_[w]->on_write = on_flag_or_enable;
    }
    // IPCx: 3-bit fields at 4*(n%4)+2..4*(n%4); every existing field resets to 4 (100b).
    static const std::uint16_t ipc_addr[] = {
#define EMU_IPC_ADDR_(name, addr) addr,
        PIC24_SFR_LIST(EMU_IPC_ADDR_)
#undef EMU_IPC_ADDR_
    };
    (void)ipc_addr;
    for (int w = 0; w < 32; ++w) {
        const std::uint16_t addr = static_cast<std::uint16_t>(SFR_IPC0 + 2 * w);
        const std::string name = fmt::format("IPC{}", w);
        if (SfrFile::name_of(addr) != name) continue;  // IPC13, 14, 17, 20 do not exist on this part
        std::string bits;
        std::uint16_t impl = 0, reset = 0;
        for (int f = 3; f >= 0; --f) {
            const IrqInfo* src = w * 4 + f < IRQ_COUNT_ ? by_irq_[w * 4 + f] : nullptr;
            bits += "- ";
            for (int b = 2; b >= 0; --b) bits += src ? fmt::format("{}IP{} ", src->short_name, b) : "- ";
            if (src) {
                impl |= static_cast<std::uint16_t>(7u << (4 * f));
                reset |= static_cast<std::uint16_t>(4u << (4 * f));
            }
        }
        bit_tables_.push_back(bits);
        bit_tables_.push_back(name);
        ipc_[w] = &sfrs.declare({bit_tables_.back().c_str(), addr, reset, bit_tables_[bit_tables_.size() - 2].c_str(), impl});
        ipc_[w]->on_write = on_change;
    }
    // INTCON1 (DS39940 Register 7-3): NSTDIS b15, MATHERR b4, ADDRERR b3, STKERR b2, OSCFAIL b1.
    intcon1_ = &sfrs.declare({"INTCON1", SFR_INTCON1, 0,
                              "NSTDIS - - - - - - - - - - MATHERR ADDRERR STKERR OSCFAIL -",
                              INTCON1_NSTDIS | INTCON1_MATHERR | INTCON1_ADDRERR | INTCON1_STKERR | INTCON1_OSCFAIL});
    // INTCON2: ALTIVT b15 (R/W), DISI b14 (read-only status), INTxEP b2:0 (edge polarity).
    intcon2_ = &sfrs.declare({"INTCON2", SFR_INTCON2, 0,
                              "ALTIVT DISI - - - - - - - - - - - INT2EP INT1EP INT0EP",
                              INTCON2_ALTIVT | INTCON2_INT0EP | INTCON2_INT1EP | INTCON2_INT2EP});
    // INTTREG: CPUIRQ b15, VHOLD b13, ILR<3:0> b11:8, VECNUM<6:0> b6:0 (read-only).
    auto& inttreg = sfrs.declare({"INTTREG", SFR_INTTREG, 0,
                                  "CPUIRQ - VHOLD - ILR3 ILR2 ILR1 ILR0 - VECNUM6 VECNUM5 VECNUM4 VECNUM3 VECNUM2 VECNUM1 VECNUM0",
                                  INTTREG_VHOLD, 0, INTTREG_VHOLD});
    inttreg.on_read = [this, &inttreg](const sc_core::sc_time&) {
        // VECNUM/ILR: the interrupt being serviced (VHOLD = 0 behaviour). That VECNUM equals
        // the IRQ number is UNCONFIRMED (pic24-sfr.md section 2); emu shows IRQ + 8 (the
        // vector number counts the 8 trap vectors first, FRM section 8 vector table).
        std::uint16_t v = inttreg.value & INTTREG_VHOLD;
        if (current_irq_ >= 0)
            v |= static_cast<std::uint16_t>(((current_irq_ + 8) & 0x7F) | ((current_level_ & 0xF) << 8));
        if (best_.priority > 0) v |= INTTREG_CPUIRQ;
        return v;
    };
}

const IrqInfo* Intc::info(int irq) const {
    return irq >= 0 && irq < static_cast<int>(by_irq_.size()) ? by_irq_[irq] : nullptr;
}

void Intc::raise(int irq, const sc_core::sc_time& t) {
    Sfr& ifs = *ifs_[irq / 16];
    const auto bit = static_cast<std::uint16_t>(1u << (irq % 16));
    // Already set (a polling driver never clears MI2CxIF / SPIxIF): IFS, and so pending_,
    // pending_since_, best_ and the request event, stay exactly as update() left them at the
    // last change of IFS, IEC or IPC (each of which calls update()): nothing to recompute.
    if (ifs.value & bit) return;
    ifs.value |= bit;
    update(t);
}

bool Intc::flag(int irq) const { return ifs_[irq / 16]->test(static_cast<std::uint16_t>(1u << (irq % 16))); }
bool Intc::enabled(int irq) const { return iec_[irq / 16]->test(static_cast<std::uint16_t>(1u << (irq % 16))); }
int Intc::priority(int irq) const {
    const Sfr* ipc = ipc_[irq / 4];
    return ipc ? (ipc->value >> (4 * (irq % 4))) & 7 : 0;
}

bool Intc::nesting_disabled() const { return intcon1_->test(INTCON1_NSTDIS); }
bool Intc::alternate_vectors() const { return intcon2_->test(INTCON2_ALTIVT); }
void Intc::set_disi_status(bool active) { intcon2_->set(INTCON2_DISI, active); }

bool Intc::any_enabled() const {
    for (const auto& s : sources_)
        if (enabled(s.irq) && priority(s.irq) > 0) return true;
    return false;
}

void Intc::update(const sc_core::sc_time& t) {
    Request best;
    for (int w = 0; w < 6; ++w) {
        std::uint16_t pending = ifs_[w]->value & iec_[w]->value;
        for (std::uint16_t fresh = pending & static_cast<std::uint16_t>(~pending_[w]); fresh;
             fresh &= static_cast<std::uint16_t>(fresh - 1))
            pending_since_[w * 16 + __builtin_ctz(fresh)] = t;
        pending_[w] = pending;
        while (pending) {
            const int b = __builtin_ctz(pending);
            pending &= static_cast<std::uint16_t>(pending - 1);
            const int irq = w * 16 + b;
            const int p = priority(irq);
            // Strictly greater: on a tie the lower IRQ, found first, keeps its natural priority.
            if (p > best.priority) best = {irq, p};
        }
    }
    const bool was = best_.priority > 0;
    best_ = best;
    if (!was && best_.priority > 0 && cpu_waiting_) {
        ++kernel_notifications;  // see context.hpp
        request_event_.notify(sc_core::SC_ZERO_TIME);
    }
}

void Intc::reset(const sc_core::sc_time& t) {
    current_irq_ = -1;
    current_level_ = 0;
    update(t);
}

}  // namespace emu::mcu
