// emu: the command line. `emu run SCENARIO` runs firmware on the emulated board and writes
// the output files; see `emu --help` and docs/.
#include <cstdlib>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <systemc>

#include "cmd_check.hpp"
#include "did_you_mean.hpp"
#include "cmd_sweep.hpp"
#include "host_commands.hpp"
#include "scenario.hpp"
#include "staging_guard.hpp"
#include "emu/sim/live_uart_spec.hpp"
#include "emu/sim/run.hpp"

namespace fs = std::filesystem;

namespace {

constexpr const char* kDescription =
    "emu: a deterministic co-simulator for the PIC24FJ64GB004 motion logger.\n"
    "Runs the device's C firmware, compiled for this machine, against the emulated\n"
    "MCU (Timer1, I2C, SPI, UART, pins, ADC) and the board's chips (MMA8451Q, IMU-3000,\n"
    "SST25VF064C), with the wearer's motion from a scenario file, and reports ISR and\n"
    "sleep timing, FIFO use, flash hazards, power and what reached the PC.\n\n"
    "Examples:\n"
    "  emu run scenarios/walk.yaml                  run a scenario, outputs in out/walk/\n"
    "  emu run scenarios/walk.yaml --out /tmp/w --trace vcd\n"
    "                                               also write trace.vcd (open with gtkwave)\n"
    "  emu run scenarios/walk.yaml --firmware build/my_fw.so\n"
    "                                               run your own firmware module\n"
    "  emu run scenarios/walk.yaml --set device.preset=ideal --set duration_s=10\n"
    "                                               change any scenario key\n"
    "  emu run scenarios/fall_forward.yaml           other scenarios: ls scenarios/\n"
    "  emu sweep sweeps/clock_drift.yaml -j 2         run a scenario over a grid of key values\n"
    "                                               (sweep.csv and plots; docs/sweeps.md)\n";

// Every file `emu run` may write into --out.
constexpr const char* kOutputFiles[] = {"summary.json", "timing.json",     "uart.bin",        "trace.vcd",
                                        "trace_logic.vcd",
                                        "flash.bin",    "truth.csv",       "truth_accel.csv", "truth_gyro.csv",
                                        "trace.json",   "imu.csv",         "ticks.csv",       "orientation.csv",
                                        "orientation_gyro.csv", "motion.csv", "plots"};

void print_table(std::FILE* f, const nlohmann::ordered_json& s, const nlohmann::ordered_json& timing, const std::string& out) {
    std::fprintf(f, "emu run: %s (firmware %s, seed %llu)\n", s["scenario"].get<std::string>().c_str(),
                s["firmware"].get<std::string>().c_str(), static_cast<unsigned long long>(s["seed"].get<std::uint64_t>()));
    std::fprintf(f, "  simulated       %10.3f s in %.3f s wall (%.0fx real time)\n", s["sim_time_s"].get<double>(),
                timing["wall_time_s"].get<double>(), timing["speed_x"].get<double>());
    std::fprintf(f, "  CPU asleep      %10.1f %%   idle %.1f %%\n", 100 * s["cpu"]["sleep_fraction"].get<double>(),
                100 * s["cpu"]["idle_fraction"].get<double>());
    for (const auto& [name, isr] : s["cpu"]["isr"].items())
        std::fprintf(f, "  ISR %-10s  %10llu x   mean %.1f us   max %.1f us\n", name.c_str(),
                    static_cast<unsigned long long>(isr["count"].get<std::uint64_t>()), isr["mean_us"].get<double>(),
                    isr["max_us"].get<double>());
    if (s.contains("fifo")) {
        std::fprintf(f, "  FIFO accel      %10d max fill (of 32)   %llu overflows\n", s["fifo"]["accel"]["max_fill"].get<int>(),
                    static_cast<unsigned long long>(s["fifo"]["accel"]["overflows"].get<std::uint64_t>()));
        std::fprintf(f, "  FIFO gyro       %10llu samples          %llu overflows\n",
                    static_cast<unsigned long long>(s["fifo"]["gyro"]["samples"].get<std::uint64_t>()),
                    static_cast<unsigned long long>(s["fifo"]["gyro"]["overflows"].get<std::uint64_t>()));
        std::fprintf(f, "  flash hazards   %10llu\n", static_cast<unsigned long long>(s["flash"]["hazard_count"].get<std::uint64_t>()));
        std::fprintf(f, "  mean current    %10.2f mA   battery life %.1f h\n", s["power"]["mean_current_ma"].get<double>(),
                    s["power"]["battery_life_h"].get<double>());
    }
    if (s.contains("pc") && s["pc"].contains("source")) {
        const auto& pc = s["pc"];
        // A rate is null when that sensor gave no samples (not measured).
        const auto rate = [&](const char* k) {
            return pc.contains(k) && pc[k].is_number() ? fmt::format("{:.2f}", pc[k].get<double>()) : std::string("n/a");
        };
        std::fprintf(f, "  PC decoded      %10llu ticks from %s   %s   rates %s / %s Hz (accel / gyro)\n",
                    static_cast<unsigned long long>(pc["ticks"].get<std::uint64_t>()), pc["source"].get<std::string>().c_str(),
                    pc["clean"].get<bool>() ? "clean" : "DAMAGED", rate("accel_rate_hz").c_str(), rate("gyro_rate_hz").c_str());
    } else if (s.contains("pc") && s["pc"].contains("error")) {
        std::fprintf(f, "  PC side         failed: %s\n", s["pc"]["error"].get<std::string>().c_str());
    }
    if (s.contains("orientation")) {
        const auto& o = s["orientation"];
        // "n/a" where a figure is undefined (the correlation of an angle that never moves).
        auto num = [](const nlohmann::ordered_json& j, int digits) {
            return j.is_number() ? fmt::format("{:.{}f}", j.get<double>(), digits) : std::string("n/a");
        };
        std::fprintf(f, "  %-26s roll  corr %s  rel RMS %s %%  RMSE %s deg\n", ("fused " + o["filter"].get<std::string>()).c_str(),
                    num(o["roll"]["corr"], 4).c_str(), num(o["roll"]["rel_rms_pct"], 1).c_str(), num(o["roll"]["rmse_deg"], 2).c_str());
        std::fprintf(f, "  %-26s pitch corr %s  rel RMS %s %%  RMSE %s deg\n", "", num(o["pitch"]["corr"], 4).c_str(),
                    num(o["pitch"]["rel_rms_pct"], 1).c_str(), num(o["pitch"]["rmse_deg"], 2).c_str());
        std::string base;
        if (o.contains("baselines"))
            for (const auto& [name, b] : o["baselines"].items())
                base += fmt::format("{}{} {}", base.empty() ? "" : ", ", name == "gyro" ? "gyro only" : name,
                                    num(b["inclination_rmse_deg"], 2));
        std::fprintf(f, "  inclination     %10s deg RMSE (%s deg)\n", num(o["inclination_rmse_deg"], 2).c_str(), base.c_str());
    }
    std::fprintf(f, "  UART to PC      %10llu bytes\n",
                static_cast<unsigned long long>(s["uart"]["pc_received_bytes"].get<std::uint64_t>()));
    std::fprintf(f, "  findings        %10zu (%llu errors)\n", s["findings"]["list"].size(),
                static_cast<unsigned long long>(s["findings"]["errors"].get<std::uint64_t>()));
    if (s["cpu"]["crashed"].get<bool>()) std::fprintf(f, "  CRASH           %s\n", s["cpu"]["crash"].get<std::string>().c_str());
    for (const auto& [name, c] : s["checks"].items()) {
        std::fprintf(f, "  check %-26s %s  %s (limit %g)%s\n", name.c_str(), c["pass"].get<bool>() ? "pass" : "FAIL",
                    c["value"].is_number() ? fmt::format("{:g}", c["value"].get<double>()).c_str() : "not measured",
                    c["threshold"].is_number() ? c["threshold"].get<double>() : std::nan(""),
                    c.contains("first_t_s") ? fmt::format("  first at t={:.6f} s", c["first_t_s"].get<double>()).c_str() : "");
    }
    std::fprintf(f, "  result          %s\n", s["ok"].get<bool>() ? "ok" : "FAILED");
    std::string files;
    for (const char* name : kOutputFiles)
        if (std::string(name) != "timing.json" && fs::exists(fs::path(out) / name))
            files += (files.empty() ? "" : ", ") + std::string(name);
    std::fprintf(f, "  outputs         %s/ (%s)\n", out.c_str(), files.c_str());
}

// --uart and --realtime as given (checked in run_command).
struct LiveOptions {
    std::string uart;
    std::string realtime;  // "" with realtime_given: the option without a value (1)
    bool realtime_given = false;
};

// Fills spec from the options; false (after printing why) when they are not valid.
bool read_live_options(const LiveOptions& o, emu::sim::LiveUartSpec& spec) {
    try {
        if (!o.uart.empty()) emu::sim::parse_live_uart(o.uart, spec);
    } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "emu run: %s\n", e.what());
        return false;
    }
    if (o.realtime_given) {
        char* end = nullptr;
        const double f = o.realtime.empty() ? 1.0 : std::strtod(o.realtime.c_str(), &end);
        if (!o.realtime.empty() && (*end != '\0' || !(f > 0) || f > 1e9)) {
            std::fprintf(stderr,
                         "emu run: --realtime %s: not a speed-up factor; give a number > 0 (1 = real time, 10 = ten "
                         "times as fast), or nothing for 1, after the scenario: emu run SCENARIO --realtime\n",
                         o.realtime.c_str());
            return false;
        }
        spec.realtime = f;
    }
    return true;
}

int run_command(const std::string& scenario_path, std::string out, const std::string& firmware,
                const std::vector<std::string>& traces, const std::string& trace_window, std::size_t trace_spill,
                const std::vector<std::string>& sets, bool quiet, bool plots, const LiveOptions& live) {
    emu::cli::Scenario sc;
    try {
        sc = emu::cli::load_scenario(scenario_path, firmware, sets);
    } catch (const emu::cli::ScenarioError& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 2;
    } catch (const std::exception& e) {  // a file system error the loader did not foresee
        std::fprintf(stderr, "%s: error: %s\n", scenario_path.c_str(), e.what());
        return 2;
    }
    for (const auto& t : traces) {
        if (t == "vcd") sc.spec.trace_vcd = true;
        else if (t == "logic") sc.spec.trace_logic = true;
        else if (t == "perfetto" || t == "json") sc.spec.trace_perfetto = true;
        else {
            std::fprintf(stderr, "emu run: --trace: unknown trace kind '%s' (kinds: vcd, logic, perfetto)\n", t.c_str());
            return 2;
        }
    }
    if (trace_spill) {
        if (traces.empty()) {
            std::fprintf(stderr, "emu run: --trace-spill needs --trace (vcd, logic or perfetto)\n");
            return 2;
        }
        sc.spec.trace_spill_chunk = trace_spill;
    }
    if (!trace_window.empty()) {
        if (traces.empty()) {
            std::fprintf(stderr, "emu run: --trace-window needs --trace (vcd, logic or perfetto): there is no trace to cut\n");
            return 2;
        }
        try {
            sc.spec.trace_window = emu::sim::parse_trace_window(trace_window);
        } catch (const std::invalid_argument& e) {
            std::fprintf(stderr, "emu run: %s\n", e.what());
            return 2;
        }
    }
    if (!read_live_options(live, sc.spec.live_uart)) return 2;
    const bool uart_on_stdio = sc.spec.live_uart.mode == emu::sim::LiveUartSpec::Mode::stdio;
    if (out.empty()) out = (fs::path("out") / sc.spec.name).string();
    // On stdio the terminal is the UART's: no progress line in the middle of the board's output.
    sc.spec.progress = !quiet && !uart_on_stdio;
    sc.spec.progress_terminal = isatty(2);
    sc.spec.echo_findings = !quiet;
    sc.spec.plots = plots;

    std::error_code ec;
    if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
        std::fprintf(stderr, "emu run: --out %s: is a file, not a folder; give a folder (it is created if missing)\n",
                     out.c_str());
        return 2;
    }
    // Outputs are written to a staging folder and moved into place at the end, so an
    // interrupted or failed run never leaves half-written files in --out; SIGINT, SIGTERM and
    // SIGHUP remove it (staging_guard.hpp).
    const fs::path staging = fs::path(out + fmt::format(".partial-{}", getpid()));
    fs::create_directories(staging, ec);
    if (ec) {
        std::fprintf(stderr, "emu run: cannot create %s: %s\n", staging.c_str(), ec.message().c_str());
        return 2;
    }
    emu::cli::StagingGuard guard(staging.string());
    emu::sim::RunResult r;
    try {
        r = emu::sim::run(sc.spec, staging.string());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "emu run: %s\n", e.what());
        fs::remove_all(staging, ec);
        return 2;
    }
    guard.hold();
    fs::create_directories(out, ec);
    // Outputs of an earlier run into the same folder go first, so that no file in it is from
    // another run (a trace.vcd left from a run with --trace, say).
    for (const char* name : kOutputFiles) fs::remove_all(fs::path(out) / name, ec);
    for (const auto& f : fs::directory_iterator(staging)) fs::rename(f.path(), fs::path(out) / f.path().filename(), ec);
    fs::remove_all(staging, ec);
    print_table(uart_on_stdio ? stderr : stdout, r.summary, r.timing, out);
    return r.ok ? 0 : 1;
}

}  // namespace

// After CLI11's own message on bad usage: the command or option the user probably meant
// (`emu rn`, `--firmwre`), since CLI11 only says what it did not expect.
static void suggest_for_typos(CLI::App& app, int argc, char** argv) {
    std::vector<std::string> commands;
    for (const auto* sub : app.get_subcommands([](CLI::App*) { return true; })) commands.push_back(sub->get_name());
    const auto chosen = app.get_subcommands();
    CLI::App* sub = chosen.empty() ? nullptr : chosen.front();
    std::vector<std::string> longs;  // the long options that apply: emu's own and the command's
    for (const CLI::App* owner : {static_cast<const CLI::App*>(&app), static_cast<const CLI::App*>(sub)}) {
        if (!owner) continue;
        for (const auto* opt : owner->get_options())
            for (const auto& l : opt->get_lnames()) longs.push_back(l);
    }
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (!sub && !a.empty() && a[0] != '-') {
            const std::string hint = emu::cli::did_you_mean(a, commands);
            std::fprintf(stderr, "emu: '%s' is not a command.%s Commands: ", a.c_str(), hint.c_str());
            for (std::size_t k = 0; k < commands.size(); ++k) std::fprintf(stderr, "%s%s", k ? ", " : "", commands[k].c_str());
            std::fprintf(stderr, "\n");
            return;
        }
        if (a.rfind("--", 0) != 0 || a.size() < 3) continue;
        const std::string name = a.substr(2, a.find('=') == std::string::npos ? std::string::npos : a.find('=') - 2);
        if (std::find(longs.begin(), longs.end(), name) != longs.end()) continue;
        const std::string n = emu::cli::nearest(name, longs);
        if (!n.empty())
            std::fprintf(stderr, "emu%s%s: no option --%s. Did you mean --%s?\n", sub ? " " : "",
                         sub ? sub->get_name().c_str() : "", name.c_str(), n.c_str());
    }
}

int sc_main(int argc, char** argv) {
    CLI::App app{kDescription, "emu"};
    app.set_version_flag("--version", "emu 0.1.0");
    app.require_subcommand(1);
    app.footer("Exit codes: 0 ok, 1 the run found errors (crash, protocol errors), 2 bad input.\n"
               "Docs: README.md, docs/scenarios.md (every key), docs/conventions.md (frames),\n"
               "docs/firmware.md, docs/chip-models.md, docs/model-status.md, docs/performance.md;\n"
               "the PC side: docs/decode.md, docs/filters.md, docs/metrics.md, docs/motion.md, docs/plots.md,\n"
               "docs/results.md, docs/design-space.md");

    std::string scenario, out, firmware;
    std::vector<std::string> traces, sets;
    std::string trace_window;
    std::size_t trace_spill = 0;
    LiveOptions live;
    bool quiet = false, plots = false;
    auto* run = app.add_subcommand("run", "Run a scenario on the emulated board and write its outputs.");
    run->add_option("scenario", scenario, "Scenario file (YAML), e.g. scenarios/walk.yaml")->required();
    run->add_option("--out,-o", out, "Output folder (default: out/<scenario name>). Gets summary.json, "
                                     "uart.bin (bytes the PC received), timing.json, flash.bin, "
                                     "truth*.csv (IMU board) and traces");
    run->add_option("--firmware", firmware, "Firmware module (.so built with emu_add_firmware) or name; "
                                            "overrides the scenario's firmware:");
    run->add_option("--trace", traces, "Traces to write, comma-separated: vcd (trace.vcd: pins, CPU state and IPL, for GTKWave), "
                                       "logic (trace_logic.vcd: the same with vectors split into 1-bit wires, for sigrok-cli and "
                                       "PulseView), "
                                       "perfetto (trace.json: ISR slices, sleep, I2C transactions, flash busy, FIFO and "
                                       "battery counters, findings, for ui.perfetto.dev)")
        ->delimiter(',');
    run->add_option("--trace-window", trace_window,
                    "FROM:TO in seconds (e.g. 10:20): the traces cover only this part of the run, starting "
                    "with every signal's value at FROM");
    run->add_option("--trace-spill", trace_spill,
                    "Changes a trace keeps in memory before it writes a sorted run to the output's staging "
                    "folder (default 262144 for VCD, 65536 for trace.json); the files are the same bytes "
                    "whatever it is")
        ->check(CLI::Validator(
            [](std::string& v) {
                return v.find_first_not_of("0123456789") == std::string::npos && v.find_first_not_of('0') != std::string::npos
                           ? std::string()
                           : "expected a whole number of changes, 1 or more (e.g. 100000), not '" + v + "'";
            },
            "CHANGES"));
    run->add_option("--set", sets, "Override a scenario key, e.g. --set device.accel.clock_ppm=20000 or a firmware parameter, "
                                   "--set firmware.params.accel_odr_hz=200 (emu fw info NAME lists them) "
                                   "(repeatable; applied after include:)");
    run->add_flag("--quiet,-q", quiet, "No progress line and no findings on stderr (the progress line: redrawn on a "
                                   "terminal, a line every 5 s otherwise)");
    run->add_flag("--plots", plots, "Also draw PNG figures into <out>/plots (orientation vs truth, errors, trace of P, "
                                    "samples per tick, FIFO/ISR timeline with --trace perfetto, motion): docs/plots.md");
    run->add_option("--uart", live.uart,
                    "Put the PC end of the board's serial link on a live endpoint, to talk to the running "
                    "firmware: pty (a pseudo-terminal; its path is printed: open it with picocom, screen or "
                    "pyserial), pty:LINK (also a symlink LINK to it), tcp:PORT (127.0.0.1:PORT, 0 = a free "
                    "port; the run waits for one client) or stdio (this terminal: keys go to the board, its "
                    "replies come out; the summary goes to stderr). docs/scenarios.md \"Live UART\"");
    run->add_option("--realtime", live.realtime,
                    "Pace the simulation at FACTOR times real time (no value: 1, real time), so that a person "
                    "can type at it; without it a run goes as fast as it can")
        ->expected(0, 1);
    run->footer("Examples:\n  emu run scenarios/walk.yaml --out out/walk --trace vcd\n"
                "  emu run scenarios/walk.yaml --set duration_s=600 --uart pty --realtime\n"
                "                       then in another terminal: picocom -b 9600 /dev/pts/N, type r, s or t");

    const emu::cli::HostCommand check = emu::cli::add_check_command(app);
    const emu::cli::HostCommand sweep = emu::cli::add_sweep_command(app);

    const std::vector<emu::cli::HostCommand> host = {
        emu::cli::add_decode_command(app), emu::cli::add_calibrate_command(app), emu::cli::add_fuse_command(app),
        emu::cli::add_score_command(app), emu::cli::add_motion_command(app), emu::cli::add_plot_command(app),
        emu::cli::add_results_command(app), emu::cli::add_tune_command(app), emu::cli::add_faults_command(app),
        emu::cli::add_fw_command(app), emu::cli::add_design_space_command(app)};

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        if (rc != 0) suggest_for_typos(app, argc, argv);
        return rc == 0 ? 0 : 2;
    }
    // Every command reports its own bad input; this is the net under them: an exception no
    // command foresaw is still bad input (exit 2 with its message), never an abort.
    try {
        if (*run) {
            live.realtime_given = run->count("--realtime") > 0;
            return run_command(scenario, out, firmware, traces, trace_window, trace_spill, sets, quiet, plots, live);
        }
        if (*check.sub) return check.run();
        if (*sweep.sub) return sweep.run();
        for (const auto& h : host)
            if (*h.sub) return h.run();
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "emu: error: out of memory (an input far larger than expected?)\n");
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "emu: error: %s\n", e.what());
        return 2;
    }
    return 2;
}

// Our own main() instead of the one in libsystemc: SystemC prints its banner before sc_main()
// unless SC_COPYRIGHT_MESSAGE=DISABLE is set, and a banner is noise in a tool's output.
int main(int argc, char** argv) {
    setenv("SC_COPYRIGHT_MESSAGE", "DISABLE", 1);
    return sc_core::sc_elab_and_sim(argc, argv);
}
