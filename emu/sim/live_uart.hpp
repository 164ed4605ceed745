// The PC end of the board's RS-232 link (the SP3232's far side) on a live endpoint, so that a
// person or a program can talk to the running firmware (`emu run --uart pty|tcp:PORT|stdio`),
// and real-time pacing (`--realtime [FACTOR]`) so that a person can keep up with it.
//
// - What the board sends to the PC (board/serial_peer's bytes, at the end of each frame's stop
//   bit) is written to the endpoint as it arrives. A full endpoint (nobody reading the pty, a
//   slow client) drops bytes, counted: the simulation never waits for a reader. uart.bin keeps
//   every byte whatever the endpoint did.
// - What comes in from the endpoint is sent to the board by the same PC model (SerialPeer's
//   send_at, at the PC's baud, 8N1 frames) at the simulated time it is read: the endpoint is
//   looked at every kPollPeriod of simulated time, about five characters at 9600 baud.
// - Pacing: with a factor F, simulated time runs at most F times as fast as the wall clock
//   (F = 1: real time). Without it the simulation runs as fast as it can, and what a program
//   sends is taken at whatever simulated time it arrives.
// - The scenario's scripted `host:` entries go out as before, beside the live input.
//
// A live run is not deterministic (input arrives when it arrives); with no input its outputs
// are those of the run without --uart (the poll events change no simulated behaviour:
// tests/cli/test_live_uart.cpp checks it).
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>
#include <systemc>

#include "emu/board/serial_peer.hpp"
#include "emu/sim/live_uart_spec.hpp"

namespace emu::sim {

class LiveUart : public sc_core::sc_module {
public:
    static constexpr double kPollPeriod_s = 0.005;

    SC_HAS_PROCESS(LiveUart);
    // Opens the endpoint (a tcp endpoint waits here for its client); throws std::runtime_error
    // when it cannot. `peer` may be null with mode none (pacing only).
    LiveUart(sc_core::sc_module_name name, const LiveUartSpec& spec, board::SerialPeer* peer);
    ~LiveUart() override;

    // summary.json's uart.live: what went each way and what was dropped.
    nlohmann::ordered_json summary() const;

private:
    void poll_thread();
    void to_endpoint(std::uint8_t byte);
    void pace(const sc_core::sc_time& now);
    void close_endpoint();

    LiveUartSpec spec_;
    board::SerialPeer* peer_;
    int in_fd_ = -1, out_fd_ = -1;  // the endpoint (the same fd for pty and tcp)
    int slave_fd_ = -1;             // pty: our own handle on the slave, so that output waits for a reader
    std::string where_;             // the pty's path or the tcp address, for the summary
    bool input_open_ = true;
    bool restore_tty_ = false;
    std::unique_ptr<unsigned char[]> saved_tty_;  // struct termios of stdin
    std::chrono::steady_clock::time_point wall0_;
    std::uint64_t to_pc_ = 0, dropped_ = 0, from_pc_ = 0;
};

}  // namespace emu::sim
