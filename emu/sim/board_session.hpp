// What a run needs from the board it runs on: the bytes the PC received, the board's sections
// of summary.json, and its extra output files (flash.bin, truth.csv). One per board kind:
// board_selftest.cpp, board_imu.cpp.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <systemc>

#include "emu/mcu/pic24fj64gb004.hpp"
#include "emu/sim/run.hpp"
#include "models/core/diagnostics.hpp"
#include "models/core/trace.hpp"
#include "tools/host/truth_table.hpp"

namespace emu::board {
class SerialPeer;
}

namespace emu::sim {

class BoardSession {
public:
    virtual ~BoardSession() = default;
    virtual std::vector<std::uint8_t> uart_received() const = 0;
    virtual std::uint64_t uart_framing_errors() const = 0;
    virtual void summarize(nlohmann::ordered_json& summary, const sc_core::sc_time& t_end) = 0;
    // Every output file but truth.csv (write_truth).
    virtual void write_files(const std::string& dir, const sc_core::sc_time& t_end) = 0;
    // Writes DIR/truth.csv, if the board has a truth, keeping its rows up to keep_to_s in
    // `kept` for the PC side (host::TruthTable); false: no truth (the file is not written).
    virtual bool write_truth(const std::string& /*dir*/, const sc_core::sc_time& /*t_end*/,
                             host::TruthTable* /*kept*/, double /*keep_to_s*/) {
        return false;
    }
    // The flash image (flash.bin's bytes), for the PC side; null: the board has no flash file.
    virtual const std::vector<std::uint8_t>* flash_image() const { return nullptr; }
    // When the PC received its last byte (seconds; -1: none yet).
    virtual double last_rx_s() const = 0;
    // Whether the PC is still receiving a transfer it asked for (the run then goes on).
    virtual bool transfer_pending(const sc_core::sc_time& /*now*/) const { return false; }
    // Whether the run may go on past its duration (a transfer was requested): the CPU's
    // poll-forever detection must then not take the duration for the end.
    virtual bool may_extend() const { return false; }
    // The PC end of the UART link (emu run --uart puts it on a live endpoint); null: none.
    virtual board::SerialPeer* pc() { return nullptr; }
};

std::unique_ptr<BoardSession> make_selftest_session(const RunSpec& spec, mcu::Pic24fj64gb004& mcu, Diagnostics& diag,
                                                    Trace& trace);
std::unique_ptr<BoardSession> make_imu_session(const RunSpec& spec, mcu::Pic24fj64gb004& mcu, Diagnostics& diag,
                                               Trace& trace);

}  // namespace emu::sim
