// One emulation run from start to end: build the board, run the firmware for the scenario's
// duration while the host script talks to it, then write the output files. The CLI
// (tools/emu) turns a scenario file into a RunSpec; tests build RunSpecs directly.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "emu/board/imu_board.hpp"
#include "emu/mcu/fw_params.hpp"
#include "emu/sim/live_uart_spec.hpp"
#include "emu/sim/trace_window.hpp"
#include "tools/host/pipeline.hpp"
#include "models/motion/trajectory.hpp"

namespace emu::sim {

struct HostSend {
    double at_s;
    std::vector<std::uint8_t> bytes;
};

// Which board the firmware runs on: the self-test board (an I2C register target, a JEDEC SPI
// device, an LED) or the seed's IMU board with its chips and the wearer's motion.
enum class BoardKind { selftest, imu };

struct RunSpec {
    std::string name = "run";
    BoardKind board = BoardKind::imu;
    board::ImuBoardConfig imu;                   // board: imu
    std::string preset = "seed_board";           // device.preset, for the summary
    std::vector<motion::SegmentSpec> motion;     // empty: the board lies still, face up
    motion::Mount mount;
    std::string base_dir;                        // where relative paths in the scenario start
    std::string flash_image_in;                  // device.flash.image: start from this 8 MiB file
    double truth_rate_hz = 100.0;
    // What the firmware is meant to configure (device.accel / device.gyro): reported next to
    // what it did configure, for the checks.
    double accel_odr_hz = 100, accel_range_g = 2, gyro_rate_hz = 100, gyro_range_dps = 250;
    std::map<std::string, double> expect;        // named checks and thresholds (emu/sim/checks.hpp)
    // expect.inclination_beats: the baselines (host::baseline_filters()) the fused inclination
    // RMSE must be strictly below (emu/sim/checks.hpp, kInclinationBeats).
    std::vector<std::string> inclination_beats;
    double duration_s = 1.0;
    std::uint64_t seed = 0;
    std::string firmware_path;   // resolved path of the firmware module
    std::string firmware_label;  // as the scenario named it (for the summary)
    // firmware.params and the device keys mapped onto them (tools/emu/scenario_firmware.cpp),
    // set in the module after every load, before main(); the rest keep their defaults.
    mcu::FwParamValues firmware_params;
    std::vector<HostSend> host;  // what the PC sends over the UART, and when
    double pc_baud = 9600.0;
    bool sosc_crystal = true;
    bool trace_vcd = false;
    bool trace_perfetto = false;  // trace.json (Chrome trace events, Perfetto)
    bool trace_logic = false;     // trace_logic.vcd: trace.vcd with vectors split into bits (sigrok)
    TraceWindow trace_window;     // --trace-window: the part of the run the traces cover
    // Changes a trace writer keeps in memory before it spills a sorted run to the staging
    // folder; 0: the writers' defaults. Tests make it tiny to check the output does not change.
    std::size_t trace_spill_chunk = 0;
    bool progress = false;       // progress line on stderr (emu/sim/progress.hpp; the CLI's default, not with -q)
    bool progress_terminal = false;  // stderr is a terminal: one line redrawn (else a line every few seconds)
    bool echo_findings = false;  // print findings to stderr as they happen
    // The PC side after the run (tools/host/pipeline.hpp: decode, fuse, score against the
    // truth), IMU board only; the scenario's `analysis:` section.
    bool analysis = true;
    host::PipelineOptions pipeline;
    bool plots = false;          // PNG figures into plots/ (tools/host/plot.hpp; needs gnuplot)
    // emu run --uart / --realtime: the PC end on a live endpoint, real-time pacing (live_uart.hpp).
    LiveUartSpec live_uart;
};

struct RunResult {
    nlohmann::ordered_json summary;   // deterministic: same spec, same bytes
    nlohmann::ordered_json timing;    // host-dependent: wall time, speed
    std::vector<std::uint8_t> uart;   // every byte the PC received
    std::string vcd_path;             // where the VCD was written (inside the staging dir)
    bool ok = false;
};

// Runs spec. Output files go to staging_dir (created by the caller); returns the result.
// SystemC elaborates once per process: call run() once per process.
RunResult run(const RunSpec& spec, const std::string& staging_dir);

}  // namespace emu::sim
