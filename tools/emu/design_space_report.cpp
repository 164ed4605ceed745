// docs/design-space.md from the study's sweeps (design_space.hpp). Each question has a table of
// the measured figures, a plot, and a conclusion whose sentences are computed here from the
// numbers by the rule printed with it; the last section gathers the choices. Nothing here is a
// measured value written by hand: the only constants are the seed's own choices (its thesis and
// firmware: ±250 °/s, 100 Hz with a 0.1 s tick, a page program per sample with a chip erase at
// every start, the accelerometer on the MCU's bus) and the IMU-3000's sensitivities.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "design_space.hpp"
#include "design_space_plots.hpp"
#include "tools/host/plot.hpp"
#include "tools/host/plot_gnuplot.hpp"
#include "tools/host/spawn.hpp"

namespace emu::cli::design {
namespace {

using host::plot::gp_string;

std::string f(double v, int digits) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : "—"; }
std::string n(double v) { return std::isfinite(v) ? fmt::format("{:.0f}", v) : "—"; }
std::string pct(double a, double b) { return fmt::format("{:+.1f} %", 100.0 * (a - b) / b); }

// IMU-3000 sensitivity per FS_SEL (datasheet table "Gyro sensitivity": 131, 65.5, 32.8, 16.4 LSB/(°/s)).
double lsb_per_dps(const std::string& range) {
    if (range == "250") return 131;
    if (range == "500") return 65.5;
    if (range == "1000") return 32.8;
    return 16.4;
}

const std::vector<std::string> kRanges = {"250", "500", "1000", "2000"};
const std::vector<std::pair<std::string, std::string>> kClipScenarios = {
    {"gyro_range_fall_forward", "fall forward"},
    {"gyro_range_fall_lateral", "fall sideways"},
    {"gyro_range_turn", "fast turns"},
    {"gyro_range_broad07", "BROAD 07"}};
const std::vector<std::string> kOdrs = {"50", "100", "200", "400"};
const std::vector<std::string> kTicks = {"1637", "3276", "6552"};
constexpr double kMinMarginSamples = 8;  // a quarter of the 32-sample FIFO
constexpr double kMinOdrHz = 100;        // the gyro's rate: an accelerometer sample for each gyro sample

double tick_s(const std::string& pr1) { return (std::stod(pr1) + 1) / 32768.0; }

const Sweep& get(const std::map<std::string, Sweep>& s, const std::string& name) {
    const auto it = s.find(name);
    if (it == s.end()) throw std::runtime_error("design-space: sweep " + name + " was not run");
    return it->second;
}

// --- 1. Gyro range --------------------------------------------------------------------------
std::string gyro_section(const std::map<std::string, Sweep>& s, Plots& plots, const std::string& fig_dir, Choice& c) {
    const std::string key = "device.gyro.range_dps";
    const Sweep& walk = get(s, "gyro_range_walk");
    std::string md = "## 1. Gyro range: ±250, 500, 1000 or 2000 °/s\n\n";
    md += "Each scenario at each IMU-3000 full scale (DLPF_FS.FS_SEL; `device.gyro.range_dps`): the falls of "
          "`scenarios/fall_forward.yaml` (30 s) and `fall_lateral.yaml` (25 s), the fast turns of "
          "`sweeps/design/turn_fast.yaml` (14 s: turns at 300, 600 and 1200 °/s on a waist sloping 20°), BROAD's "
          "fast-rotation trial 07 replayed from its optical truth (`sweeps/design/broad07_replay.yaml`, its first "
          "30 s), and the cost side: the minute of `scenarios/walk.yaml`, where no range clips. Clipped = gyro "
          "samples the PC decoded at full scale; inclination error = the fused (robust filter, calibrated) "
          "inclination against the truth, RMS over the run.\n\n";
    md += "| range | LSB per °/s |";
    for (const auto& sc : kClipScenarios) md += " clipped: " + sc.second + " |";
    for (const auto& sc : kClipScenarios) md += " incl. error: " + sc.second + " |";
    md += " incl. error: walk |\n|---|---|";
    for (std::size_t i = 0; i < 2 * kClipScenarios.size() + 1; ++i) md += "---|";
    md += "\n";
    std::map<std::string, double> clipped, mean_incl;
    std::string dat_clip, dat_incl;
    for (const auto& r : kRanges) {
        md += fmt::format("| ±{} | {} |", r, lsb_per_dps(r));
        double clip = 0, incl = 0;
        dat_clip += r;
        dat_incl += r;
        for (const auto& sc : kClipScenarios) {
            const double v = get(s, sc.first).at({{key, r}}).figure("samples_clipped_gyro");
            clip += v;
            md += " " + n(v) + " |";
            dat_clip += fmt::format(" {}", v);
        }
        for (const auto& sc : kClipScenarios) {
            const double v = get(s, sc.first).at({{key, r}}).figure("inclination_rmse_deg");
            incl += v;
            md += " " + f(v, 2) + "° |";
            dat_incl += fmt::format(" {}", v);
        }
        const double w = walk.at({{key, r}}).figure("inclination_rmse_deg");
        incl += w;
        md += " " + f(w, 4) + "° |\n";
        dat_incl += fmt::format(" {}\n", w);
        dat_clip += "\n";
        clipped[r] = clip;
        mean_incl[r] = incl / (kClipScenarios.size() + 1);
    }
    md += "\n![clipped gyro samples and inclination error against the gyro range](design-space/gyro_range.png)\n\n";
    plots.png(fig_dir + "/gyro_range.png", 2);
    plots.gp += "$clip << EOD\n" + dat_clip + "EOD\n$incl << EOD\n" + dat_incl + "EOD\n";
    plots.gp += "set logscale x 2\nset xrange [200:2500]\nset xtics (250, 500, 1000, 2000)\nset grid\n"
                "set key top right\nset xlabel 'gyro range, ±°/s'\n";
    plots.gp += "set ylabel 'clipped gyro samples'\nplot";
    for (std::size_t i = 0; i < kClipScenarios.size(); ++i)
        plots.gp += fmt::format("{} $clip using 1:{} with linespoints lw 2 title {}", i ? "," : "", i + 2,
                                gp_string(kClipScenarios[i].second));
    plots.gp += "\nset logscale y\nset ylabel 'inclination error, RMS, °'\nplot";
    for (std::size_t i = 0; i <= kClipScenarios.size(); ++i)
        plots.gp += fmt::format("{} $incl using 1:{} with linespoints lw 2 title {}", i ? "," : "", i + 2,
                                gp_string(i < kClipScenarios.size() ? kClipScenarios[i].second : "walk"));
    plots.gp += "\n";
    plots.end();

    // The rule: among the ranges that clip no sample anywhere, the least mean inclination error
    // over the five scenarios; if every range clips, the one that clips least.
    std::string choice;
    for (const auto& r : kRanges)
        if (clipped[r] == 0 && (choice.empty() || mean_incl[r] < mean_incl[choice])) choice = r;
    const bool none_clean = choice.empty();
    if (none_clean)
        for (const auto& r : kRanges)
            if (choice.empty() || clipped[r] < clipped[choice]) choice = r;
    std::string narrowest;
    for (const auto& r : kRanges)
        if (narrowest.empty() && clipped[r] == 0) narrowest = r;
    md += "**Conclusion** (rule: among the ranges that clip no gyro sample in any of the four motions, the one with "
          "the least mean inclination error over all five scenarios; if every range clips, the one that clips "
          "least). ";
    std::string seed_clips;
    for (const auto& sc : kClipScenarios) {
        const double v = get(s, sc.first).at({{key, "250"}}).figure("samples_clipped_gyro");
        if (v > 0) seed_clips += fmt::format("{}{} on {}", seed_clips.empty() ? "" : ", ", n(v), sc.second);
    }
    md += seed_clips.empty() ? "The seed's ±250 °/s clips no sample here. "
                             : fmt::format("The seed's ±250 °/s clips {} samples ({}). ", n(clipped["250"]), seed_clips);
    md += narrowest.empty() ? "Every range clips some sample. "
                            : fmt::format("The narrowest range that clips none is ±{} °/s. ", narrowest);
    md += "Mean inclination error over the five scenarios:";
    for (const auto& r : kRanges) md += fmt::format(" ±{}: {}°{}", r, f(mean_incl[r], 3), r == kRanges.back() ? "." : ",");
    const double w_choice = walk.at({{key, choice}}).figure("inclination_rmse_deg"),
                 w_seed = walk.at({{key, "250"}}).figure("inclination_rmse_deg");
    md += fmt::format(" **Choice: ±{} °/s**{}; on the walk, where nothing clips, it costs {:+.4f}° of inclination "
                      "error against ±250 ({}° against {}°: a step of 1/{} instead of 1/131 °/s).\n\n",
                      choice, none_clean ? " (every range clips: the fewest clipped samples)" : "",
                      w_choice - w_seed, f(w_choice, 4), f(w_seed, 4), lsb_per_dps(choice));
    c = {"gyro range", "±250 °/s", fmt::format("±{} °/s", choice),
         fmt::format("clipped samples {} → {}; mean inclination error {}° → {}°", n(clipped["250"]), n(clipped[choice]),
                     f(mean_incl["250"], 3), f(mean_incl[choice], 3))};
    return md;
}

// --- 2. Accelerometer ODR x tick period -------------------------------------------------------
std::string odr_section(const Sweep& s, Plots& plots, const std::string& fig_dir, Choice& c) {
    const std::string ko = "device.accel.odr_hz", kt = "firmware.params.tick_pr1";
    std::string md = "## 2. Accelerometer ODR × tick period\n\n";
    md += "20 s of `scenarios/walk.yaml` (seed_board preset: the accelerometer's clock 10 % fast) at each MMA8451Q "
          "output data rate (CTRL_REG1.DR; `device.accel.odr_hz`) and Timer1 period (`firmware.params.tick_pr1`: a "
          "tick every (PR1 + 1)/32768 s). FIFO margin = samples left in the 32-sample FIFO at its fullest; battery "
          "life at the run's mean current (the 5-cell pack, docs/scenarios.md).\n\n";
    md += "| ODR | tick | accel FIFO margin | accel overflows | gyro FIFO margin | longest ISR | sleep | mean current "
          "| battery life | lost ticks |\n|---|---|---|---|---|---|---|---|---|---|\n";
    std::string dat;
    for (const auto& t : kTicks) {
        for (const auto& o : kOdrs) {
            const Point& p = s.at({{ko, o}, {kt, t}});
            if (p.status == "refused") {
                md += fmt::format("| {} Hz | {} s | refused by the firmware: a tick's samples do not fit the FIFO "
                                  "||||||||\n", o, f(tick_s(t), 3));
                dat += fmt::format("{} nan nan nan\n", o);
                continue;
            }
            md += fmt::format("| {} Hz | {} s | {} | {} | {} B | {} µs | {} % | {} mA | {} h | {} |\n", o, f(tick_s(t), 3),
                              n(p.figure("fifo_accel_margin")), n(p.figure("fifo_accel_overflows")),
                              n(p.figure("fifo_gyro_margin_bytes")), n(p.figure("max_isr_us")),
                              f(100 * p.figure("sleep_fraction"), 1), f(p.figure("mean_current_ma"), 3),
                              f(p.figure("battery_life_h"), 2), n(p.figure("lost_ticks")));
            dat += fmt::format("{} {} {} {}\n", o, p.figure("fifo_accel_margin"), p.figure("battery_life_h"),
                               p.figure("max_isr_us"));
        }
        dat += "\n\n";  // a gnuplot data set per tick period (index)
    }
    md += "\n![FIFO margin, battery life and longest ISR against the ODR, a line per tick period](design-space/odr_tick.png)\n\n";
    plots.png(fig_dir + "/odr_tick.png", 3);
    plots.gp += "$odr << EOD\n" + dat + "EOD\n";
    plots.gp += "set datafile missing 'nan'\nset logscale x 2\nset xrange [40:500]\nset xtics (50, 100, 200, 400)\nset grid\nset key bottom left\n"
                "set xlabel 'accelerometer ODR, Hz'\n";
    const char* ylabels[] = {"accel FIFO margin, samples", "battery life, h", "longest ISR, µs"};
    for (int col = 0; col < 3; ++col) {
        plots.gp += fmt::format("set ylabel {}\nplot", gp_string(ylabels[col]));
        for (std::size_t i = 0; i < kTicks.size(); ++i)
            plots.gp += fmt::format("{} $odr index {} using 1:{} with linespoints lw 2 title {}", i ? "," : "", i, col + 2,
                                    gp_string(fmt::format("tick {} s", f(tick_s(kTicks[i]), 3))));
        plots.gp += "\n";
    }
    plots.end();

    // The rule: no FIFO overflow, no lost tick, a margin of at least a quarter of the FIFO, an
    // accelerometer sample per gyro sample at least; of those, the longest battery life.
    std::string overflowing, refused, best_o, best_t;
    int feasible = 0;
    for (const auto& t : kTicks)
        for (const auto& o : kOdrs) {
            const Point& p = s.at({{ko, o}, {kt, t}});
            if (p.status == "refused")
                refused += fmt::format("{}{} Hz / {} s", refused.empty() ? "" : ", ", o, f(tick_s(t), 3));
            if (p.figure("fifo_accel_overflows") > 0)
                overflowing += fmt::format("{}{} Hz / {} s", overflowing.empty() ? "" : ", ", o, f(tick_s(t), 3));
            const bool ok = p.figure("fifo_accel_overflows") == 0 && p.figure("fifo_gyro_overflows") == 0 &&
                            p.figure("lost_ticks") == 0 && p.figure("fifo_accel_margin") >= kMinMarginSamples &&
                            std::stod(o) >= kMinOdrHz;
            if (!ok) continue;
            ++feasible;
            if (best_o.empty() || p.figure("battery_life_h") > s.at({{ko, best_o}, {kt, best_t}}).figure("battery_life_h")) {
                best_o = o;
                best_t = t;
            }
        }
    const Point& seed = s.at({{ko, "100"}, {kt, "3276"}});
    md += fmt::format("**Conclusion** (rule: no FIFO overflow, no lost tick, an accelerometer FIFO margin of at least "
                      "{} samples, a quarter of the FIFO, and an ODR of at least {} Hz, the gyro's rate; of those, the "
                      "longest battery life). ", kMinMarginSamples, kMinOdrHz);
    md += overflowing.empty() ? "No point overflows the accelerometer's FIFO. "
                              : "The accelerometer's FIFO overflows at " + overflowing + ". ";
    if (!refused.empty())
        md += "The logger's parameter check refuses " + refused +
              " (a tick's samples, at 15 % over the rate, would not fit the 32-sample FIFO). ";
    md += fmt::format("{} of the {} points meet the rule. ", feasible, kOdrs.size() * kTicks.size());
    if (best_o.empty()) {
        md += "None does: the seed's 100 Hz with a 0.1 s tick stays the choice.\n\n";
        c = {"accelerometer ODR × tick", "100 Hz, 0.1 s tick", "100 Hz, 0.1 s tick", "no point meets the rule"};
        return md;
    }
    const Point& b = s.at({{ko, best_o}, {kt, best_t}});
    md += fmt::format("**Choice: {} Hz with a {} s tick**: {} h of battery against {} h for the seed's 100 Hz with a "
                      "0.1 s tick ({}), with {} samples of FIFO margin (the seed's: {}) and a longest ISR of {} µs "
                      "(the seed's: {} µs).\n\n",
                      best_o, f(tick_s(best_t), 3), f(b.figure("battery_life_h"), 2), f(seed.figure("battery_life_h"), 2),
                      pct(b.figure("battery_life_h"), seed.figure("battery_life_h")), n(b.figure("fifo_accel_margin")),
                      n(seed.figure("fifo_accel_margin")), n(b.figure("max_isr_us")), n(seed.figure("max_isr_us")));
    c = {"accelerometer ODR × tick", "100 Hz, 0.1 s tick", fmt::format("{} Hz, {} s tick", best_o, f(tick_s(best_t), 3)),
         fmt::format("battery life {} h → {} h, FIFO margin {} → {} samples", f(seed.figure("battery_life_h"), 2),
                     f(b.figure("battery_life_h"), 2), n(seed.figure("fifo_accel_margin")), n(b.figure("fifo_accel_margin")))};
    return md;
}

}  // namespace

double Point::figure(const std::string& name) const {
    const auto it = figures.find(name);
    return it != figures.end() && it->is_number() ? it->get<double>() : std::nan("");
}

double Point::summary_at(const std::string& dotted) const {
    const nlohmann::ordered_json* j = &summary;
    std::size_t from = 0;
    while (true) {
        const std::size_t dot = dotted.find('.', from);
        const std::string k = dotted.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
        if (!j->is_object() || !j->contains(k)) return std::nan("");
        j = &(*j)[k];
        if (dot == std::string::npos) break;
        from = dot + 1;
    }
    return j->is_number() ? j->get<double>() : std::nan("");
}

const Point& Sweep::at(const std::map<std::string, std::string>& values) const {
    for (const auto& p : points) {
        bool match = true;
        for (const auto& [k, v] : values) {
            const auto it = p.values.find(k);
            match = match && it != p.values.end() && it->second == v;
        }
        if (match) return p;
    }
    std::string want;
    for (const auto& [k, v] : values) want += " " + k + "=" + v;
    throw std::runtime_error("design-space: sweep " + name + " has no point with" + want);
}

const std::vector<std::string>& sweep_names() {
    static const std::vector<std::string> names = {"gyro_range_fall_forward", "gyro_range_fall_lateral", "gyro_range_turn",
                                                   "gyro_range_broad07",      "gyro_range_walk",         "odr_tick",
                                                   "flash_write",             "accel_bus"};
    return names;
}

std::string write_report(const std::map<std::string, Sweep>& sweeps, const std::string& fig_dir,
                         const std::string& gnuplot) {
    Plots plots;
    std::vector<Choice> choices(4);
    std::string body;
    body += gyro_section(sweeps, plots, fig_dir, choices[0]);
    body += odr_section(get(sweeps, "odr_tick"), plots, fig_dir, choices[1]);
    body += flash_section(get(sweeps, "flash_write"), plots, fig_dir, choices[2]);
    body += bus_section(get(sweeps, "accel_bus"), plots, fig_dir, choices[3]);

    std::size_t points = 0;
    double sim_s = 0;
    for (const auto& name : sweep_names())
        for (const auto& p : get(sweeps, name).points) {
            ++points;
            if (p.status != "refused") sim_s += p.summary_at("recording_s");
        }
    std::string md = "# Design space: the seed board's choices against the alternatives\n\n";
    md += "Regenerated by `emu design-space` (from the repository's root; `cmake --build --preset release --target "
          "design-space`), which runs the sweeps of `sweeps/design/` with `emu sweep` (docs/sweeps.md) and writes this "
          "file and its plots (`docs/design-space/`). Every number is measured by that command on this version of emu; "
          "each conclusion is computed from the numbers by the rule stated with it (tools/emu/design_space_report.cpp), "
          "not written by hand. A test (tests/cli/test_cli.cpp) regenerates the file and compares it with this one.\n\n";
    md += fmt::format("What was run: {} sweeps, {} points, {} s of simulated time in all, every point a full `emu run` "
                      "with the PC side (decode, calibration, fusion, scoring).\n\n",
                      sweep_names().size(), points, f(sim_s, 0));
    md += "## What the seed should have chosen\n\n| question | the seed | the study's choice | why (measured below) |\n"
          "|---|---|---|---|\n";
    for (const auto& c : choices)
        md += fmt::format("| {} | {} | {}{} | {} |\n", c.question, c.seed, c.chosen, c.chosen == c.seed ? " (the same)" : "",
                          c.why);
    md += "\n" + body;

    const std::string gp_path = fig_dir + "/.design-space.gp";
    {
        std::ofstream o(gp_path);
        o << plots.gp;
        if (!o) throw std::runtime_error("cannot write " + gp_path);
    }
    host::require_gnuplot(gnuplot);
    std::string error;
    const std::string log = fig_dir + "/.design-space.log";
    const int rc = host::run_process({gnuplot, gp_path}, "/dev/null", log, error);
    if (rc != 0) {
        std::ifstream l(log);
        std::stringstream ss;
        ss << l.rdbuf();
        throw std::runtime_error(fmt::format("gnuplot failed on {} (exit status {}): {}", gp_path, rc,
                                             error.empty() ? ss.str() : error));
    }
    std::remove(gp_path.c_str());
    std::remove(log.c_str());
    return md;
}

}  // namespace emu::cli::design
