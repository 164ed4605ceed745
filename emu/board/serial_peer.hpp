// The PC at the far end of the RS-232 link (through the board's SP3232): a UART with its own
// format that records what the MCU sends and sends what a host script schedules.
//
// Notes (what this model simplifies):
// - Frame level, like the MCU UART (models/core/uart.hpp): the peer decodes each frame the MCU
//   sends with its own format (uart_decode), so a baud mismatch gives wrong bytes and framing
//   errors, as a terminal program would show; received bytes are stamped with the frame's end.
// - The SP3232 level shifter inverts twice (TTL to RS-232 and back) and adds no delay here, so
//   the peer sits logically on the MCU's TTL nets. Its polarity is UartFormat::inverted.
// - Bytes go out in the order of send_at calls, back to back at the peer's baud (no gap between
//   stop and the next start); a send_at whose time falls inside earlier scheduled output waits
//   for it, like a serial port's transmit queue. One event per frame.
// - No flow control (RTS/CTS), no break sending, no receive buffer limit.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include <systemc>

#include "models/core/diagnostics.hpp"
#include "models/core/net.hpp"
#include "models/core/uart.hpp"

namespace emu::board {

class SerialPeer : public sc_core::sc_module, public emu::UartReceiver {
public:
    struct Byte {
        sc_core::sc_time t;          // end of the frame's stop bit
        std::uint16_t data = 0;
        bool framing_error = false;
        bool parity_error = false;
        bool is_break = false;
    };

    // Every byte received, held compactly: a full_flash transfer is 7.7 M bytes, which as one
    // Byte each (16 bytes) was the largest single holder of that run's memory. Data and flags
    // take two bytes per byte; the times are runs of frames that follow one another at one
    // spacing (a back-to-back transfer is one run), exact in the kernel's integer time units.
    class ReceivedLog {
    public:
        void push_back(const Byte& b);
        std::size_t size() const { return codes_.size(); }
        bool empty() const { return codes_.empty(); }
        Byte operator[](std::size_t i) const;
        Byte back() const { return (*this)[codes_.size() - 1]; }
        std::vector<std::uint8_t> data_bytes() const;  // the low 8 bits of each, in order
        // In order, each Byte made on the fly (for range-for).
        struct const_iterator {
            const ReceivedLog* log;
            std::size_t i;
            Byte operator*() const { return (*log)[i]; }
            const_iterator& operator++() { return ++i, *this; }
            bool operator!=(const const_iterator& o) const { return i != o.i; }
        };
        const_iterator begin() const { return {this, 0}; }
        const_iterator end() const { return {this, codes_.size()}; }

    private:
        struct Run {
            std::size_t first;               // index of its first byte
            sc_core::sc_time::value_type t0;  // that byte's time
            sc_core::sc_time::value_type step = 0;  // the spacing (0 while the run has one byte)
        };
        std::vector<std::uint16_t> codes_;  // data (9 bits) | framing << 9 | parity << 10 | break << 11
        std::vector<Run> runs_;
    };

    SC_HAS_PROCESS(SerialPeer);
    // mcu_tx: the net the MCU transmits on (the peer listens); mcu_rx: the net the MCU receives
    // on (the peer sends). UartLines are attached to them if they have none.
    SerialPeer(sc_core::sc_module_name name, emu::Net& mcu_tx, emu::Net& mcu_rx,
               emu::UartFormat format = {}, emu::Diagnostics* diag = nullptr);

    const emu::UartFormat& format() const { return format_; }
    // Takes effect for frames received from now on and frames not yet started.
    void set_format(const emu::UartFormat& f) { format_ = f; }

    // Schedules bytes to go out back to back from time t (>= now; earlier means now).
    void send_at(const sc_core::sc_time& t, std::vector<std::uint8_t> bytes);
    void send_at(const sc_core::sc_time& t, const std::string& text) {
        send_at(t, std::vector<std::uint8_t>(text.begin(), text.end()));
    }
    // When everything scheduled so far has been sent (now, or earlier, if nothing is pending).
    sc_core::sc_time idle_at() const { return tail_end_; }
    std::uint64_t bytes_sent() const { return sent_; }

    // Everything received, in order.
    const ReceivedLog& received() const { return received_; }
    // When the last byte arrived, seconds; -1 before the first.
    double last_received_s() const { return received_.empty() ? -1.0 : received_.back().t.to_seconds(); }
    std::vector<std::uint8_t> received_bytes() const;  // data only (low 8 bits)
    // Bytes whose stop bit read as space; a break counts here too (a PC UART flags both).
    std::uint64_t framing_errors() const { return framing_errors_; }
    std::uint64_t parity_errors() const { return parity_errors_; }
    std::uint64_t breaks() const { return breaks_; }
    // Called for each received byte (a host script reacting to the MCU).
    std::function<void(const Byte&)> on_byte;

    // emu::UartReceiver
    void uart_frame(const emu::UartFrame& f) override;

private:
    void on_event();
    void schedule();

    emu::UartFormat format_;
    emu::Diagnostics* diag_;
    emu::UartLine& rx_line_;  // MCU TX: we listen
    emu::UartLine& tx_line_;  // MCU RX: we send
    std::string tx_net_name_;

    struct Pending {
        sc_core::sc_time start;
        std::uint8_t data;
    };
    std::deque<Pending> queue_;
    bool in_flight_ = false;
    emu::UartFrame current_{};
    sc_core::sc_time current_end_;
    sc_core::sc_time tail_end_;
    sc_core::sc_event next_;
    std::uint64_t sent_ = 0;

    ReceivedLog received_;
    std::uint64_t framing_errors_ = 0, parity_errors_ = 0, breaks_ = 0;
};

}  // namespace emu::board
