#include "i2c_master.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "intc.hpp"
#include "models/core/i2c.hpp"
#include "pic24fj64gb004.h"
#include "pins.hpp"

namespace emu::mcu {

using sc_core::sc_time;

namespace {

// I2C1CON and I2C2CON share one layout (and so do the STAT registers): the I2C2 masks of the
// device header serve both modules.
constexpr std::uint16_t kEventBits = I2C2CON_SEN | I2C2CON_RSEN | I2C2CON_PEN | I2C2CON_RCEN | I2C2CON_ACKEN;
constexpr std::uint16_t kConWritable = 0xBFFF;  // every implemented bit (bit 14 is unimplemented)
// Slave-mode, 10-bit and SMBus bits: stored, not modelled, reported when changed (Notes).
// SCLREL only acts in slave mode (it releases a stretched SCL), and DISSLW only shapes the
// edges, which emu does not draw: in master mode at this level neither has an effect, so
// changing them (I2CxCON = I2CEN clears the reset SCLREL = 1) is not reported.
constexpr std::uint16_t kConUnmodelled = I2C2CON_STREN | I2C2CON_GCEN | I2C2CON_SMEN | I2C2CON_A10M | I2C2CON_IPMIEN;
constexpr std::uint16_t kStatClearOnly = I2C2STAT_IWCOL | I2C2STAT_I2COV | I2C2STAT_BCL;
constexpr std::uint16_t kStatUnmodelled =
    I2C2STAT_GCSTAT | I2C2STAT_ADD10 | I2C2STAT_D_A | I2C2STAT_R_W;

// Lengths of the master events in TBRG (research/pic24-facts.md item 3).
constexpr int kStartTbrg = 2;      // SDA low after 1 TBRG, SCL low after the 2nd (FAMILY)
constexpr int kRestartTbrg = 3;    // SDA high, SCL high, SDA low: Start condition at 2 TBRG (UNCONFIRMED)
constexpr int kStopTbrg = 3;       // SDA low, SCL high, SDA high: Stop condition at 3 TBRG (UNCONFIRMED)
constexpr int kAckTbrg = 2;        // SDA = ACKDT, one SCL clock (UNCONFIRMED)
constexpr int kReceiveTbrg = 16;   // 8 SCL clocks, each low + high = 2 TBRG (UNCONFIRMED)
constexpr int kTransmitTbrg = 18;  // 8 data clocks + the ACK clock (FAMILY: TRSTAT register text)

const char* reg_name(int module, const char* one, const char* two) { return module == 1 ? one : two; }

}  // namespace

const char* I2cMaster::op_name(Op op) {
    switch (op) {
        case Op::none: return "none";
        case Op::start: return "Start (SEN)";
        case Op::restart: return "Repeated Start (RSEN)";
        case Op::stop: return "Stop (PEN)";
        case Op::receive: return "receive (RCEN)";
        case Op::ack: return "ACK sequence (ACKEN)";
        case Op::transmit: return "transmit (I2CxTRN write)";
    }
    return "?";
}

static int checked_module(int module) {
    if (module != 1 && module != 2)
        throw std::invalid_argument(fmt::format("I2cMaster: module {} does not exist; the PIC24FJ64GB004 has I2C1 and I2C2", module));
    return module;
}

I2cMaster::I2cMaster(sc_core::sc_module_name name, Context& ctx, int module, const I2cPinout& pins)
    : sc_module(name), ctx_(ctx), module_(checked_module(module)), label_(fmt::format("I2C{}", module)),
      // I2C is not a PPS peripheral: I2C2 is on fixed pins SDA2 = RB2 (pin 23), SCL2 = RB3 (pin 24)
      // (pic24-sfr.md section 4; research item 3, FAMILY for the GB004).
      pins_(module == 2 ? I2cPinout{'B', 2, 'B', 3} : pins),
      irq_master_(module == 1 ? IRQ_MI2C1 : IRQ_MI2C2),
      irq_slave_(module == 1 ? IRQ_SI2C1 : IRQ_SI2C2),
      // Addresses from the device header ([GLD]); layouts pic24-sfr.md section 2.
      // I2CxRCV: received byte, read-only (reset 0x0000).
      rcv_(ctx.sfrs.declare({reg_name(module, "I2C1RCV", "I2C2RCV"),
                             static_cast<std::uint16_t>(module == 1 ? SFR_I2C1RCV : SFR_I2C2RCV), 0,
                             "- - - - - - - - RCV7 RCV6 RCV5 RCV4 RCV3 RCV2 RCV1 RCV0", 0})),
      // I2CxTRN: byte to transmit; resets to 0x00FF (register map recollection, UNCONFIRMED).
      trn_(ctx.sfrs.declare({reg_name(module, "I2C1TRN", "I2C2TRN"),
                             static_cast<std::uint16_t>(module == 1 ? SFR_I2C1TRN : SFR_I2C2TRN), 0x00FF,
                             "- - - - - - - - TRN7 TRN6 TRN5 TRN4 TRN3 TRN2 TRN1 TRN0", 0x00FF})),
      // I2CxBRG: 9 bits (UNCONFIRMED width for the GB004; the table values all fit in 8).
      brg_(ctx.sfrs.declare({reg_name(module, "I2C1BRG", "I2C2BRG"),
                             static_cast<std::uint16_t>(module == 1 ? SFR_I2C1BRG : SFR_I2C2BRG), 0,
                             "- - - - - - - BRG8 BRG7 BRG6 BRG5 BRG4 BRG3 BRG2 BRG1 BRG0", 0x01FF})),
      // I2CxCON (pic24-sfr.md section 2, CONFIRMED by the GB002 header). Reset 0x1000: SCLREL
      // resets to 1 (FRM register table recollection, UNCONFIRMED).
      con_(ctx.sfrs.declare({reg_name(module, "I2C1CON", "I2C2CON"),
                             static_cast<std::uint16_t>(module == 1 ? SFR_I2C1CON : SFR_I2C2CON), 0x1000,
                             "I2CEN - I2CSIDL SCLREL IPMIEN A10M DISSLW SMEN GCEN STREN ACKDT ACKEN RCEN PEN RSEN SEN",
                             kConWritable, 0, kConUnmodelled})),
      // I2CxSTAT (pic24-sfr.md section 2). IWCOL, I2COV, BCL are R/C; the rest read-only.
      stat_(ctx.sfrs.declare({reg_name(module, "I2C1STAT", "I2C2STAT"),
                              static_cast<std::uint16_t>(module == 1 ? SFR_I2C1STAT : SFR_I2C2STAT), 0,
                              "ACKSTAT TRSTAT - - - BCL GCSTAT ADD10 IWCOL I2COV D_A P S R_W RBF TBF", 0,
                              kStatClearOnly, kStatUnmodelled})),
      // I2CxADD / I2CxMSK: slave address and mask, 10 bits, not modelled.
      add_(ctx.sfrs.declare({reg_name(module, "I2C1ADD", "I2C2ADD"),
                             static_cast<std::uint16_t>(module == 1 ? SFR_I2C1ADD : SFR_I2C2ADD), 0,
                             "- - - - - - ADD9 ADD8 ADD7 ADD6 ADD5 ADD4 ADD3 ADD2 ADD1 ADD0", 0x03FF, 0, 0x03FF})),
      msk_(ctx.sfrs.declare({reg_name(module, "I2C1MSK", "I2C2MSK"),
                             static_cast<std::uint16_t>(module == 1 ? SFR_I2C1MSK : SFR_I2C2MSK), 0,
                             "- - - - - - AMSK9 AMSK8 AMSK7 AMSK6 AMSK5 AMSK4 AMSK3 AMSK2 AMSK1 AMSK0", 0x03FF, 0,
                             0x03FF})) {
    (void)irq_slave_;
    rcv_.on_read = [this](const sc_time& t) {
        advance(t);
        stat_.value &= static_cast<std::uint16_t>(~I2C2STAT_RBF);  // reading I2CxRCV empties the buffer
        return rcv_.value;
    };
    // advance() with no step due does nothing (the loop runs no step, nothing is scheduled):
    // the polls of SEN/RCEN/ACKEN/PEN/TRSTAT test that inline first.
    con_.on_read = [this](const sc_time& t) {
        if (step_due(t)) advance(t);
        return con_.value;
    };
    stat_.on_read = [this](const sc_time& t) {
        if (step_due(t)) advance(t);
        return stat_.value;
    };
    con_.on_write = [this](std::uint16_t old, std::uint16_t mask, const sc_time& t) { con_written(old, mask, t); };
    trn_.on_write = [this](std::uint16_t old, std::uint16_t, const sc_time& t) { trn_written(old, t); };
    stat_.on_write = [this](std::uint16_t old, std::uint16_t mask, const sc_time& t) {
        // The file applied the write to the state of the last processed step; steps due
        // before t (an I2COV from a receive that ended) happen first, then the write. A
        // written 1 to an R/C bit that was 0 is taken as 0 (writing 1 never sets it).
        const std::uint16_t stored = stat_.value;
        stat_.value = old;
        advance(t);
        const std::uint16_t cleared = mask & kStatClearOnly & static_cast<std::uint16_t>(~(stored & old));
        stat_.value &= static_cast<std::uint16_t>(~cleared);
    };
    brg_.on_write = [this](std::uint16_t old, std::uint16_t, const sc_time& t) {
        if (enabled() && brg_.value != old) check_brg(t);
    };
    SC_METHOD(on_event);
    sensitive << ev_;
    dont_initialize();
    ctx_.cpu_stepped.push_back(this);
}

// ---- timing ---------------------------------------------------------------------------------

sc_time I2cMaster::tbrg() const {
    // Fscl = Fcy / (I2CxBRG + 1 + Fcy/10 MHz) (DS39940 Equation 16-1; research item 3, FAMILY):
    // a bit lasts (I2CxBRG + 1) Tcy plus a fixed 100 ns, TBRG is half of it. Worked in whole
    // picoseconds so that 2 TBRG is exactly one bit.
    // Cached by what it depends on (I2CxBRG, Fcy): it is asked at every master event, and the
    // rounding and sc_time construction cost more than the event's own bookkeeping.
    const std::uint16_t brg_bits = brg_.value & 0x01FF;
    const double fcy_hz = ctx_.clock.fcy_hz();
    if (!tbrg_cache_.valid || tbrg_cache_.brg != brg_bits || tbrg_cache_.fcy_hz != fcy_hz) {
        const double brg = brg_bits;
        const auto ps = static_cast<std::uint64_t>(std::llround((brg + 1.0) * 0.5e12 / fcy_hz)) + 50000u;
        tbrg_cache_ = {true, brg_bits, fcy_hz, sc_time::from_value(ps)};
    }
    return tbrg_cache_.tbrg;
}

sc_time I2cMaster::bit_time() const { return tbrg() * 2.0; }

void I2cMaster::check_brg(const sc_time& t) {
    const std::uint16_t brg = brg_.value & 0x01FF;
    if (brg >= 2) return;
    ctx_.diag.warning(t, label_, "brg-invalid",
                      fmt::format("{} = {}: I2CxBRG must not be less than 2 (PIC24F datasheet I2C baud rate note; "
                                  "research/pic24-facts.md item 3). emu clocks the bus by the formula anyway "
                                  "({:.0f} kHz); for 400 kHz at Fcy 4 MHz use 9, for 100 kHz use 39",
                                  brg_.spec.name, brg, 1e-3 / bit_time().to_seconds()));
}

// ---- state machine --------------------------------------------------------------------------

bool I2cMaster::enabled() const { return con_.value & I2C2CON_I2CEN; }

bool I2cMaster::clock_running() const {
    // Sleep stops Fcy; Idle stops the module only with I2CSIDL (FRM, Power-Saving Features).
    switch (ctx_.power) {
        case PowerMode::run: return true;
        case PowerMode::idle: return !(con_.value & I2C2CON_I2CSIDL);
        case PowerMode::sleep: return false;
    }
    return true;
}

bool I2cMaster::owns_sfr(std::uint16_t a) const {
    return a == rcv_.spec.address || a == trn_.spec.address || a == brg_.spec.address || a == con_.spec.address ||
           a == stat_.spec.address || a == add_.spec.address || a == msk_.spec.address;
}

void I2cMaster::on_event() { advance(sc_core::sc_time_stamp()); }

void I2cMaster::advance(const sc_time& t) {
    // The CPU runs ahead of the kernel: a register access at t may come before the kernel has
    // run the event of a step due at or before t. Steps happen here, in order, at their own
    // times, whichever of the event or the access comes first.
    if (frozen_) return;
    bool stepped = false;
    if (stalled_ && check_at_ <= t) {
        // Re-sampling SCL each SCL period while a target holds it: nothing changes until the
        // hold ends (Notes).
        const std::uint64_t per = bit_time().value();
        const std::uint64_t n = (t - check_at_).value() / per + 1;
        const sc_time stall_left = stall_to_ - check_at_;
        if (stall_left.value() / per < n) stalled_ = false;
        else check_at_ += sc_time::from_value(per * n);
        stepped = true;
    }
    while (op_ != Op::none) {
        if (mid_pending_) {
            if (mid_at_ > t) break;
            mid_pending_ = false;
            midpoint(mid_at_);
        } else {
            if (done_at_ > t) break;
            complete(done_at_);
        }
        stepped = true;
    }
    if (stepped) schedule();
}

void I2cMaster::set_kernel_steps(bool on) {
    kernel_steps_ = on;
    if (on) schedule();
    else ev_.cancel();
}

void I2cMaster::schedule() {
    if (!kernel_steps_) return;  // the CPU runs the steps (CpuStepped)
    if (frozen_ || op_ == Op::none) {
        ev_.cancel();
        return;
    }
    // One kernel event per master event, at its end. The midpoint step (Start's SDA edge, TBF
    // clearing) needs none: advance() runs it first, at its own time, whenever the end event or
    // a register read comes, and targets get that time with the call. Halves I2C event cost.
    notify_at(ev_, next_step());
}

void I2cMaster::begin(Op op, const sc_time& t) {
    const sc_time tb = tbrg();
    op_ = op;
    mid_pending_ = false;
    collide_ = swallow_ = stalled_ = false;
    if (frozen_) frozen_at_ = t;  // no event was in progress; this one waits for the clock
    switch (op) {
        case Op::start:
            mid_pending_ = true;
            mid_at_ = t + tb;  // Start condition: SDA falls while SCL is high
            done_at_ = t + tb * static_cast<double>(kStartTbrg);
            break;
        case Op::restart:
            mid_pending_ = true;
            mid_at_ = t + tb * 2.0;
            done_at_ = t + tb * static_cast<double>(kRestartTbrg);
            break;
        case Op::stop: done_at_ = t + tb * static_cast<double>(kStopTbrg); break;
        case Op::receive: done_at_ = t + tb * static_cast<double>(kReceiveTbrg); break;
        case Op::ack: done_at_ = t + tb * static_cast<double>(kAckTbrg); break;
        case Op::transmit:
            // TBF = 1 from the write until the 8th bit has shifted out; TRSTAT = 1 until the
            // end of the target's ACK (research item 3).
            tx_byte_ = static_cast<std::uint8_t>(trn_.value & 0xFF);
            stat_.value |= I2C2STAT_TBF | I2C2STAT_TRSTAT;
            mid_pending_ = true;
            mid_at_ = t + tb * 16.0;
            done_at_ = t + tb * static_cast<double>(kTransmitTbrg);
            break;
        case Op::none: break;
    }
    if (I2cBus* b = bus(t); b && b->line_faults()) wire_faults(op, t, *b);
    trace_op(op, t);
    schedule();
}

void I2cMaster::wire_faults(Op op, const sc_time& t, I2cBus& b) {
    const sc_time tb = tbrg();
    const bool nack = op == Op::ack && (con_.value & I2C2CON_ACKDT);
    auto collide_at = [&](const sc_time& at) {
        collide_ = true;
        mid_pending_ = false;
        done_at_ = at;
    };
    if (b.sda_held(t, "")) {
        // The master drives nothing the wire can show: a Start/Stop needs SDA high first, a
        // transmitted 1 or a NACK lets SDA float high and samples it low (Notes, BCL).
        swallow_ = true;
        int first_one = -1;
        for (int i = 7; i >= 0 && op == Op::transmit; --i)
            if (tx_byte_ & (1u << i)) {
                first_one = 7 - i;
                break;
            }
        const bool collides =
            op == Op::start || op == Op::restart || op == Op::stop || nack || first_one >= 0;
        if (collides) {
            // A transmit samples its bit n at the end of clock n's high half: (2n + 2) TBRG in.
            collide_at(op == Op::transmit ? t + tb * static_cast<double>(2 * first_one + 2) : t + tb);
            b.sda_held(t, fmt::format("{} met SDA held low: bus collision (BCL)", op_name(op)));
        } else {
            b.sda_held(t, fmt::format("{} under SDA held low: nothing reaches the targets", op_name(op)));
        }
        return;
    }
    if ((op == Op::start || op == Op::restart) && b.scl_held(t)) {
        // "SCL sampled low before SDA is asserted low": a collision (FRM, bus collision during
        // a Start condition).
        swallow_ = true;
        collide_at(t + tb);
        sc_time from, to;
        b.scl_hold(t, t + tb, from, to, fmt::format("{} met SCL held low: bus collision (BCL)", op_name(op)));
        return;
    }
    sc_time from, to;
    if (op == Op::transmit || op == Op::receive) {
        // A stretching target holds SCL low at the byte's first clock (UM10204 3.1.9).
        const sc_time extra = b.stretch(t, fmt::format("{} stretched", op_name(op)));
        if (extra > sc_core::SC_ZERO_TIME) stall(t, t + extra);
    }
    if (b.scl_hold(t, done_at_, from, to, fmt::format("{} paused: SCL held low", op_name(op)))) stall(from, to);
}

void I2cMaster::stall(const sc_time& from, const sc_time& to) {
    // The event's steps at or after `from` wait for SCL (Notes: the BRG does not count).
    const bool forever = to == sc_core::sc_max_time();
    const sc_time d = forever ? sc_time() : to - from;
    auto shift = [&](sc_time& at) {
        if (at < from) return;
        at = forever ? sc_core::sc_max_time() : at + d;
    };
    if (mid_pending_) shift(mid_at_);
    shift(done_at_);
    if (stalled_) {  // a stretch, then a hold: one pause to the later end
        if (to > stall_to_) stall_to_ = to;
        return;
    }
    stalled_ = true;
    check_at_ = from;
    stall_to_ = to;
}

void I2cMaster::midpoint(const sc_time& t) {
    switch (op_) {
        case Op::start:
        case Op::restart:
            // The module's bus logic sees the Start: S = 1, P = 0 (research item 3, FAMILY).
            stat_.value |= I2C2STAT_S;
            stat_.value &= static_cast<std::uint16_t>(~I2C2STAT_P);
            if (auto* b = bus(t)) b->start(t);
            expect_address_ = true;
            break;
        case Op::transmit: stat_.value &= static_cast<std::uint16_t>(~I2C2STAT_TBF); break;
        default: break;
    }
}

void I2cMaster::complete(const sc_time& t) {
    const Op op = op_;
    I2cBus* b = swallow_ ? nullptr : bus(t);  // a held SDA: the targets see nothing
    if (collide_) {
        // Bus collision: the event is aborted, its bit cleared, TBF/TRSTAT cleared, BCL set,
        // MI2CxIF (Notes). The Start did not happen: S stays as it was.
        con_.value &= static_cast<std::uint16_t>(~kEventBits);
        stat_.value &= static_cast<std::uint16_t>(~(I2C2STAT_TBF | I2C2STAT_TRSTAT));
        stat_.value |= I2C2STAT_BCL;
        expect_address_ = false;
        op_ = Op::none;
        collide_ = swallow_ = stalled_ = false;
        mid_pending_ = false;
        trace_op(Op::none, t);
        ctx_.intc.raise(irq_master_, t);
        return;
    }
    switch (op) {
        case Op::start: con_.value &= static_cast<std::uint16_t>(~I2C2CON_SEN); break;
        case Op::restart: con_.value &= static_cast<std::uint16_t>(~I2C2CON_RSEN); break;
        case Op::stop:
            if (b) b->stop(t);
            stat_.value |= I2C2STAT_P;
            stat_.value &= static_cast<std::uint16_t>(~I2C2STAT_S);
            expect_address_ = false;
            con_.value &= static_cast<std::uint16_t>(~I2C2CON_PEN);
            break;
        case Op::receive: {
            // The target drives the byte; it is in the shift register after the 8th clock.
            // Nobody drives SDA: pull-up, all 1s; a target holding it low: all 0s.
            std::uint8_t byte = swallow_ ? 0x00 : b ? b->read(t) : 0xFF;
            if (b && b->flip_faults()) byte = b->flip(byte, false, t);
            if (stat_.value & I2C2STAT_RBF) {
                // I2COV: the previous byte was not read; the new one is not transferred to
                // I2CxRCV (research item 3, FAMILY). The interrupt still happens.
                stat_.value |= I2C2STAT_I2COV;
                ctx_.diag.warning(t, label_, "i2cov",
                                  fmt::format("{}: byte 0x{:02X} received while {} still held an unread byte "
                                              "(RBF = 1): I2COV set, the new byte is lost. Read {} after each "
                                              "receive",
                                              label_, byte, rcv_.spec.name, rcv_.spec.name));
            } else {
                rcv_.value = byte;
                stat_.value |= I2C2STAT_RBF;
            }
            con_.value &= static_cast<std::uint16_t>(~I2C2CON_RCEN);
            break;
        }
        case Op::ack:
            // ACKDT = 0 sends ACK, 1 sends NACK (FRM register text).
            if (b) b->master_ack(!(con_.value & I2C2CON_ACKDT), t);
            con_.value &= static_cast<std::uint16_t>(~I2C2CON_ACKEN);
            break;
        case Op::transmit: {
            // The target's ACK is sampled on the 9th clock: ACKSTAT (1 = NACK), TRSTAT clears.
            bool ack = swallow_;  // SDA held low reads as ACK
            if (b && b->flip_faults()) tx_byte_ = b->flip(tx_byte_, true, t);
            if (expect_address_) {
                // The first byte after (Repeated) Start is the 7-bit address and R/W.
                // 10-bit addressing (two address bytes) is not modelled.
                if (b) ack = b->address(static_cast<std::uint8_t>(tx_byte_ >> 1), tx_byte_ & 1, t);
                if (ctx_.trace.enabled()) {  // trace.json: the transaction's address and direction
                    ctx_.trace.arg(label_ + ".event", "address", fmt::format("0x{:02X}", tx_byte_ >> 1));
                    ctx_.trace.arg(label_ + ".event", "read", tx_byte_ & 1);
                }
            } else if (b) {
                ack = b->write(tx_byte_, t);
            }
            expect_address_ = false;
            stat_.set(I2C2STAT_ACKSTAT, !ack);
            stat_.value &= static_cast<std::uint16_t>(~(I2C2STAT_TRSTAT | I2C2STAT_TBF));
            break;
        }
        case Op::none: return;
    }
    op_ = Op::none;
    mid_pending_ = false;
    swallow_ = stalled_ = false;
    trace_op(Op::none, t);
    // MI2CxIF at the end of every master event (research item 3).
    ctx_.intc.raise(irq_master_, t);
}

// ---- register writes ------------------------------------------------------------------------

void I2cMaster::con_written(std::uint16_t old, std::uint16_t mask, const sc_time& t) {
    // Redo the write on the state at t (steps due before t first, e.g. SEN clearing).
    const std::uint16_t stored = con_.value;
    con_.value = old;
    advance(t);
    const std::uint16_t before = con_.value;
    const std::uint16_t w = mask & kConWritable;
    con_.value = static_cast<std::uint16_t>((before & ~w) | (stored & w));
    const std::uint16_t req = con_.value & ~before & kEventBits;

    if ((con_.value ^ before) & I2C2CON_I2CEN) {
        if (con_.value & I2C2CON_I2CEN)
            enable(t);
        else
            disable(t);
    }
    // The bit of the event in progress stays set until the event ends: software cannot abort
    // it by writing 0 (UNCONFIRMED; the FRM only says the bits are cleared by hardware).
    std::uint16_t held = 0;
    switch (op_) {
        case Op::start: held = I2C2CON_SEN; break;
        case Op::restart: held = I2C2CON_RSEN; break;
        case Op::stop: held = I2C2CON_PEN; break;
        case Op::receive: held = I2C2CON_RCEN; break;
        case Op::ack: held = I2C2CON_ACKEN; break;
        default: break;
    }
    con_.value |= held;

    if (!req) return;
    // Built only when a finding is reported: this runs at every Start/Stop.
    auto names = [&] { return con_.spec.name + std::string(".") + con_.bit_names(req); };
    if (!enabled()) {
        con_.value &= static_cast<std::uint16_t>(~req);
        ctx_.diag.warning(t, label_, "disabled",
                          fmt::format("{} set while I2CEN = 0: the module is off, nothing happens on the bus. "
                                      "Set I2CEN first",
                                      names()));
        return;
    }
    if (op_ != Op::none) {
        // Writes to the low five I2CxCON bits are ignored while a master event is in progress
        // (FRM: no queuing; research item 3, FAMILY).
        con_.value &= static_cast<std::uint16_t>(~req);
        ctx_.diag.warning(t, label_, "event-ignored",
                          fmt::format("{} set while the {} of {} is still in progress (until {}): ignored by the "
                                      "hardware. Wait for the event bit to clear, TRSTAT = 0, or MI2C{}IF",
                                      names(), op_name(op_), label_, format_time(done_at_), module_));
        return;
    }
    if (req & (req - 1)) {
        con_.value &= static_cast<std::uint16_t>(~req);
        ctx_.diag.warning(t, label_, "event-ignored",
                          fmt::format("{} set in one write: the master runs one event at a time; emu ignores "
                                      "all of them (what the silicon does is undefined)",
                                      names()));
        return;
    }
    const Op op = req == I2C2CON_SEN    ? Op::start
                  : req == I2C2CON_RSEN ? Op::restart
                  : req == I2C2CON_PEN  ? Op::stop
                  : req == I2C2CON_RCEN ? Op::receive
                                        : Op::ack;
    begin(op, t);
}

void I2cMaster::trn_written(std::uint16_t old, const sc_time& t) {
    advance(t);
    if (!enabled()) {
        ctx_.diag.warning(t, label_, "disabled",
                          fmt::format("{} written while I2CEN = 0: the module is off, nothing is transmitted",
                                      trn_.spec.name));
        return;
    }
    if (op_ != Op::none) {
        // IWCOL: I2CxTRN written while a Start, Repeated Start, Stop, receive, ACK or transmit
        // is in progress; the write does not occur (research item 3, FAMILY; the ACK case is
        // UNCONFIRMED).
        const std::uint16_t lost = trn_.value & 0xFF;
        trn_.value = old;
        stat_.value |= I2C2STAT_IWCOL;
        ctx_.diag.warning(t, label_, "iwcol",
                          fmt::format("{} = 0x{:02X} written while the {} of {} is in progress (until {}): "
                                      "write collision, IWCOL set, the byte is lost. Wait for TRSTAT = 0 / the "
                                      "event bit to clear / MI2C{}IF before writing {}",
                                      trn_.spec.name, lost, op_name(op_), label_, format_time(done_at_), module_,
                                      trn_.spec.name));
        return;
    }
    begin(Op::transmit, t);
}

// ---- enable, pins, bus ----------------------------------------------------------------------

void I2cMaster::enable(const sc_time& t) {
    if (ctx_.pins && !pins_claimed_) {
        ctx_.pins->claim(pins_.sda_port, pins_.sda_bit, label_, t);
        ctx_.pins->claim(pins_.scl_port, pins_.scl_bit, label_, t);
        pins_claimed_ = true;
    }
    bus_looked_up_ = false;  // the board may have attached the bus since the last time
    bus(t);
    check_brg(t);
}

void I2cMaster::disable(const sc_time& t) {
    if (op_ != Op::none)
        ctx_.diag.warning(t, label_, "disabled-busy",
                          fmt::format("I2CEN cleared during the {} of {}: the event is abandoned on the wire",
                                      op_name(op_), label_));
    else if (stat_.value & I2C2STAT_S)
        ctx_.diag.warning(t, label_, "disabled-busy",
                          fmt::format("I2CEN cleared with a transaction open on {} (no Stop since the Start): "
                                      "the targets are left addressed",
                                      label_));
    op_ = Op::none;
    mid_pending_ = false;
    expect_address_ = false;
    collide_ = swallow_ = stalled_ = false;
    ev_.cancel();
    con_.value &= static_cast<std::uint16_t>(~kEventBits);
    stat_.value &= static_cast<std::uint16_t>(~(I2C2STAT_S | I2C2STAT_P | I2C2STAT_TBF | I2C2STAT_TRSTAT));
    if (ctx_.pins && pins_claimed_) {
        ctx_.pins->release(pins_.sda_port, pins_.sda_bit, t);
        ctx_.pins->release(pins_.scl_port, pins_.scl_bit, t);
    }
    pins_claimed_ = false;
    trace_op(Op::none, t);
}

I2cBus* I2cMaster::bus(const sc_time& t) {
    if (!bus_looked_up_) {
        bus_looked_up_ = true;
        // The board hangs the I2cBus on the SDA net.
        Net* sda = ctx_.pins ? ctx_.pins->net(pins_.sda_port, pins_.sda_bit) : nullptr;
        bus_ = sda ? sda->find<I2cBus>() : nullptr;
        if (!bus_ && !no_bus_reported_) {
            no_bus_reported_ = true;
            ctx_.diag.warning(t, label_, "no-bus",
                              fmt::format("{} enabled but SDA pin R{}{} reaches no I2C bus{}: every address is "
                                          "NACKed and reads return 0xFF. Wire the bus in the board file",
                                          label_, pins_.sda_port, pins_.sda_bit, sda ? "" : " (pin not connected)"));
        }
    }
    return bus_;
}

void I2cMaster::trace_op_value(Op op, const sc_time& t) {
    ctx_.trace.value(label_ + ".event", static_cast<int>(op), 3, t);
}

// ---- reset and power ------------------------------------------------------------------------

void I2cMaster::reset(const sc_time& t) {
    // Registers are already at their reset values (I2CEN = 0).
    ev_.cancel();
    op_ = Op::none;
    mid_pending_ = false;
    expect_address_ = false;
    collide_ = swallow_ = stalled_ = false;
    frozen_ = false;
    if (ctx_.pins && pins_claimed_) {
        ctx_.pins->release(pins_.sda_port, pins_.sda_bit, t);
        ctx_.pins->release(pins_.scl_port, pins_.scl_bit, t);
    }
    pins_claimed_ = false;
    bus_looked_up_ = false;
}

void I2cMaster::power_changed(PowerMode m, const sc_time& t) {
    // ctx.power is already m.
    const bool run = clock_running();
    if (!run && !frozen_) {
        advance(t);  // what was due before the clock stopped
        frozen_ = true;
        frozen_at_ = t;
        ev_.cancel();
        const char* mode = m == PowerMode::sleep ? "Sleep" : "Idle";
        if (op_ != Op::none)
            ctx_.diag.warning(t, label_, "clock-stopped-busy",
                              fmt::format("{} entered with the {} of {} in progress: the module's clock stops "
                                          "(DS39940: I2C in {}); emu resumes the event after wake-up. Wait for "
                                          "the bus event to finish before SLEEP/IDLE",
                                          mode, op_name(op_), label_, mode));
    } else if (run && frozen_) {
        frozen_ = false;
        const sc_time stopped = t - frozen_at_;
        mid_at_ += stopped;
        done_at_ += stopped;
        schedule();
        advance(t);
    }
}

}  // namespace emu::mcu
