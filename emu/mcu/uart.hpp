// PIC24FJ64GB004 UART1 / UART2 (DS39940 section 17; PIC24F FRM section 21, UART). Frame level:
// a transmitted character becomes one UartFrame (models/core/uart.hpp) handed to the UartLine
// on the net that PPS maps UxTX to; a received frame is decoded with this UART's own format
// (uart_decode), so a baud or format mismatch shows up as wrong data and FERR/PERR.
//
// Sources: addresses [GLD]; UxMODE/UxSTA bit maps [H] (pic24-sfr.md section 2); access types,
// reset values, UTXISEL/UTXBRK/UTXEN/UTXBF/TRMT definitions: PIC24FJ64GA004 DS39881E p.164
// (same module) and research/pic24-facts.md item 4; baud formula DS39940D p.190 (chips.md 4.3).
//
// Notes (what this model simplifies or leaves out):
// - Computed, not ticked: one event per transmitted frame end. A character written to an idle
//   transmitter starts at the write time (the real TSR load waits for the next BRG tick, up to
//   one bit time: not modelled), so a byte takes exactly (1 + data + parity + stop) bit times
//   from the UxTXREG write to TRMT = 1.
// - TX buffer depth 4 (UNCONFIRMED, research notes item 4: "four-deep" is recollection) plus the
//   TSR. A write while UTXBF = 1 is lost and reported. A write while UTXEN = 0 is lost and
//   reported (UTXEN = 0 resets the buffer, DS39881E p.164).
// - UxTXIF: UTXISEL 00/01/10 as DS39881E p.164; 11 (reserved) raises nothing and is reported.
//   Setting UTXEN raises UxTXIF (PIC24F FRM transmit set-up steps, recollection: UNCONFIRMED).
// - UTXBRK: the next character moved to the TSR is sent as a Sync Break, start + 12 zero bits
//   + stop (DS39881E p.164); its data are ignored (FRM: "dummy write", UNCONFIRMED); UTXBRK
//   clears when the break ends.
// - UTXEN set while UARTEN = 0 does not enable the transmitter (FRM note, recollection,
//   UNCONFIRMED): emu clears it again and reports.
// - RX: the UART is a receiver on the UartLine of the net PPS selects for UxRX. It re-reads the
//   PPS selection when firmware writes RPINR18/19 (chained onto the Pins callback) and on
//   every UART register access; a frame on a net that is no longer selected is ignored. The character is transferred when the
//   transmitter's frame ends (the real RSR transfers at the stop-bit sample: up to half a bit
//   earlier). A faster receiver would see the tail of a slow sender's frame as further
//   characters; frame-level decoding yields only the first.
// - RX buffer 4 deep (FAMILY, item 4); a 5th character waits in the RSR; one more sets OERR, is
//   lost, and nothing more is received until OERR is cleared; clearing OERR resets the buffer
//   and RSR (research notes item 4: STILL-UNCONFIRMED). FERR/PERR show the character at the top
//   of the buffer (STILL-UNCONFIRMED). UxERIF is raised when OERR sets and when a character
//   with FERR or PERR reaches the top (UNCONFIRMED).
// - UxRXIF: URXISEL 0x each character into the buffer; 10 when the buffer then holds 3 or more;
//   11 when it holds 4 (FAMILY, item 4).
// - RIDLE = 0 from a frame's start edge to its end (the transmitter announces the start).
// - Parity: PDSEL 8N/8E/8O/9N. Writing UxMODE or UxBRG while a frame is being sent keeps that
//   frame's timing and is reported.
// - UTXINV and RXINV: polarity is carried on the frame and the idle level driven; a mismatch
//   with the other end decodes as garbage. IREN (IrDA), ABAUD, LPBACK, ADDEN, UEN/RTSMD flow
//   control pins: not modelled; the SFR file reports when firmware sets them.
// - Sleep stops the BRG: a frame being sent when Sleep starts is still delivered (the PC would
//   see a corrupted byte) and reported; characters still buffered go out after wake-up. Frames
//   arriving in Sleep (or in Idle with USIDL) are lost and reported, unless UxMODE.WAKE is set:
//   then the start edge raises UxRXIF (waking the part), that character is not received, and
//   WAKE clears on the next rising edge of UxRX (FRM section 21, auto-wake-up; FAMILY).
// - UARTEN = 0: module off, buffers and shift registers reset, TX pin released to the port.
#pragma once

#include <cstdint>
#include <deque>
#include <string>

#include <systemc>

#include "context.hpp"
#include "models/core/net.hpp"
#include "models/core/uart.hpp"

namespace emu::mcu {

class Uart : public sc_core::sc_module, public Peripheral, public CpuStepped, public emu::UartReceiver {
public:
    SC_HAS_PROCESS(Uart);
    Uart(sc_core::sc_module_name name, Context& ctx, int module /*1 or 2*/);

    void reset(const sc_core::sc_time& t) override;
    void power_changed(PowerMode m, const sc_core::sc_time& t) override;

    // CpuStepped: the frame in the TSR ends at tsr_end_, fixed by the bit time when it starts
    // (DS39940D p.190); its delivery (SP3232, the PC) is a synchronous call stamped with the
    // frame's own times, so the CPU can end it at an instruction boundary instead of a kernel
    // event: a busy-polled transmission (UTXBF) no longer costs a kernel round trip per
    // character.
    sc_core::sc_time next_step() const override { return tsr_busy_ ? tsr_end_ : kNoStep; }
    void step(const sc_core::sc_time& t) override { sync_tx(t); }
    void set_kernel_steps(bool on) override;
    bool owns_sfr(std::uint16_t address) const override {
        return address == mode_.spec.address || address == sta_.spec.address || address == txreg_.spec.address ||
               address == rxreg_.spec.address || address == brg_.spec.address;
    }

    // emu::UartReceiver: a frame on the UxRX net.
    void uart_frame(const emu::UartFrame& f) override;
    void uart_frame_start(const emu::UartFrame& f) override;

    // Current settings (for the board, traces and tests).
    double baud() const;              // from UxBRG, BRGH and Fcy
    emu::UartFormat format() const;   // baud, PDSEL, STSEL, RXINV
    sc_core::sc_time bit_time() const;

    static constexpr int tx_depth = 4;  // UNCONFIRMED (see Notes)
    static constexpr int rx_depth = 4;  // FAMILY

private:
    struct RxChar {
        std::uint16_t data = 0;
        bool ferr = false, perr = false;
    };

    bool enabled() const;      // UARTEN
    bool tx_enabled() const;   // UARTEN and UTXEN
    bool clock_running() const;  // BRG runs: not Sleep, not Idle with USIDL
    int tx_isel() const;
    int rx_isel() const;

    void on_mode_write(std::uint16_t old, const sc_core::sc_time& t);
    void on_sta_write(std::uint16_t old, std::uint16_t written, const sc_core::sc_time& t);
    void on_brg_write(const sc_core::sc_time& t);
    void on_txreg_write(const sc_core::sc_time& t);
    std::uint16_t on_rxreg_read(const sc_core::sc_time& t);

    // TX
    void sync_tx(const sc_core::sc_time& t);  // complete every frame that ended by t
    void start_next(const sc_core::sc_time& t);
    void finish_frame();
    void tx_event();
    void tx_reset();
    void drive_idle(const sc_core::sc_time& t);

    // RX
    void bind_rx();
    void rx_reset();
    void rx_push(const RxChar& c, const sc_core::sc_time& t);
    void rx_top_changed(const sc_core::sc_time& t);

    void update_status();
    void trace_fill(const sc_core::sc_time& t);
    void report_once(bool& flag, const sc_core::sc_time& t, const char* code, const std::string& msg);

    Context& ctx_;
    const int module_;
    const std::string src_;  // "U1"
    const int irq_rx_, irq_tx_, irq_er_;
    const int pps_tx_;
    Sfr& mode_;
    Sfr& sta_;
    Sfr& txreg_;
    Sfr& rxreg_;
    Sfr& brg_;

    // TX
    std::deque<std::uint16_t> tx_fifo_;
    bool tsr_busy_ = false;
    emu::UartFrame tsr_frame_{};
    sc_core::sc_time tsr_end_;
    emu::UartLine* tsr_line_ = nullptr;  // where the frame in the TSR goes (nullptr: nowhere)
    TimedEvent tx_done_;
    bool kernel_steps_ = true;  // see CpuStepped: false while the CPU steps the transmitter
    void wake_end();
    bool warned_unmapped_ = false, warned_no_listener_ = false, warned_isel11_ = false;
    int drive_state_ = -1;  // last peripheral_drive: -1 none, 0 low, 1 high

    struct BitCache {  // bit_time() for the settings it was computed with
        bool valid = false;
        bool brgh = false;
        std::uint16_t brg = 0;
        double fosc_hz = 0;
        sc_core::sc_time bit;
    };
    mutable BitCache bit_cache_;
    struct FrameCache {  // a frame's duration as sc_time, for the bit time and length it had
        bool valid = false;
        double bit_time_s = 0;
        int bits = 0;
        sc_core::sc_time duration;
    };
    FrameCache frame_cache_;
    // Where UxTX goes, as of Pins::routing_generation() tx_gen_ (0: not looked up yet).
    std::uint64_t tx_gen_ = 0;
    emu::Net* tx_net_ = nullptr;

    // RX
    std::uint64_t rx_gen_ = 0;  // Pins::routing_generation() when bind_rx last looked
    emu::Net* rx_net_ = nullptr;
    emu::UartLine* rx_line_ = nullptr;
    std::deque<RxChar> rx_fifo_;
    bool rsr_full_ = false;
    RxChar rsr_{};
    bool rx_active_ = false;        // a frame's start edge was seen and its end not yet
    bool rx_start_lost_ = false;    // that frame began while the receiver was stopped
    bool top_err_ = false;          // FERR|PERR of the current top, for the UxERIF edge
    bool wake_frame_ = false;       // the frame now on the line woke the part (WAKE): not received
    TimedEvent wake_clear_;  // the rising edge that clears WAKE
};

}  // namespace emu::mcu
