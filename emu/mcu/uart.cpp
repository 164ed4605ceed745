#include "uart.hpp"

#include <fmt/format.h>

#include "intc.hpp"
#include "pins.hpp"
#include "pic24fj64gb004.h"

namespace emu::mcu {

using sc_core::sc_time;

namespace {

// U1 and U2 share one bit layout ([H]); the U1 masks serve both.
constexpr std::uint16_t MODE_UARTEN = U1MODE_UARTEN, MODE_USIDL = U1MODE_USIDL, MODE_IREN = U1MODE_IREN,
                        MODE_RTSMD = U1MODE_RTSMD, MODE_UEN = U1MODE_UEN_MASK, MODE_WAKE = U1MODE_WAKE,
                        MODE_LPBACK = U1MODE_LPBACK, MODE_ABAUD = U1MODE_ABAUD, MODE_RXINV = U1MODE_RXINV,
                        MODE_BRGH = U1MODE_BRGH, MODE_PDSEL = U1MODE_PDSEL_MASK, MODE_STSEL = U1MODE_STSEL;
constexpr std::uint16_t STA_UTXISEL1 = U1STA_UTXISEL1, STA_UTXINV = U1STA_UTXINV, STA_UTXISEL0 = U1STA_UTXISEL0,
                        STA_UTXBRK = U1STA_UTXBRK, STA_UTXEN = U1STA_UTXEN, STA_UTXBF = U1STA_UTXBF,
                        STA_TRMT = U1STA_TRMT, STA_URXISEL = U1STA_URXISEL_MASK, STA_ADDEN = U1STA_ADDEN,
                        STA_RIDLE = U1STA_RIDLE, STA_PERR = U1STA_PERR, STA_FERR = U1STA_FERR,
                        STA_OERR = U1STA_OERR, STA_URXDA = U1STA_URXDA;

struct Names {
    const char *mode, *sta, *txreg, *rxreg, *brg;
    std::uint16_t a_mode, a_sta, a_txreg, a_rxreg, a_brg;
};
const Names& names(int module) {
    static const Names n1{"U1MODE", "U1STA", "U1TXREG", "U1RXREG", "U1BRG",
                          SFR_U1MODE, SFR_U1STA, SFR_U1TXREG, SFR_U1RXREG, SFR_U1BRG};
    static const Names n2{"U2MODE", "U2STA", "U2TXREG", "U2RXREG", "U2BRG",
                          SFR_U2MODE, SFR_U2STA, SFR_U2TXREG, SFR_U2RXREG, SFR_U2BRG};
    return module == 2 ? n2 : n1;
}

int check_module(int m) {
    if (m != 1 && m != 2) throw std::invalid_argument(fmt::format("Uart: module {} does not exist (1 or 2)", m));
    return m;
}

// Bit tables, MSB first (pic24-sfr.md section 2, [H]); access types from DS39881E p.164.
constexpr const char* mode_bits =
    "UARTEN - USIDL IREN RTSMD - UEN1 UEN0 WAKE LPBACK ABAUD RXINV BRGH PDSEL1 PDSEL0 STSEL";
constexpr const char* sta_bits =
    "UTXISEL1 UTXINV UTXISEL0 - UTXBRK UTXEN UTXBF TRMT URXISEL1 URXISEL0 ADDEN RIDLE PERR FERR OERR URXDA";
constexpr const char* txreg_bits = "- - - - - - - UTX8 UTX7 UTX6 UTX5 UTX4 UTX3 UTX2 UTX1 UTX0";
constexpr const char* rxreg_bits = "- - - - - - - URX8 URX7 URX6 URX5 URX4 URX3 URX2 URX1 URX0";

}  // namespace

Uart::Uart(sc_core::sc_module_name name, Context& ctx, int module)
    : sc_module(name), ctx_(ctx), module_(check_module(module)), src_(fmt::format("U{}", module)),
      irq_rx_(module == 1 ? IRQ_U1RX : IRQ_U2RX), irq_tx_(module == 1 ? IRQ_U1TX : IRQ_U2TX),
      irq_er_(module == 1 ? IRQ_U1ER : IRQ_U2ER), pps_tx_(module == 1 ? PPS_OUT_U1TX : PPS_OUT_U2TX),
      // UxMODE: all implemented bits R/W, reset 0 (DS39881E Register 17-1, FAMILY). Not modelled:
      // IREN, RTSMD, UEN<1:0>, LPBACK, ABAUD. WAKE is modelled (uart_frame_start).
      mode_(ctx.sfrs.declare({names(module).mode, names(module).a_mode, 0, mode_bits,
                              static_cast<std::uint16_t>(MODE_UARTEN | MODE_USIDL | MODE_IREN | MODE_RTSMD | MODE_UEN |
                                                         MODE_WAKE | MODE_LPBACK | MODE_ABAUD | MODE_RXINV | MODE_BRGH |
                                                         MODE_PDSEL | MODE_STSEL),
                              0,
                              static_cast<std::uint16_t>(MODE_IREN | MODE_RTSMD | MODE_UEN | MODE_LPBACK | MODE_ABAUD)})),
      // UxSTA: reset TRMT = 1, RIDLE = 1 (0x0110); OERR R/C; UTXBF, TRMT, RIDLE, PERR, FERR,
      // URXDA read-only; UTXBRK R/W, hardware-cleared (DS39881E p.164). ADDEN not modelled.
      sta_(ctx.sfrs.declare({names(module).sta, names(module).a_sta, static_cast<std::uint16_t>(STA_TRMT | STA_RIDLE),
                             sta_bits,
                             static_cast<std::uint16_t>(STA_UTXISEL1 | STA_UTXINV | STA_UTXISEL0 | STA_UTXBRK |
                                                        STA_UTXEN | STA_URXISEL | STA_ADDEN),
                             STA_OERR, STA_ADDEN})),
      // UxTXREG write-only, UxRXREG read-only, 9 data bits (pic24-sfr.md section 2).
      txreg_(ctx.sfrs.declare({names(module).txreg, names(module).a_txreg, 0, txreg_bits, 0x01FF})),
      rxreg_(ctx.sfrs.declare({names(module).rxreg, names(module).a_rxreg, 0, rxreg_bits, 0})),
      brg_(ctx.sfrs.declare({names(module).brg, names(module).a_brg, 0, nullptr, 0xFFFF})) {
    mode_.on_write = [this](std::uint16_t old, std::uint16_t, const sc_time& t) { on_mode_write(old, t); };
    sta_.on_write = [this](std::uint16_t old, std::uint16_t w, const sc_time& t) { on_sta_write(old, w, t); };
    sta_.on_read = [this](const sc_time& t) {
        sync_tx(t);
        bind_rx();
        return sta_.value;
    };
    brg_.on_write = [this](std::uint16_t, std::uint16_t, const sc_time& t) { on_brg_write(t); };
    txreg_.on_write = [this](std::uint16_t, std::uint16_t, const sc_time& t) { on_txreg_write(t); };
    // UxTXREG is write-only (W-x): a read returns 0 here (UNCONFIRMED what silicon returns).
    txreg_.on_read = [](const sc_time&) { return std::uint16_t{0}; };
    rxreg_.on_read = [this](const sc_time& t) { return on_rxreg_read(t); };

    // Follow the UxRX PPS selection as firmware writes it (RPINR18 U1RXR / RPINR19 U2RXR): chain
    // onto the Pins callback so the receiver moves even if firmware never touches a UART
    // register afterwards. Needs Pins declared first (as the platform and the harness do);
    // otherwise the selection is re-read lazily on UART register accesses.
    if (Sfr* rpinr = ctx.sfrs.find(module == 1 ? SFR_RPINR18 : SFR_RPINR19)) {
        auto prev = rpinr->on_write;
        rpinr->on_write = [this, prev](std::uint16_t old, std::uint16_t w, const sc_time& t) {
            if (prev) prev(old, w, t);
            bind_rx();
        };
    }

    SC_METHOD(tx_event);
    sensitive << tx_done_;
    dont_initialize();
    ctx_.cpu_stepped.push_back(this);
    SC_METHOD(wake_end);
    sensitive << wake_clear_;
    dont_initialize();
}

void Uart::wake_end() {
    // Hardware clears WAKE on the rising edge of UxRX that ends the wake-up character.
    mode_.value &= static_cast<std::uint16_t>(~MODE_WAKE);
}

// ---------------------------------------------------------------------------------------------
// Settings

bool Uart::enabled() const { return mode_.test(MODE_UARTEN); }
bool Uart::tx_enabled() const { return enabled() && sta_.test(STA_UTXEN); }
bool Uart::clock_running() const {
    switch (ctx_.power) {
        case PowerMode::run: return true;
        case PowerMode::idle: return !mode_.test(MODE_USIDL);
        case PowerMode::sleep: return false;  // Sleep stops Fcy, so the BRG
    }
    return true;
}
int Uart::tx_isel() const { return (sta_.test(STA_UTXISEL1) ? 2 : 0) | (sta_.test(STA_UTXISEL0) ? 1 : 0); }
int Uart::rx_isel() const { return (sta_.value & STA_URXISEL) >> U1STA_URXISEL_POS; }

sc_time Uart::bit_time() const {
    // DS39940D p.190: BRGH = 0: Fcy/(16 (BRG+1)); BRGH = 1: Fcy/(4 (BRG+1)). In Tcy units, so
    // 9615 baud at 4 MHz is exactly 104 us.
    // Asked for every character: computed again only when BRGH, UxBRG or Fosc changed.
    const bool brgh = mode_.test(MODE_BRGH);
    if (bit_cache_.valid && bit_cache_.brgh == brgh && bit_cache_.brg == brg_.value &&
        bit_cache_.fosc_hz == ctx_.clock.fosc_hz)
        return bit_cache_.bit;
    const double div = (brgh ? 4.0 : 16.0) * (static_cast<double>(brg_.value) + 1.0);
    bit_cache_ = {true, brgh, brg_.value, ctx_.clock.fosc_hz, ctx_.clock.tcy() * div};
    return bit_cache_.bit;
}

double Uart::baud() const { return 1.0 / bit_time().to_seconds(); }

emu::UartFormat Uart::format() const {
    emu::UartFormat f;
    f.baud = baud();
    // PDSEL: 00 8N, 01 8E, 10 8O, 11 9N (DS39881E Register 17-1, FAMILY).
    switch ((mode_.value & MODE_PDSEL) >> U1MODE_PDSEL_POS) {
        case 0: f.data_bits = 8; f.parity = 'N'; break;
        case 1: f.data_bits = 8; f.parity = 'E'; break;
        case 2: f.data_bits = 8; f.parity = 'O'; break;
        default: f.data_bits = 9; f.parity = 'N'; break;
    }
    f.stop_bits = mode_.test(MODE_STSEL) ? 2 : 1;
    f.inverted = mode_.test(MODE_RXINV);
    return f;
}

// ---------------------------------------------------------------------------------------------
// Register writes

void Uart::on_mode_write(std::uint16_t old, const sc_time& t) {
    sync_tx(t);
    bind_rx();
    const std::uint16_t now = mode_.value, changed = old ^ now;
    if ((changed & MODE_UARTEN) && !(now & MODE_UARTEN)) {
        if (tsr_busy_)
            ctx_.diag.info(t, src_, "tx-aborted", fmt::format("UARTEN cleared while a character was being sent: "
                                                              "the frame is cut off and not delivered"));
        tx_reset();
        rx_reset();
        mode_.value = now;
    }
    if ((changed & (MODE_BRGH | MODE_PDSEL | MODE_STSEL)) && tsr_busy_)
        ctx_.diag.info(t, src_, "format-change-mid-frame",
                       fmt::format("{} changed BRGH/PDSEL/STSEL while a character was being sent: emu finishes "
                                   "that frame with the old settings",
                                   mode_.spec.name));
    drive_idle(t);
    update_status();
    trace_fill(t);
}

void Uart::on_sta_write(std::uint16_t old, std::uint16_t written, const sc_time& t) {
    (void)written;
    bind_rx();
    const std::uint16_t now = sta_.value, changed = old ^ now;
    if ((changed & STA_UTXEN) && (now & STA_UTXEN)) {
        if (!enabled()) {
            sta_.value &= ~STA_UTXEN;
            ctx_.diag.warning(t, src_, "utxen-before-uarten",
                              fmt::format("{}.UTXEN set while {}.UARTEN = 0: the transmitter is not enabled (set "
                                          "UARTEN first, then UTXEN); emu clears UTXEN",
                                          sta_.spec.name, mode_.spec.name));
        } else if (tx_isel() != 3) {
            // Setting UTXEN raises UxTXIF (FRM transmit set-up, recollection: UNCONFIRMED).
            ctx_.intc.raise(irq_tx_, t);
        }
    }
    if ((changed & STA_UTXEN) && !(now & STA_UTXEN)) {
        sync_tx(t);
        if (tsr_busy_)
            ctx_.diag.info(t, src_, "tx-aborted",
                           "UTXEN cleared while a character was being sent: the pending transmission is aborted "
                           "and the buffer reset (DS39881E p.164); the frame is not delivered");
        tx_reset();
    } else {
        sync_tx(t);
    }
    if ((changed & (STA_UTXISEL1 | STA_UTXISEL0)) && tx_isel() == 3)
        report_once(warned_isel11_, t, "utxisel-reserved",
                    fmt::format("{}.UTXISEL<1:0> = 11 is reserved (DS39881E p.164): emu raises no transmit "
                                "interrupt in this mode",
                                sta_.spec.name));
    if ((old & STA_OERR) && !(now & STA_OERR)) {
        // Clearing OERR resets the receive buffer and the RSR (research notes item 4,
        // STILL-UNCONFIRMED); unread characters are lost.
        if (!rx_fifo_.empty() || rsr_full_)
            ctx_.diag.info(t, src_, "oerr-clear-drops",
                           fmt::format("clearing OERR empties the receive buffer: {} unread character(s) lost",
                                       rx_fifo_.size() + (rsr_full_ ? 1 : 0)));
        rx_fifo_.clear();
        rsr_full_ = false;
    }
    drive_idle(t);
    update_status();
    trace_fill(t);
}

void Uart::on_brg_write(const sc_time& t) {
    sync_tx(t);
    if (tsr_busy_)
        ctx_.diag.info(t, src_, "brg-change-mid-frame",
                       fmt::format("{} written while a character was being sent: emu finishes that frame at the "
                                   "old baud rate",
                                   brg_.spec.name));
}

void Uart::on_txreg_write(const sc_time& t) {
    sync_tx(t);
    bind_rx();
    const std::uint16_t data = txreg_.value & 0x01FF;
    if (!tx_enabled()) {
        ctx_.diag.warning(t, src_, "tx-disabled",
                          fmt::format("write 0x{:03X} to {} while {}: the character is lost (UTXEN = 0 keeps the "
                                      "transmit buffer reset)",
                                      data, txreg_.spec.name, enabled() ? "UTXEN = 0" : "UARTEN = 0"));
        return;
    }
    if (static_cast<int>(tx_fifo_.size()) >= tx_depth) {
        ctx_.diag.warning(t, src_, "tx-overflow",
                          fmt::format("write 0x{:03X} to {} while UTXBF = 1 (buffer full): the character is lost; "
                                      "poll UTXBF or use the transmit interrupt",
                                      data, txreg_.spec.name));
        return;
    }
    tx_fifo_.push_back(data);
    if (!tsr_busy_ && clock_running()) start_next(t);
    update_status();
    trace_fill(t);
}

std::uint16_t Uart::on_rxreg_read(const sc_time& t) {
    sync_tx(t);
    bind_rx();
    if (rx_fifo_.empty()) {
        ctx_.diag.info(t, src_, "rx-empty-read",
                       fmt::format("{} read with URXDA = 0: no character; it returns the last one again",
                                   rxreg_.spec.name));
        return rxreg_.value;
    }
    const RxChar c = rx_fifo_.front();
    rx_fifo_.pop_front();
    rxreg_.value = c.data;
    // A character waiting in the RSR moves in now, unless OERR stops transfers.
    if (rsr_full_ && !sta_.test(STA_OERR)) {
        rsr_full_ = false;
        rx_push(rsr_, t);
    }
    if (!rx_fifo_.empty()) rx_top_changed(t);
    update_status();
    trace_fill(t);
    return c.data;
}

// ---------------------------------------------------------------------------------------------
// Transmitter

void Uart::start_next(const sc_time& t) {
    const std::uint16_t data = tx_fifo_.front();
    tx_fifo_.pop_front();
    const emu::UartFormat fmt = format();
    emu::UartFrame f{};
    f.start = t;
    f.bit_time_s = bit_time().to_seconds();
    f.data_bits = fmt.data_bits;
    f.parity = fmt.parity;
    f.stop_bits = fmt.stop_bits;
    f.data = static_cast<std::uint16_t>(data & ((1u << fmt.data_bits) - 1));
    f.inverted = sta_.test(STA_UTXINV);
    if (sta_.test(STA_UTXBRK)) {
        // Sync Break: start bit, twelve 0 bits, stop bit (DS39881E p.164).
        f.is_break = true;
        f.data = 0;
        f.data_bits = 12;
        f.parity = 'N';
        f.stop_bits = 1;
    }
    tsr_line_ = nullptr;
    // The PPS output mapping is looked up again only when it changed (it runs per character).
    const std::uint64_t gen = ctx_.pins ? ctx_.pins->routing_generation() : 0;
    if (gen == 0 || gen != tx_gen_) {
        tx_net_ = ctx_.pins ? ctx_.pins->output_net(pps_tx_) : nullptr;
        tx_gen_ = gen;
    }
    Net* net = tx_net_;
    if (!net) {
        report_once(warned_unmapped_, t, "tx-unmapped",
                    fmt::format("{}TX is not mapped to any pin (no RPORx field = {}): what it sends reaches nothing; "
                                "map it with PPS before enabling the transmitter",
                                src_, pps_tx_));
    } else {
        tsr_line_ = net->find<emu::UartLine>();
        if (!tsr_line_ || !tsr_line_->has_receivers())
            report_once(warned_no_listener_, t, "tx-no-listener",
                        fmt::format("{}TX drives net {} but nothing there listens to UART frames", src_, net->name()));
    }
    tsr_frame_ = f;
    tsr_busy_ = true;
    // f.end() exactly (start + sc_time(duration_s())), the double-to-sc_time conversion done
    // once per frame length rather than per character.
    const int bits = 1 + f.data_bits + (f.parity == 'N' ? 0 : 1) + f.stop_bits;
    if (!frame_cache_.valid || frame_cache_.bit_time_s != f.bit_time_s || frame_cache_.bits != bits) {
        frame_cache_ = {true, f.bit_time_s, bits, sc_time(f.duration_s(), sc_core::SC_SEC)};
    }
    tsr_end_ = f.start + frame_cache_.duration;
    if (kernel_steps_) notify_at(tx_done_, tsr_end_);
    if (tsr_line_) tsr_line_->begin(f);
    // UTXISEL 00: a character moved to the TSR; 10: ... and the buffer is now empty.
    const int isel = tx_isel();
    if (isel == 0 || (isel == 2 && tx_fifo_.empty())) ctx_.intc.raise(irq_tx_, t);
}

void Uart::finish_frame() {
    const sc_time t = tsr_end_;
    const emu::UartFrame f = tsr_frame_;
    emu::UartLine* line = tsr_line_;
    tsr_busy_ = false;
    tsr_line_ = nullptr;
    if (f.is_break) sta_.value &= ~STA_UTXBRK;  // hardware-cleared at the end of the break
    if (line) line->deliver(f);
    if (!tx_fifo_.empty()) {
        if (clock_running()) start_next(t);
    } else if (tx_isel() == 1) {
        // UTXISEL 01: the last character has been shifted out.
        ctx_.intc.raise(irq_tx_, t);
    }
    update_status();
    trace_fill(t);
}

void Uart::sync_tx(const sc_time& t) {
    while (tsr_busy_ && tsr_end_ <= t) finish_frame();
}

void Uart::tx_event() { sync_tx(sc_core::sc_time_stamp()); }

void Uart::set_kernel_steps(bool on) {
    kernel_steps_ = on;
    if (on && tsr_busy_) notify_at(tx_done_, tsr_end_);
    else tx_done_.cancel();
}

void Uart::tx_reset() {
    tx_fifo_.clear();
    tsr_busy_ = false;
    tsr_line_ = nullptr;
    tx_done_.cancel();
}

void Uart::drive_idle(const sc_time& t) {
    // UTXEN = 1: the pin belongs to the UART and idles at mark (1), or 0 with UTXINV; UTXEN = 0:
    // the port controls it (DS39881E p.164).
    const int want = tx_enabled() ? (sta_.test(STA_UTXINV) ? 0 : 1) : -1;
    if (want == drive_state_ || !ctx_.pins) return;
    drive_state_ = want;
    ctx_.pins->peripheral_drive(pps_tx_, want < 0 ? Net::Drive::none : want ? Net::Drive::high : Net::Drive::low, t);
}

// ---------------------------------------------------------------------------------------------
// Receiver

void Uart::bind_rx() {
    // Asked at every UART register access: the PPS input mapping is read again only when it
    // changed (Pins::routing_generation).
    const std::uint64_t gen = ctx_.pins ? ctx_.pins->routing_generation() : 0;
    if (gen != 0 && gen == rx_gen_) return;
    rx_gen_ = gen;
    Net* n = ctx_.pins ? ctx_.pins->input_net(module_ == 1 ? PpsInput::U1RX : PpsInput::U2RX) : nullptr;
    if (n == rx_net_) return;
    if (rx_line_) rx_line_->remove_receiver(this);
    rx_net_ = n;
    rx_line_ = n ? &emu::UartLine::on(*n) : nullptr;
    if (rx_line_) rx_line_->add_receiver(this);
    rx_active_ = false;
}

void Uart::uart_frame_start(const emu::UartFrame& f) {
    if (!enabled()) return;
    if (!ctx_.pins || ctx_.pins->input_net(module_ == 1 ? PpsInput::U1RX : PpsInput::U2RX) != rx_net_) return;
    if (mode_.test(MODE_WAKE)) {
        // Auto-wake-up on the falling edge (PIC24F FRM DS39708 section 21, "Auto-Wake-up on
        // Sync Break Character"; FAMILY): UxRXIF is raised at the start edge, asynchronously, so
        // it wakes Sleep; the receiver ignores this character; WAKE clears by hardware on the
        // next rising edge of UxRX. The PC sends a wake-up character (0x00 or a break) first.
        ctx_.intc.raise(irq_rx_, f.start);
        wake_frame_ = true;
        double rise_s = f.duration_s();
        for (int k = 1; k * f.bit_time_s < f.duration_s(); ++k)
            if (f.level_at(k * f.bit_time_s + 1e-12)) {
                rise_s = k * f.bit_time_s;
                break;
            }
        notify_at(wake_clear_, f.start + sc_time(rise_s, sc_core::SC_SEC));
        return;
    }
    rx_active_ = true;
    rx_start_lost_ = !clock_running();
    update_status();
}

void Uart::uart_frame(const emu::UartFrame& f) {
    const sc_time t = f.end();
    if (!ctx_.pins || ctx_.pins->input_net(module_ == 1 ? PpsInput::U1RX : PpsInput::U2RX) != rx_net_) return;
    if (wake_frame_) {
        wake_frame_ = false;  // the wake-up character itself is not received
        return;
    }
    const bool lost_in_sleep = rx_start_lost_ || !clock_running();
    rx_active_ = false;
    rx_start_lost_ = false;
    if (!enabled()) {
        update_status();
        return;
    }
    if (lost_in_sleep) {
        ctx_.diag.warning(t, src_, "rx-lost-asleep",
                          fmt::format("a character arrived on {}RX while the UART clock was stopped ({}): it is "
                                      "lost. Set {}MODE.WAKE before Sleep and have the PC send a wake-up character first",
                                      src_, to_string(ctx_.power), src_));
        update_status();
        return;
    }
    if (sta_.test(STA_OERR)) {
        ctx_.diag.info(t, src_, "rx-lost-oerr",
                       "a character arrived while OERR = 1: nothing is received until firmware clears OERR");
        update_status();
        return;
    }
    const emu::UartReceived r = emu::uart_decode(f, format());
    RxChar c;
    c.data = r.data;
    c.ferr = r.framing_error;
    c.perr = r.parity_error;
    if (static_cast<int>(rx_fifo_.size()) < rx_depth) {
        rx_push(c, t);
    } else {
        // Overrun: the character is complete in the RSR while the 4-deep buffer is full. OERR
        // is set now; the character stays in the RSR but is never transferred, and nothing
        // more is received until firmware clears OERR, which resets buffer and RSR (PIC24F FRM
        // DS70000582E section 7.2, FAMILY; research/pic24-facts.md).
        rsr_ = c;
        rsr_full_ = true;
        sta_.value |= STA_OERR;
        ctx_.intc.raise(irq_er_, t);
        ctx_.diag.warning(t, src_, "overrun",
                          fmt::format("receive overrun: a character arrived with the buffer full ({} characters "
                                      "unread); OERR set, it stays in the RSR and reception stops until "
                                      "firmware clears OERR, which also empties the buffer",
                                      rx_depth));
    }
    update_status();
    trace_fill(t);
}

void Uart::rx_push(const RxChar& c, const sc_time& t) {
    rx_fifo_.push_back(c);
    const int n = static_cast<int>(rx_fifo_.size());
    const int isel = rx_isel();
    if (isel <= 1 || (isel == 2 && n >= 3) || (isel == 3 && n == rx_depth)) ctx_.intc.raise(irq_rx_, t);
    if (n == 1) rx_top_changed(t);
}

void Uart::rx_top_changed(const sc_time& t) {
    const RxChar& top = rx_fifo_.front();
    if (top.ferr || top.perr) ctx_.intc.raise(irq_er_, t);
}

void Uart::rx_reset() {
    rx_fifo_.clear();
    rsr_full_ = false;
    rx_active_ = false;
    rx_start_lost_ = false;
    sta_.value &= ~STA_OERR;
}

// ---------------------------------------------------------------------------------------------

void Uart::update_status() {
    std::uint16_t v = sta_.value & ~(STA_URXDA | STA_FERR | STA_PERR | STA_RIDLE | STA_TRMT | STA_UTXBF);
    if (!rx_fifo_.empty()) {
        v |= STA_URXDA;
        if (rx_fifo_.front().ferr) v |= STA_FERR;
        if (rx_fifo_.front().perr) v |= STA_PERR;
    }
    if (!(enabled() && rx_active_)) v |= STA_RIDLE;
    if (!tsr_busy_ && tx_fifo_.empty()) v |= STA_TRMT;
    if (static_cast<int>(tx_fifo_.size()) >= tx_depth) v |= STA_UTXBF;
    sta_.value = v;
}

void Uart::trace_fill(const sc_time& t) {
    if (!ctx_.trace.enabled()) return;
    ctx_.trace.value(src_ + ".tx_fifo", static_cast<std::int64_t>(tx_fifo_.size()), 3, t);
    ctx_.trace.value(src_ + ".rx_fifo", static_cast<std::int64_t>(rx_fifo_.size()), 3, t);
}

void Uart::report_once(bool& flag, const sc_time& t, const char* code, const std::string& msg) {
    if (flag) return;
    flag = true;
    ctx_.diag.warning(t, src_, code, msg);
}

void Uart::power_changed(PowerMode m, const sc_time& t) {
    // ctx_.power already holds m (the CPU sets it before telling peripherals).
    (void)m;
    sync_tx(t);
    if (!clock_running()) {
        if (tsr_busy_)
            ctx_.diag.warning(t, src_, "tx-cut-by-sleep",
                              fmt::format("{} entered while {}TX was sending 0x{:02X}: the BRG stops, so the PC would "
                                          "see a corrupted character; emu delivers it intact. Wait for TRMT = 1 "
                                          "before sleeping",
                                          to_string(ctx_.power), src_, tsr_frame_.data));
        if (rx_active_) rx_start_lost_ = true;
    } else if (!tsr_busy_ && !tx_fifo_.empty() && tx_enabled()) {
        start_next(t);  // characters left in the buffer go out after wake-up
        update_status();
    }
}

void Uart::reset(const sc_time& t) {
    tx_reset();
    rx_reset();
    wake_frame_ = false;
    wake_clear_.cancel();
    sta_.value = sta_.spec.reset;
    rxreg_.value = 0;
    warned_unmapped_ = warned_no_listener_ = warned_isel11_ = false;
    drive_idle(t);
    bind_rx();
    update_status();
}

}  // namespace emu::mcu
