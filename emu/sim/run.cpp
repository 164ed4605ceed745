#include "run.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "emu/sim/board_session.hpp"
#include "emu/sim/live_uart.hpp"
#include "emu/sim/progress.hpp"
#include "emu/sim/checks.hpp"
#include "emu/mcu/pic24fj64gb004.hpp"
#include "emu/sim/perfetto_writer.hpp"
#include "emu/sim/vcd_writer.hpp"
#include "tools/host/plot.hpp"

namespace emu::sim {

using sc_core::sc_time;
using sc_core::SC_SEC;

namespace {

// How long past the scenario's duration a requested transfer may run on (an 8 MiB image
// takes 2.4 h at 9600 baud).
const sc_time kTransferCap(12 * 3600, SC_SEC);

// Ends the run at the scenario's duration — or later, while a transfer the PC asked for is
// still coming in (the scenario's duration is the recording time). The end is a real event so
// the CPU's poll fast-forward and Sleep see it coming.
struct RunControl : sc_core::sc_module {
    SC_HAS_PROCESS(RunControl);
    RunControl(sc_core::sc_module_name n, sc_time end, std::function<bool(const sc_time&)> keep_going)
        : sc_module(n), end_(end), keep_going_(std::move(keep_going)) {
        SC_METHOD(finish);
        sensitive << end_event_;
        dont_initialize();
        end_event_.notify(end_);
    }
    void finish() {
        const sc_time now = sc_core::sc_time_stamp();
        // A transfer in progress: look again in half a second, up to kTransferCap past the end.
        if (keep_going_ && keep_going_(now) && now < end_ + kTransferCap) {
            const sc_time step(0.5, SC_SEC);
            end_event_.notify(step);
            return;
        }
        sc_core::sc_stop();
    }
    sc_time end_;
    std::function<bool(const sc_time&)> keep_going_;
    sc_core::sc_event end_event_;
};

double us(const sc_time& t) { return t.to_seconds() * 1e6; }

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Wall and CPU time of a part of the run, summed over its laps (timing.json): on this shared
// machine the wall time of a step waits for the CPU, its CPU time does not.
struct Cost {
    double wall_s = 0, cpu_s = 0;
    struct Lap {
        explicit Lap(Cost& c) : into(c) {}
        Lap(const Lap&) = delete;
        Lap& operator=(const Lap&) = delete;
        Cost& into;
        std::chrono::steady_clock::time_point wall0 = std::chrono::steady_clock::now();
        std::clock_t cpu0 = std::clock();
        ~Lap() {
            into.wall_s += seconds_since(wall0);
            into.cpu_s += static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
        }
    };
};

// When the PC has sent its last host entry, seconds: entries go out back to back, an entry due
// while earlier bytes are still going out waits for them (board/serial_peer), 10 bit times a
// byte (8N1 at device.pc.baud).
double host_sending_end_s(const RunSpec& spec) {
    double tail = 0;
    for (const auto& h : spec.host) tail = std::max(tail, h.at_s) + 10.0 * h.bytes.size() / spec.pc_baud;
    return tail;
}

nlohmann::ordered_json findings_json(const Diagnostics& diag) {
    nlohmann::ordered_json j;
    j["errors"] = diag.errors();
    j["by_kind"] = nlohmann::ordered_json::object();
    for (const auto& [k, n] : diag.counts()) j["by_kind"][k] = n;
    auto list = nlohmann::ordered_json::array();
    for (const auto& f : diag.findings())
        list.push_back({{"t_s", f.t.to_seconds()}, {"severity", to_string(f.severity)}, {"source", f.source},
                        {"code", f.code}, {"message", f.message}});
    j["list"] = list;
    return j;
}

}  // namespace

namespace {
// The module's parameters with the values the run gave them (the rest at their defaults), as a
// scenario writes them: {"accel_bus": "mcu", "accel_odr_hz": 100, ...}.
nlohmann::ordered_json firmware_params_json(const mcu::FirmwareModule& fw, const mcu::FwParamValues& values) {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (const auto& p : mcu::read_fw_params(fw)) {
        double v = p.default_value;
        for (const auto& [name, value] : values)
            if (name == p.name) v = value;
        if (p.kind == mcu::FwParam::Kind::boolean) j[p.name] = v != 0;
        else if (p.kind == mcu::FwParam::Kind::word) j[p.name] = p.text(v);
        else if (p.kind == mcu::FwParam::Kind::integer) j[p.name] = static_cast<std::int64_t>(v);
        else j[p.name] = v;
    }
    return j;
}
}  // namespace

RunResult run(const RunSpec& spec, const std::string& staging_dir) {
    const auto wall0 = std::chrono::steady_clock::now();
    Diagnostics diag;
    diag.set_echo(spec.echo_findings);
    Trace trace;
    // Both spill sorted runs into the staging folder as the run goes (memory stays flat).
    VcdWriter vcd(staging_dir + "/.trace.vcd", spec.trace_spill_chunk ? spec.trace_spill_chunk : VcdWriter::kDefaultChunk,
                  spec.trace_window);
    if (spec.trace_vcd || spec.trace_logic) trace.add(&vcd);
    PerfettoWriter perfetto(staging_dir + "/.trace.json",
                            spec.trace_spill_chunk ? spec.trace_spill_chunk : PerfettoWriter::kDefaultChunk,
                            spec.trace_window);
    if (spec.trace_perfetto) trace.add(&perfetto);

    mcu::Clock clock;
    clock.sosc_crystal = spec.sosc_crystal;
    // Owned here, destroyed after the kernel has stopped.
    auto m = std::make_unique<mcu::Pic24fj64gb004>("mcu", diag, trace, clock, spec.firmware_path);
    // Before main() runs (and again after every reset's reload: FirmwareModule::load).
    m->cpu.firmware().set_params(spec.firmware_params);
    const nlohmann::ordered_json fw_params = firmware_params_json(m->cpu.firmware(), spec.firmware_params);
    const sc_time end(spec.duration_s, SC_SEC);
    m->ctx.horizon = end;
    m->cpu.set_ends_on_kernel_event(true);  // RunControl below stops the run with sc_stop at an event

    // The board, and what only it can say (summary sections, extra files).
    std::unique_ptr<BoardSession> board;
    if (spec.board == BoardKind::selftest) board = make_selftest_session(spec, *m, diag, trace);
    else board = make_imu_session(spec, *m, diag, trace);
    // A host entry due after duration_s is sent, and the run goes on for it (docs/scenarios.md,
    // duration_s): until it has gone out and the board's answer has come (2 s without a byte
    // from the board), or, for a `t`, until the transfer's END (transfer_pending).
    const double host_end_s = host_sending_end_s(spec);
    const bool host_after_end = host_end_s > spec.duration_s;
    if (board->may_extend() || host_after_end)
        m->ctx.horizon = end + kTransferCap + sc_time(1, SC_SEC);  // past RunControl's cap
    std::unique_ptr<Progress> progress;  // the line on stderr (emu/sim/progress.hpp)
    if (spec.progress)
        progress = std::make_unique<Progress>("progress", end, spec.progress_terminal,
                                              [&board] { return board->pc() ? static_cast<std::uint64_t>(board->pc()->received().size()) : 0; });
    RunControl control("run_control", end, [&board, host_end_s, host_after_end](const sc_time& now) {
        const double t = now.to_seconds();
        if (host_after_end && t < host_end_s) return true;  // the PC has still to send
        if (board->may_extend()) return board->transfer_pending(now);
        return host_after_end && t - std::max(host_end_s, board->last_rx_s()) < 2.0;
    });

    // The PC end on a live endpoint, and real-time pacing (emu run --uart, --realtime).
    std::unique_ptr<LiveUart> live;
    if (spec.live_uart.mode != LiveUartSpec::Mode::none || spec.live_uart.realtime > 0)
        live = std::make_unique<LiveUart>("live_uart", spec.live_uart, board->pc());

    // sc_stop() at the end of the run is the plan, not news.
    sc_core::sc_report_handler::set_actions("/OSCI/SystemC", sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
    const double setup_s = seconds_since(wall0);  // the firmware module loaded, the board built
    sc_core::sc_start();
    if (progress) progress->clear();
    const sc_time t_end = sc_core::sc_time_stamp();
    const double wall_s = seconds_since(wall0);

    RunResult r;
    r.uart = board->uart_received();
    const auto cs = m->cpu.stats();
    auto& s = r.summary;
    s["scenario"] = spec.name;
    s["seed"] = spec.seed;
    s["firmware"] = spec.firmware_label;
    if (!fw_params.empty()) s["firmware_params"] = fw_params;  // every parameter, as the run used it
    s["board"] = spec.board == BoardKind::selftest ? "selftest" : "imu";
    s["sim_time_s"] = t_end.to_seconds();
    s["recording_s"] = spec.duration_s;  // the run goes on past it while a requested transfer comes in
    auto& cpu = s["cpu"];
    cpu["sleep_fraction"] = t_end > sc_core::SC_ZERO_TIME ? cs.sleep / t_end : 0.0;
    cpu["idle_fraction"] = t_end > sc_core::SC_ZERO_TIME ? cs.idle / t_end : 0.0;
    cpu["isr"] = nlohmann::ordered_json::object();
    for (const auto& [name, st] : cs.isr) {
        cpu["isr"][name] = {{"count", st.count},
                            {"mean_us", st.count ? us(st.total) / static_cast<double>(st.count) : 0.0},
                            {"max_us", us(st.max)},
                            {"mean_latency_us", st.count ? us(st.total_latency) / static_cast<double>(st.count) : 0.0},
                            {"max_latency_us", us(st.max_latency)},
                            {"first_s", st.first.to_seconds()}};
        // After a reset the firmware's time base starts again: the first entry after each start.
        if (st.first_per_start.size() > 1) {
            auto& starts = cpu["isr"][name]["first_per_start_s"] = nlohmann::ordered_json::array();
            for (const auto& t : st.first_per_start) starts.push_back(t.to_seconds());
        }
    }
    cpu["max_nesting"] = cs.max_nesting;
    cpu["wakeups"] = cs.wakeups;
    cpu["resets"] = cs.resets;
    cpu["wdt_resets"] = cs.wdt_resets;    // watchdog time-outs while running (RCON.WDTO resets)
    cpu["wdt_wakeups"] = cs.wdt_wakeups;  // and in Sleep/Idle (a wake-up, no reset)
    cpu["sfr_accesses"] = cs.sfr_accesses;
    cpu["crashed"] = cs.crashed;
    if (cs.crashed) cpu["crash"] = cs.crash;
    s["uart"] = {{"pc_received_bytes", r.uart.size()}, {"pc_framing_errors", board->uart_framing_errors()}};
    if (live) s["uart"]["live"] = live->summary();  // not deterministic: what came in came when it came
    board->summarize(s, t_end);
    s["findings"] = findings_json(diag);

    // The files first: the PC side and the plots read them from the staging folder.
    Cost files;  // writing the outputs the PC side does not make (truth.csv included)
    std::optional<Cost::Lap> files_lap(std::in_place, files);
    board->write_files(staging_dir, t_end);
    {
        std::ofstream f(staging_dir + "/uart.bin", std::ios::binary);
        f.write(reinterpret_cast<const char*>(r.uart.data()), static_cast<std::streamsize>(r.uart.size()));
    }
    if (spec.trace_perfetto) perfetto.write(staging_dir + "/trace.json", t_end, diag.findings());
    if (spec.trace_vcd || spec.trace_logic) {
        if (spec.trace_vcd) r.vcd_path = staging_dir + "/trace.vcd";
        vcd.write(r.vcd_path, spec.trace_logic ? staging_dir + "/trace_logic.vcd" : std::string(), t_end);
    }
    // truth.csv is written when the PC side first asks for it, keeping the rows it needs in
    // memory (no reading of the text back), or after it, if it did not ask.
    bool truth_written = false;
    host::TruthTable truth;
    files_lap.reset();
    Cost truth_in_pc;  // the part of the PC side's time that wrote truth.csv
    host::RunInMemory mem;
    mem.uart = &r.uart;
    mem.flash = board->flash_image();
    mem.truth = [&](double keep_to_s) -> host::TruthTable& {
        if (!truth_written) {
            const Cost::Lap lap{truth_in_pc};
            truth_written = true;
            board->write_truth(staging_dir, t_end, &truth, keep_to_s);
        }
        return truth;
    };
    Cost pc;  // the PC side (decode, fuse, score) and the plots
    std::optional<Cost::Lap> pc_lap(std::in_place, pc);
    if (spec.board == BoardKind::imu && spec.analysis) {
        host::PipelineOptions po = spec.pipeline;
        if (cs.isr.count("T1")) {
            po.fallback_offset_s = cs.isr.at("T1").first.to_seconds();
            const auto& f = cs.isr.at("T1").first_per_start;
            for (std::size_t i = 1; i < f.size(); ++i) po.restart_first_tick_s.push_back(f[i].to_seconds());
        }
        if (progress) progress->stage("simulation done; the PC side: decode, calibrate, fuse, score");
        try {
            const auto pj = host::run_pipeline(staging_dir, po, &mem);
            for (const auto& [k, v] : pj.items()) s[k] = v;
        } catch (const std::exception& e) {
            // The run's own outputs stand; the PC side says what it could not do.
            s["pc"] = {{"error", e.what()}};
            std::fprintf(stderr, "emu: the PC side (decode, fuse, score) failed: %s\n", e.what());
        }
    }
    pc_lap.reset();
    if (!truth_written) {
        const Cost::Lap lap{files};
        truth_written = true;
        board->write_truth(staging_dir, t_end, nullptr, 0);
    }
    truth = host::TruthTable{};  // the PC side is done with it
    pc_lap.emplace(pc);
    if (spec.plots) {
        if (progress) progress->stage("plots");
        try {
            const auto rep = host::make_plots(staging_dir, staging_dir + "/plots");
            s["plots"] = rep.written.size();
        } catch (const std::exception& e) {
            s["plots"] = {{"error", e.what()}};
            std::fprintf(stderr, "emu: --plots: %s\n", e.what());
        }
    }
    pc_lap.reset();
    pc.wall_s -= truth_in_pc.wall_s;
    pc.cpu_s -= truth_in_pc.cpu_s;
    files.wall_s += truth_in_pc.wall_s;
    files.cpu_s += truth_in_pc.cpu_s;

    s["checks"] = evaluate_checks(s, spec.expect, spec.inclination_beats);
    bool checks_pass = true;
    for (const auto& [name, c] : s["checks"].items()) checks_pass = checks_pass && c["pass"].get<bool>();
    // Error findings fail a run, unless the scenario says how many it expects
    // (expect.findings_errors: a test that provokes a brown-out on purpose).
    const bool errors_ok = spec.expect.count("findings_errors") ? true : diag.errors() == 0;
    r.ok = !cs.crashed && errors_ok && checks_pass;
    s["ok"] = r.ok;

    r.timing = {{"wall_time_s", wall_s},
                {"sim_time_s", t_end.to_seconds()},
                {"speed_x", wall_s > 0 ? t_end.to_seconds() / wall_s : 0.0},
                {"fast_forwards", cs.fast_forwards},
                {"kernel_syncs", cs.syncs},
                {"loop_periods_skipped", m->cpu.loops_skipped()},  // docs/performance.md, issue #12
                {"pc_wall_time_s", pc.wall_s},
                {"pc_cpu_time_s", pc.cpu_s},
                {"setup_wall_time_s", setup_s},
                {"files_wall_time_s", files.wall_s},
                {"files_cpu_time_s", files.cpu_s}};
    {
        std::ofstream f(staging_dir + "/summary.json");
        f << s.dump(2) << "\n";
    }
    {
        std::ofstream f(staging_dir + "/timing.json");
        f << r.timing.dump(2) << "\n";
    }
    return r;
}

}  // namespace emu::sim
