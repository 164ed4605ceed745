// Notes (what this model simplifies or leaves out):
// - Master mode only. Slave mode (MSTEN = 0), SSEN and framed mode (FRMEN, SPIFSD, SPIFPOL,
//   SPIFE) are registers that read back; enabling slave or framed mode is reported. In slave
//   mode a written word waits for a clock that never comes; in framed mode words are shifted
//   as ordinary unframed master words (no frame sync pulse).
// - Byte level: SCK, SDO and SDI do not toggle per bit. At the instant a word's last bit is
//   sampled its byte(s) reach the SpiBus on the SCK pin's net (a MODE16 word as two bytes,
//   MSB first; the high byte at half time, the low byte at the end). While enabled the SCK pin
//   is driven to its idle level (CKP); SDO is not driven between words.
// - A word moves from SPIxTXB / the TX FIFO into the shift register in the same instant it is
//   written (or the previous word ends): no synchroniser delay, no gap between back-to-back
//   words. Hence SPITBF reads 0 right after a write to an idle module. UNCONFIRMED against
//   silicon; chosen so that the word time is exactly 8 (16) SCK periods from the write.
// - SMP (input sample phase) has no effect at byte level; CKP/CKE only give spi_mode().
// - Fsck is taken from Fcy when a word starts; a clock change mid-word does not stretch it.
// - Unmapped pins (no RPORx field selects SCKxOUT / SDOx, no RPINRx selects SDIx), DISSCK = 1,
//   or a net without an SpiBus: the word reaches nothing and the received word is all ones
//   (0xFF / 0xFFFF), as a floating or pulled-up MISO would give and as SpiBus returns when no
//   target drives MISO. The FRM says an unmapped PPS input is tied to Vss (would read 0x00;
//   research item 6, FAMILY) — emu picks 0xFF so that every "nothing answers" case reads the
//   same, and reports the condition once (re-armed when it goes away).
// - Enhanced buffer depth 8 (research item 5, STILL-UNCONFIRMED); SPIBEC shows the words
//   waiting in the TX FIFO, saturating at 7 (the field has 3 bits; with 8 waiting plus one in
//   the shift register the silicon's reading is UNCONFIRMED). SISEL codes 100..000 and the
//   enhanced-mode SPIROV rule are STILL-UNCONFIRMED (research item 5); each SISEL code is
//   modelled as an event (see sisel_event callers), not as a level.
// - Sleep stops the shift clock (Fcy stops); Idle stops it when SPISIDL = 1. A word in the
//   shift register freezes and finishes after wake with its remaining time; this is reported,
//   because on silicon the target sees a clock stopped mid-byte.
// - Clearing SPIEN drops buffered words and a word being shifted (reported); SPIROV is kept.
#include "spi_master.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "intc.hpp"
#include "pins.hpp"
#include "pic24fj64gb004.h"

namespace emu::mcu {

using sc_core::sc_time;

struct SpiMaster::Wiring {
    const char* label;
    const char* stat_name;
    const char* con1_name;
    const char* con2_name;
    const char* buf_name;
    std::uint16_t stat, con1, con2, buf;
    int irq, err_irq;
    int sck_out, sdo_out;  // PPS_OUT_* codes
    PpsInput sdi;
    const char* sck_fn;
    const char* sdo_fn;
    const char* sdi_fn;
    const char* sdi_field;  // RPINRx field that maps SDIx
};

namespace {

// Bit tables MSB first (pic24-sfr.md section 2, SPIxSTAT / SPIxCON1 / SPIxCON2).
constexpr const char* kStatBits =
    "SPIEN - SPISIDL - - SPIBEC2 SPIBEC1 SPIBEC0 SRMPT SPIROV SRXMPT SISEL2 SISEL1 SISEL0 SPITBF SPIRBF";
constexpr const char* kCon1Bits =
    "- - - DISSCK DISSDO MODE16 SMP CKE SSEN CKP MSTEN SPRE2 SPRE1 SPRE0 PPRE1 PPRE0";
constexpr const char* kCon2Bits = "FRMEN SPIFSD SPIFPOL - - - - - - - - - - - SPIFE SPIBEN";

// SPI1 and SPI2 share the bit layout; the SPI1 masks name the bits.
constexpr std::uint16_t STAT_SPIRBF = SPI1STAT_SPIRBF;
constexpr std::uint16_t STAT_SPITBF = SPI1STAT_SPITBF;
constexpr std::uint16_t STAT_SISEL = SPI1STAT_SISEL_MASK;
constexpr std::uint16_t STAT_SRXMPT = SPI1STAT_SRXMPT;
constexpr std::uint16_t STAT_SPIROV = SPI1STAT_SPIROV;
constexpr std::uint16_t STAT_SRMPT = SPI1STAT_SRMPT;
constexpr std::uint16_t STAT_SPIBEC = SPI1STAT_SPIBEC_MASK;
constexpr std::uint16_t STAT_SPISIDL = SPI1STAT_SPISIDL;
constexpr std::uint16_t STAT_SPIEN = SPI1STAT_SPIEN;
constexpr std::uint16_t STAT_HW = STAT_SPIRBF | STAT_SPITBF | STAT_SRXMPT | STAT_SRMPT | STAT_SPIBEC;

constexpr std::uint16_t CON1_PPRE = SPI1CON1_PPRE_MASK;
constexpr std::uint16_t CON1_SPRE = SPI1CON1_SPRE_MASK;
constexpr std::uint16_t CON1_MSTEN = SPI1CON1_MSTEN;
constexpr std::uint16_t CON1_CKP = SPI1CON1_CKP;
constexpr std::uint16_t CON1_SSEN = SPI1CON1_SSEN;
constexpr std::uint16_t CON1_CKE = SPI1CON1_CKE;
constexpr std::uint16_t CON1_MODE16 = SPI1CON1_MODE16;
constexpr std::uint16_t CON1_DISSDO = SPI1CON1_DISSDO;
constexpr std::uint16_t CON1_DISSCK = SPI1CON1_DISSCK;

constexpr std::uint16_t CON2_SPIBEN = SPI1CON2_SPIBEN;
constexpr std::uint16_t CON2_FRAMED = SPI1CON2_FRMEN | SPI1CON2_SPIFSD | SPI1CON2_SPIFPOL | SPI1CON2_SPIFE;

// Conditions reported once per appearance.
enum Cond : int {
    kSckUnmapped, kNoBus, kSdoUnmapped, kSdoElsewhere, kSdiUnmapped, kSdiElsewhere, kNoSelect,
    kDisSck, kPrescale11, kSlave, kFramed, kBusViolation,
};

// SISEL<2:0> codes (SPIxSTAT<4:2>; research item 5: 111..101 FAMILY, 100..000 UNCONFIRMED).
enum Sisel : int {
    kSiselRxRead = 0,       // 000: last RX word read, RX FIFO empty (UNCONFIRMED)
    kSiselRxAvail = 1,      // 001: a word arrived in the RX FIFO (UNCONFIRMED)
    kSiselRx34 = 2,         // 010: a word arrived and the RX FIFO holds >= 6 of 8 (UNCONFIRMED)
    kSiselRxFull = 3,       // 011: a word arrived and filled the RX FIFO (UNCONFIRMED)
    kSiselTxSlot = 4,       // 100: a word moved into SR, so a TX slot is free (UNCONFIRMED)
    kSiselTxDone = 5,       // 101: last bit shifted out, nothing left to send (FAMILY)
    kSiselTxEmpty = 6,      // 110: the last TX FIFO word moved into SR (FAMILY)
    kSiselTxFull = 7,       // 111: a write filled the TX FIFO, SPITBF = 1 (FAMILY)
};

}  // namespace

namespace {
// pic24-sfr.md: SPI1 at 0x0240..0x0248, SPI2 at 0x0260..0x0268; IRQs 9/10 and 32/33; PPS codes
// SDO1 7, SCK1OUT 8, SDO2 10, SCK2OUT 11; SDI1R in RPINR20<4:0>, SDI2R in RPINR22<4:0>.
const SpiMaster::Wiring kWirings[2] = {
    {"SPI1", "SPI1STAT", "SPI1CON1", "SPI1CON2", "SPI1BUF", SFR_SPI1STAT, SFR_SPI1CON1, SFR_SPI1CON2,
     SFR_SPI1BUF, IRQ_SPI1, IRQ_SPF1, PPS_OUT_SCK1OUT, PPS_OUT_SDO1, PpsInput::SDI1, "SCK1OUT", "SDO1",
     "SDI1", "RPINR20.SDI1R"},
    {"SPI2", "SPI2STAT", "SPI2CON1", "SPI2CON2", "SPI2BUF", SFR_SPI2STAT, SFR_SPI2CON1, SFR_SPI2CON2,
     SFR_SPI2BUF, IRQ_SPI2, IRQ_SPF2, PPS_OUT_SCK2OUT, PPS_OUT_SDO2, PpsInput::SDI2, "SCK2OUT", "SDO2",
     "SDI2", "RPINR22.SDI2R"},
};
const SpiMaster::Wiring* wiring_for(int module) {
    if (module != 1 && module != 2)
        throw std::invalid_argument(fmt::format("SpiMaster: module {} does not exist (the PIC24FJ64GB004 has SPI1 and SPI2)", module));
    return &kWirings[module - 1];
}
}  // namespace

SpiMaster::SpiMaster(sc_core::sc_module_name name, Context& ctx, int module)
    : sc_module(name), ctx_(ctx), w_(*wiring_for(module)), label_(w_.label) {
    // SPIxSTAT: SPIEN, SPISIDL, SISEL are R/W; SPIROV is R/C; the rest is status (reset 0).
    stat_ = &ctx_.sfrs.declare({w_.stat_name, w_.stat, 0, kStatBits,
                                static_cast<std::uint16_t>(STAT_SPIEN | STAT_SPISIDL | STAT_SISEL),
                                STAT_SPIROV});
    // SPIxCON1: SSEN only matters in slave mode, which is not modelled.
    con1_ = &ctx_.sfrs.declare({w_.con1_name, w_.con1, 0, kCon1Bits, 0x1FFF, 0, CON1_SSEN});
    // SPIxCON2: framed mode is not modelled.
    con2_ = &ctx_.sfrs.declare({w_.con2_name, w_.con2, 0, kCon2Bits,
                                static_cast<std::uint16_t>(CON2_FRAMED | CON2_SPIBEN), 0, CON2_FRAMED});
    // SPIxBUF: writes load TXB / the TX FIFO, reads take RXB / the RX FIFO head.
    buf_ = &ctx_.sfrs.declare({w_.buf_name, w_.buf, 0, nullptr, 0xFFFF});

    stat_->on_read = [this](const sc_time& t) {
        advance(t);  // which leaves SPIxSTAT current (update_stat)
        return stat_->value;
    };
    stat_->on_write = [this](std::uint16_t old, std::uint16_t, const sc_time& t) { on_stat_write(old, t); };
    con1_->on_write = [this](std::uint16_t old, std::uint16_t, const sc_time& t) { on_con1_write(old, t); };
    con2_->on_write = [this](std::uint16_t old, std::uint16_t, const sc_time& t) { on_con2_write(old, t); };
    buf_->on_write = [this](std::uint16_t, std::uint16_t, const sc_time& t) { on_buf_write(t); };
    buf_->on_read = [this](const sc_time& t) { return on_buf_read(t); };

    SC_METHOD(completion_process);
    sensitive << completion_;
    dont_initialize();
    ctx_.cpu_stepped.push_back(this);
}

// ---- configuration --------------------------------------------------------------------------


int SpiMaster::spi_mode() const {
    // CKP = clock idle level = CPOL. CKE = 1: SDO changes on the active-to-idle edge, so data
    // is sampled on the first (idle-to-active) edge: CPHA = 0. CKP = 0, CKE = 1 is SPI mode 0
    // (research item 5: STILL-UNCONFIRMED mapping, the widely used convention).
    const int cpol = con1_->test(CON1_CKP) ? 1 : 0;
    const int cpha = con1_->test(CON1_CKE) ? 0 : 1;
    return cpol * 2 + cpha;
}

double SpiMaster::sck_hz() const {
    // Asked for every word: computed again only when SPIxCON1 or Fcy changed.
    const double fcy = ctx_.clock.fcy_hz();
    if (clk_cache_.valid && clk_cache_.con1 == con1_->value && clk_cache_.fcy_hz == fcy) return clk_cache_.sck_hz;
    clk_cache_.valid = true;
    clk_cache_.con1 = con1_->value;
    clk_cache_.fcy_hz = fcy;
    const int bits = con1_->test(CON1_MODE16) ? 16 : 8;
    clk_cache_.sck_hz = compute_sck_hz();
    clk_cache_.word = sc_time(bits / clk_cache_.sck_hz, sc_core::SC_SEC);
    return clk_cache_.sck_hz;
}

double SpiMaster::compute_sck_hz() const {
    // Fsck = Fcy / (primary x secondary). PPRE 11 = 1:1, 10 = 4:1, 01 = 16:1, 00 = 64:1;
    // SPRE 111 = 1:1, 110 = 2:1 ... 000 = 8:1 (research item 5, FAMILY: dsPIC33/PIC24 FRM SPI
    // "Master mode clock frequency" and dsPIC30F FRM table; encodings consistent with the table).
    static const int primary[4] = {64, 16, 4, 1};
    const int ppre = (con1_->value & CON1_PPRE) >> SPI1CON1_PPRE_POS;
    const int spre = (con1_->value & CON1_SPRE) >> SPI1CON1_SPRE_POS;
    return ctx_.clock.fcy_hz() / (primary[ppre] * (8 - spre));
}

sc_time SpiMaster::word_time() const {
    // A word is 8 SCK periods, 16 with MODE16 (DS39940 SPI: "MODE16: 1 = 16-bit, 0 = 8-bit");
    // sck_hz() computes it with the clock.
    sck_hz();
    return clk_cache_.word;
}

void SpiMaster::report(const sc_time& t, const char* code, const std::string& message) {
    ctx_.diag.warning(t, label_, code, message);
}

void SpiMaster::check_config(const sc_time& t) {
    const bool on = enabled();
    condition(kSlave, on && !con1_->test(CON1_MSTEN), t, "slave-unmodelled",
              [&] { return fmt::format("{} is enabled with {}.MSTEN = 0 (slave mode): emu models master mode only; words "
                          "written to {} wait for a clock that never comes. Set MSTEN = 1 for a master.",
                          label_, w_.con1_name, w_.buf_name); });
    condition(kFramed, on && con2_->test(SPI1CON2_FRMEN), t, "framed-unmodelled",
              [&] { return fmt::format("{} is enabled with {}.FRMEN = 1 (framed mode): emu does not model framed SPI; words "
                          "are shifted as ordinary master words with no frame sync pulse.",
                          label_, w_.con2_name); });
}

void SpiMaster::drive_sck_idle(const sc_time& t) {
    if (!ctx_.pins) return;
    // The module owns SCKxOUT while enabled in master mode, unless DISSCK = 1 (the pin is then
    // a port pin). The idle level is CKP (DS39940 SPI: "CKP: 1 = idle state is high").
    Net::Drive d = Net::Drive::none;
    if (enabled() && con1_->test(CON1_MSTEN) && !con1_->test(CON1_DISSCK))
        d = con1_->test(CON1_CKP) ? Net::Drive::high : Net::Drive::low;
    ctx_.pins->peripheral_drive(w_.sck_out, d, t);
}

// ---- status ---------------------------------------------------------------------------------

void SpiMaster::update_stat() {
    std::uint16_t v = stat_->value & ~STAT_HW;
    if (enabled()) {
        // Standard mode: SPITBF = TXB full, SPIRBF = RXB full. Enhanced mode: SPITBF = no free
        // TX slot, SPIRBF = the last free RX slot filled (chips.md 4.5; DS39881E p.145, FAMILY).
        const bool enh = enhanced();
        if (enh ? tx_.size() >= kFifoDepth : !tx_.empty()) v |= STAT_SPITBF;
        if (enh ? rx_.size() >= kFifoDepth : !rx_.empty()) v |= STAT_SPIRBF;
        // SRMPT, SRXMPT and SPIBEC are specified for enhanced mode; emu shows them in both.
        if (!shifting_) v |= STAT_SRMPT;
        if (rx_.empty()) v |= STAT_SRXMPT;
        // SPIBEC, master: transfers pending (chips.md 4.5) = words waiting in the TX FIFO.
        if (enh) {
            const std::uint16_t n = static_cast<std::uint16_t>(std::min<std::size_t>(tx_.size(), 7));
            v |= static_cast<std::uint16_t>(n << SPI1STAT_SPIBEC_POS);
        }
    }
    stat_->value = v;
}

void SpiMaster::sisel_event(int code, const sc_time& t) {
    if (!enhanced()) return;
    const int sisel = (stat_->value & STAT_SISEL) >> SPI1STAT_SISEL_POS;
    if (sisel == code) ctx_.intc.raise(w_.irq, t);
}

// ---- register writes and reads --------------------------------------------------------------

void SpiMaster::on_stat_write(std::uint16_t old, const sc_time& t) {
    // The write stored SPIEN/SPISIDL/SISEL and maybe cleared SPIROV; bring the rest up to t.
    const std::uint16_t now = stat_->value;
    stat_->value = static_cast<std::uint16_t>((now & ~STAT_SPIEN) | (old & STAT_SPIEN));
    advance(t);
    stat_->value = static_cast<std::uint16_t>((stat_->value & ~STAT_SPIEN) | (now & STAT_SPIEN));
    const bool was_on = (old & STAT_SPIEN) != 0;
    if (!was_on && enabled()) enable(t);
    else if (was_on && !enabled()) disable(t);
    clock_check(t);
    update_stat();
}

void SpiMaster::on_con1_write(std::uint16_t old, const sc_time& t) {
    const std::uint16_t changed = old ^ con1_->value;
    if (enabled() && shifting_ && changed)
        ctx_.diag.info(t, w_.con1_name, "changed-while-busy",
                       fmt::format("{} changed ({}) while a word is being shifted: emu finishes that word "
                                   "with the old setting; change SPI settings only with SPIEN = 0 or the "
                                   "module idle (SRMPT = 1)", w_.con1_name, con1_->bit_names(changed)));
    if (changed & (CON1_CKP | CON1_DISSCK | CON1_MSTEN)) drive_sck_idle(t);
    check_config(t);
    if (enabled() && con1_->test(CON1_MSTEN) && !shifting_ && !tx_.empty()) start_next(t);
    schedule();
}

void SpiMaster::on_con2_write(std::uint16_t old, const sc_time& t) {
    const std::uint16_t changed = old ^ con2_->value;
    if (enabled() && (changed & CON2_SPIBEN) && (!tx_.empty() || !rx_.empty()))
        ctx_.diag.warning(t, w_.con2_name, "spiben-while-buffered",
                          fmt::format("{}.SPIBEN changed while {} holds buffered words: emu keeps them; "
                                      "switch buffer modes only with SPIEN = 0", w_.con2_name, label_));
    check_config(t);
    update_stat();
}

void SpiMaster::on_buf_write(const sc_time& t) {
    const std::uint16_t word = buf_->value;
    advance(t);
    if (!enabled()) {
        ctx_.diag.warning(t, w_.buf_name, "write-while-disabled",
                          fmt::format("{} = 0x{:04X} written while {}.SPIEN = 0: the module is off and the "
                                      "word is not sent; set SPIEN = 1 first", w_.buf_name, word, w_.stat_name));
        return;
    }
    if (tx_.size() >= tx_capacity()) {
        // Standard mode: SPIxTXB full (SPITBF = 1); enhanced: no free TX slot. The PIC24 SPI has
        // no write-collision flag; the word is lost.
        ctx_.diag.warning(t, w_.buf_name, "tx-overflow",
                          fmt::format("{} = 0x{:04X} written while SPITBF = 1 (transmit buffer full): the word "
                                      "is lost; wait for SPITBF = 0 before writing", w_.buf_name, word));
        return;
    }
    tx_.push_back(word);
    if (tx_.size() >= tx_capacity()) sisel_event(kSiselTxFull, t);
    if (!shifting_) start_next(t);
    schedule();
    update_stat();
}

std::uint16_t SpiMaster::on_buf_read(const sc_time& t) {
    advance(t);
    if (!rx_.empty()) {
        // Standard mode: reading SPIxBUF takes RXB and clears SPIRBF; enhanced: pops the FIFO.
        last_rx_ = rx_.front();
        rx_.pop_front();
        if (rx_.empty()) sisel_event(kSiselRxRead, t);
    } else if (enabled() && enhanced()) {
        ctx_.diag.info(t, w_.buf_name, "read-empty",
                       fmt::format("{} read with the receive FIFO empty (SRXMPT = 1): it returns the last "
                                   "word again (0x{:04X})", w_.buf_name, last_rx_));
    }
    update_stat();
    return last_rx_;
}

// ---- enable / disable -----------------------------------------------------------------------

void SpiMaster::enable(const sc_time& t) {
    tx_.clear();
    rx_.clear();
    shifting_ = false;
    frozen_ = false;
    drive_sck_idle(t);
    check_config(t);
    update_stat();
}

void SpiMaster::disable(const sc_time& t) {
    if (shifting_ || !tx_.empty())
        ctx_.diag.warning(t, w_.stat_name, "disabled-while-busy",
                          fmt::format("{}.SPIEN cleared with {} word(s) still to send{}: they are dropped; "
                                      "wait for SRMPT = 1 (or SPIRBF) before disabling",
                                      w_.stat_name, tx_.size() + (shifting_ ? 1 : 0),
                                      shifting_ ? " (one of them half shifted out)" : ""));
    tx_.clear();
    rx_.clear();
    shifting_ = false;
    frozen_ = false;
    completion_.cancel();
    drive_sck_idle(t);
    check_config(t);
}

// ---- the shift register ---------------------------------------------------------------------

bool SpiMaster::clock_running() const {
    // Sleep stops Fosc and so the SPI clock; Idle stops it only with SPISIDL = 1 (context.hpp,
    // PIC24F FRM Power-Saving Features; chips.md 4.7).
    if (power_ == PowerMode::sleep) return false;
    if (power_ == PowerMode::idle && stat_->test(STAT_SPISIDL)) return false;
    return true;
}

void SpiMaster::start_next(const sc_time& t) {
    if (shifting_ || tx_.empty() || !enabled() || !con1_->test(CON1_MSTEN)) return;
    if (!clock_running()) return;  // the word waits in TXB until the clock runs
    sr_word_ = tx_.front();
    tx_.pop_front();
    shifting_ = true;
    frozen_ = false;
    sr_mode16_ = con1_->test(CON1_MODE16);
    sr_start_ = t;
    sr_end_ = t + word_time();
    const int ppre = (con1_->value & CON1_PPRE) >> SPI1CON1_PPRE_POS;
    const int spre = (con1_->value & CON1_SPRE) >> SPI1CON1_SPRE_POS;
    // The FRM does not allow primary 1:1 with secondary 1:1 in master mode (research item 5,
    // recollection: UNCONFIRMED).
    condition(kPrescale11, ppre == 3 && spre == 7, t, "prescale-1-1",
              [&] { return fmt::format("{} PPRE = 11 with SPRE = 111 (1:1 and 1:1): the reference manual does not allow "
                          "this setting in master mode; emu runs SCK at Fcy ({:.3f} MHz). Use SPRE = 110 or a "
                          "larger divider.", w_.con1_name, sck_hz() / 1e6); });
    if (enhanced()) {
        sisel_event(kSiselTxSlot, t);
        if (tx_.empty()) sisel_event(kSiselTxEmpty, t);
    }
}

void SpiMaster::complete_word(const sc_time& t_end) {
    const std::uint16_t in = exchange_word(sr_word_, sr_mode16_, sr_start_, t_end);
    shifting_ = false;
    last_words_alike_ = words_done_ > 0 && sr_word_ == last_word_out_ && in == last_word_in_;
    ++words_done_;
    last_word_end_ = t_end;
    last_word_out_ = sr_word_;
    last_word_in_ = in;
    if (rx_.size() >= rx_capacity()) {
        // SPIROV: a new word completed while software had not read the previous one; the new
        // word is discarded (DS39927C p.134 / chips.md 4.5, FAMILY; enhanced-mode rule = RX FIFO
        // full, UNCONFIRMED). The SPFx "SPI fault" interrupt reports it (IFS0<9> SPF1IF).
        stat_->value |= STAT_SPIROV;
        ctx_.intc.raise(w_.err_irq, t_end);
        ctx_.diag.warning(t_end, label_, "receive-overflow",
                          fmt::format("{}: word 0x{:04X} received while {} (SPIRBF = 1): it is discarded and "
                                      "SPIROV is set; read {} after every word", label_, in,
                                      enhanced() ? "the receive FIFO is full" : "the previous word was unread",
                                      w_.buf_name));
    } else {
        rx_.push_back(in);
        if (enhanced()) {
            sisel_event(kSiselRxAvail, t_end);
            if (rx_.size() >= 6) sisel_event(kSiselRx34, t_end);
            if (rx_.size() >= rx_capacity()) sisel_event(kSiselRxFull, t_end);
        }
    }
    // Standard mode: SPIxIF at the end of every word (SR -> RXB).
    if (!enhanced()) ctx_.intc.raise(w_.irq, t_end);
    start_next(t_end);
    if (enhanced() && !shifting_ && tx_.empty()) sisel_event(kSiselTxDone, t_end);
}

SpiMaster::Route SpiMaster::resolve_route(std::uint16_t none, const sc_time& t_end) {
    Route r;
    const bool dissck = con1_->test(CON1_DISSCK);
    condition(kDisSck, dissck, t_end, "dissck",
              [&] { return fmt::format("{}.DISSCK = 1: {} does not drive {}, so no clock reaches any target; the word "
                          "reaches nothing and reads 0x{:X}", w_.con1_name, label_, w_.sck_fn, none); });
    if (dissck) return r;
    Pins* pins = ctx_.pins;
    Net* sck = pins ? pins->output_net(w_.sck_out) : nullptr;
    condition(kSckUnmapped, !sck, t_end, "sck-unmapped",
              [&] { return fmt::format("{}: {} is not mapped to any pin (RPORx): the transfer reaches nothing and reads "
                          "0x{:X}; map it with RPn = {} (PPS) before SPIEN = 1",
                          label_, w_.sck_fn, none, w_.sck_out); });
    if (!sck) return r;
    SpiBus* bus = sck->find<SpiBus>();
    condition(kNoBus, !bus, t_end, "no-bus",
              [&] { return fmt::format("{}: {} drives net {}, which carries no SPI bus: the transfer reaches nothing and "
                          "reads 0x{:X}", label_, w_.sck_fn, sck->name(), none); });
    if (!bus) return r;

    bool mosi_ok = false;
    if (!con1_->test(CON1_DISSDO)) {  // DISSDO = 1: SDOx is a port pin, targets see the idle line
        Net* sdo = pins->output_net(w_.sdo_out);
        condition(kSdoUnmapped, !sdo, t_end, "sdo-unmapped",
                  [&] { return fmt::format("{}: {} is not mapped to any pin (RPORx): targets on {} clock in 0xFF; map it "
                              "with RPn = {}", label_, w_.sdo_fn, bus->name(), w_.sdo_out); });
        condition(kSdoElsewhere, sdo && sdo != bus->mosi(), t_end, "sdo-elsewhere",
                  [&] { return fmt::format("{}: {} drives net {} but bus {} takes MOSI from net {}: targets clock in 0xFF",
                              label_, w_.sdo_fn, sdo ? sdo->name() : "", bus->name(),
                              bus->mosi() ? bus->mosi()->name() : "(none)"); });
        mosi_ok = sdo && sdo == bus->mosi();
    }
    Net* sdi = pins->input_net(w_.sdi);
    condition(kSdiUnmapped, !sdi, t_end, "sdi-unmapped",
              [&] { return fmt::format("{}: {} is not mapped to any pin ({}): the received words read 0x{:X}", label_,
                          w_.sdi_fn, w_.sdi_field, none); });
    condition(kSdiElsewhere, sdi && sdi != bus->miso(), t_end, "sdi-elsewhere",
              [&] { return fmt::format("{}: {} listens to net {} but bus {} puts MISO on net {}: the received words read 0x{:X}",
                          label_, w_.sdi_fn, sdi ? sdi->name() : "", bus->name(),
                          bus->miso() ? bus->miso()->name() : "(none)", none); });
    r.miso_ok = sdi && sdi == bus->miso();
    r.mosi_ok = mosi_ok;
    r.bus = bus;
    return r;

}

std::uint16_t SpiMaster::exchange_word(std::uint16_t out, bool mode16, const sc_time& t_start,
                                       const sc_time& t_end) {
    const std::uint16_t none = mode16 ? 0xFFFF : 0x00FF;
    // The routing checks below depend only on CON1 (DISSCK, DISSDO) and the PPS mapping:
    // done again only when one of them changed (this runs for every word).
    Pins* pins = ctx_.pins;
    const std::uint64_t gen = pins ? pins->routing_generation() : 0;
    if (!route_.valid || route_.generation != gen || route_.con1 != con1_->value) {
        route_ = resolve_route(none, t_end);
        route_.generation = gen;
        route_.con1 = con1_->value;
        route_.valid = true;
    }
    if (!route_.bus) return none;
    SpiBus* bus = route_.bus;
    const bool mosi_ok = route_.mosi_ok, miso_ok = route_.miso_ok;

    // The clocking in effect, for the bus's check against each selected target's modes and
    // maximum clock (SST25VF064C: modes 0 and 3 only, datasheet "SPI bus operation").
    bus->set_clocking(spi_mode(), sck_hz());
    const std::uint64_t violations_before = bus->violation_count();
    const int nbytes = mode16 ? 2 : 1;
    std::uint16_t in = 0;
    for (int i = 0; i < nbytes; ++i) {
        const int shift = 8 * (nbytes - 1 - i);  // MSB first
        // Each byte at the instant its last bit is sampled: the high byte of a MODE16 word at
        // half time.
        const sc_time tb = (mode16 && i == 0) ? t_start + (t_end - t_start) / 2 : t_end;
        int selected = 0;
        const std::uint8_t b = bus->exchange(static_cast<std::uint8_t>(out >> shift), mosi_ok, miso_ok, tb, selected);
        condition(kNoSelect, selected == 0, tb, "no-target-selected",
                  [&] { return fmt::format("{}: a byte (0x{:02X}) was clocked on bus {} with no chip select low: nobody "
                              "took it and MISO floats (0xFF); drive the target's CS low first",
                              label_, static_cast<unsigned>((out >> shift) & 0xFF), bus->name()); });
        in = static_cast<std::uint16_t>(in | (b << shift));
    }
    condition(kBusViolation, bus->violation_count() > violations_before, t_end, "bus-violation", [&] {
        const auto& v = bus->violations();
        return fmt::format("{}: protocol violation on bus {}: {} (every one is counted in summary.json "
                           "bus.spi.violations; check spi_violations)",
                           label_, bus->name(), v.empty() ? std::string("?") : v.back().what);
    });
    return in;
}

void SpiMaster::advance(const sc_time& t) {
    while (shifting_ && !frozen_ && sr_end_ <= t) complete_word(sr_end_);
    schedule();
    update_stat();  // SPIxSTAT's stored value stays current for the SfrFile's read-only check
}

void SpiMaster::schedule() {
    if (!kernel_steps_) return;  // the CPU completes the word (CpuStepped)
    if (shifting_ && !frozen_) notify_at(completion_, sr_end_);
    else completion_.cancel();
}

void SpiMaster::set_kernel_steps(bool on) {
    kernel_steps_ = on;
    if (on) schedule();
    else completion_.cancel();
}

bool SpiMaster::owns_sfr(std::uint16_t address) const {
    return address == w_.stat || address == w_.buf || address == w_.con1 || address == w_.con2;
}

std::uint64_t SpiMaster::repeat_loop(const LoopAccess* loop, int n_accesses, const sc_time& period,
                                     std::uint64_t max_n) {
    // What each period does here: the write to SPIxBUF starts a word (the module is idle),
    // the word completes word_time() later (exchange with the target, SPIxIF), the SPIxSTAT
    // polls see it, the SPIxBUF read takes it. Repeating that n times changes only the
    // counters and the target, provided the target answers the same (spi_repeatable), the
    // flag is already set (Intc::raise again changes nothing) and nothing else is buffered.
    if (shifting_ || frozen_ || !tx_.empty() || !rx_.empty() || enhanced() || sr_mode16_) return 0;
    if (!enabled() || !con1_->test(CON1_MSTEN) || !clock_running()) return 0;
    if (!ctx_.intc.flag(w_.irq)) return 0;
    const LoopAccess* write = nullptr;
    int buf_reads = 0;
    for (int i = 0; i < n_accesses; ++i) {
        const LoopAccess& a = loop[i];
        if (a.address != w_.stat && a.address != w_.buf) return 0;
        if (a.write) {
            if (a.address != w_.buf || a.mask != 0xFFFF || write) return 0;
            write = &a;
        } else if (a.address == w_.buf) {
            if (!write) return 0;  // the word read must be the one written in this period
            ++buf_reads;
        }
    }
    if (!write || buf_reads != 1) return 0;
    // The word this period wrote is the last one completed, and it went to the sole target.
    if (last_word_end_ != write->t + word_time() || last_word_out_ != write->value) return 0;
    Pins* pins = ctx_.pins;
    if (!route_.valid || !route_.bus || !route_.mosi_ok || !route_.miso_ok || route_.con1 != con1_->value ||
        route_.generation != (pins ? pins->routing_generation() : 0))
        return 0;
    SpiTarget* target = route_.bus->sole_clean_target();
    if (!target) return 0;
    const auto out = static_cast<std::uint8_t>(last_word_out_), in = static_cast<std::uint8_t>(last_word_in_);
    const std::uint64_t n = target->spi_repeatable(out, in, last_word_end_ + period, period, max_n);
    if (n == 0) return 0;
    target->spi_repeat(out, n);
    route_.bus->count_repeated(n);
    words_done_ += n;
    last_word_end_ += sc_time::from_value(period.value() * n);
    ctx_.intc.raise(w_.irq, last_word_end_);  // already set: no change (checked above)
    return n;
}

void SpiMaster::completion_process() { advance(sc_core::sc_time_stamp()); }

void SpiMaster::freeze(const sc_time& t, const char* why) {
    frozen_left_ = sr_end_ > t ? sr_end_ - t : sc_core::SC_ZERO_TIME;
    frozen_ = true;
    ctx_.diag.warning(t, label_, "transfer-interrupted",
                      fmt::format("{}: {} while word 0x{:04X} was being shifted ({} of {} left): the SPI clock "
                                  "stops mid-word and the target sees a stalled SCK; emu finishes the word "
                                  "when the clock runs again. Wait for SRMPT = 1 / SPIRBF before {}.",
                                  label_, why, sr_word_, frozen_left_.to_string(), (sr_end_ - sr_start_).to_string(),
                                  power_ == PowerMode::sleep ? "SLEEP()" : "IDLE()"));
}

void SpiMaster::thaw(const sc_time& t) {
    frozen_ = false;
    const sc_time dur = sr_end_ - sr_start_;
    sr_end_ = t + frozen_left_;
    sr_start_ = sr_end_ - dur;  // keeps the MODE16 half-time byte inside the resumed span
    if (sr_start_ < t) sr_start_ = t;
}

void SpiMaster::clock_check(const sc_time& t) {
    const bool run = clock_running();
    if (shifting_ && !frozen_ && !run)
        freeze(t, power_ == PowerMode::sleep ? "Sleep stopped the clock" : "Idle with SPISIDL = 1 stopped the module");
    else if (frozen_ && run)
        thaw(t);
    if (run && !shifting_) start_next(t);
    schedule();
}

// ---- Peripheral -----------------------------------------------------------------------------

void SpiMaster::reset(const sc_time& t) {
    completion_.cancel();
    tx_.clear();
    rx_.clear();
    last_rx_ = 0;
    shifting_ = false;
    frozen_ = false;
    words_done_ = 0;
    last_words_alike_ = false;
    reported_ = 0;
    power_ = PowerMode::run;
    drive_sck_idle(t);  // SPIEN = 0 after reset: releases the pin
}

void SpiMaster::power_changed(PowerMode m, const sc_time& t) {
    if (!enabled() && !shifting_) {  // off: nothing runs, nothing to report
        power_ = m;
        return;
    }
    advance(t);  // words due before the change complete at the old power state
    power_ = m;
    clock_check(t);
    update_stat();
}

}  // namespace emu::mcu
