// docs/design-space.md, questions 3 and 4: the flash write scheme and the aux jumper (the
// report's frame and questions 1-2 are in design_space_report.cpp).
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "design_space.hpp"
#include "design_space_plots.hpp"
#include "tools/host/plot_gnuplot.hpp"

namespace emu::cli::design {
namespace {

using host::plot::gp_string;

std::string f(double v, int digits) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : "—"; }
std::string n(double v) { return std::isfinite(v) ? fmt::format("{:.0f}", v) : "—"; }

const char* kCut = "[{kind: power_cut, during: page_program, nth: 40, after_us: 1000, from_s: 5}]";

struct Scheme {
    std::string write, erase;
    double programs_per_h = 0, hazards = 0, ticks = 0, ticks_cut = 0, lost = 0, lost_cut = 0, isr_max_us = 0,
           battery_h = 0;
    double ticks_lost_to_cut() const { return ticks - ticks_cut; }
    std::string label() const { return write + (erase == "true" ? ", erase at start" : ", keep the log"); }
    std::string short_label() const {
        return (write == "buffered" ? "buffered" : "per sample") + std::string(erase == "true" ? " + erase" : ", keep");
    }
};

}  // namespace

std::string flash_section(const Sweep& s, Plots& plots, const std::string& fig_dir, Choice& c) {
    const std::string kw = "firmware.params.flash_write", ke = "firmware.params.erase_at_start", kf = "faults";
    std::string md = "## 3. Flash writes: a page program per sample, or buffered\n\n";
    md += "20 s of `scenarios/walk.yaml` with the seed's one page program per 6-byte record (`page_per_sample`) or a "
          "tick's records in page-sized programs and then a one-byte commit (`buffered`); with the seed's chip erase "
          "at every start or keeping the log (`erase_at_start`); once with no fault and once with the supply cut 1 ms "
          "into the 40th page program after 5 s (`power_cut`, off 0.3 s; the logger then starts again by itself). "
          "Hazards = flash misuse the SST25VF064C model reports (a program that wraps inside its page, a program "
          "cut while busy). Ticks lost to the cut = ticks the PC decodes without the cut minus ticks it decodes with "
          "it (the 0.3 s off are 3 ticks no scheme can keep).\n\n";
    md += "| writes | at start | page programs per hour | hazards | longest ISR | battery life | ticks decoded | "
          "lost ticks | ticks decoded, cut | lost ticks, cut | ticks lost to the cut |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|\n";
    std::vector<Scheme> schemes;
    for (const std::string w : {"page_per_sample", "buffered"})
        for (const std::string e : {"true", "false"}) {
            const Point& p = s.at({{kw, w}, {ke, e}, {kf, "[]"}});
            const Point& q = s.at({{kw, w}, {ke, e}, {kf, kCut}});
            Scheme x;
            x.write = w;
            x.erase = e;
            x.programs_per_h = p.figure("flash_page_programs") / p.summary_at("sim_time_s") * 3600.0;
            x.hazards = p.figure("flash_hazards");
            x.ticks = p.summary_at("pc.ticks");
            x.ticks_cut = q.summary_at("pc.ticks");
            x.lost = p.figure("lost_ticks");
            x.lost_cut = q.figure("lost_ticks");
            x.isr_max_us = p.figure("max_isr_us");
            x.battery_h = p.figure("battery_life_h");
            md += fmt::format("| `{}` | {} | {} | {} | {} µs | {} h | {} | {} | {} | {} | {} |\n", w,
                              e == "true" ? "chip erase" : "keep the log", n(x.programs_per_h), n(x.hazards),
                              n(x.isr_max_us), f(x.battery_h, 2), n(x.ticks), n(x.lost), n(x.ticks_cut), n(x.lost_cut),
                              n(x.ticks_lost_to_cut()));
            schemes.push_back(x);
        }
    md += "\n![page programs per hour and ticks lost to a power cut, per scheme](design-space/flash_write.png)\n\n";
    std::string dat;
    for (std::size_t i = 0; i < schemes.size(); ++i)
        dat += fmt::format("{} {} {} \"{}\"\n", i, schemes[i].programs_per_h, schemes[i].ticks_lost_to_cut(),
                           schemes[i].short_label());  // a data block's column: double quotes
    plots.png(fig_dir + "/flash_write.png", 2);
    plots.gp += "$flash << EOD\n" + dat + "EOD\n";
    plots.gp += "set style fill solid 0.6\nset boxwidth 0.6\nset grid ytics\nset xrange [-0.6:3.6]\n"
                "set xtics noenhanced rotate by -25\nunset key\n";
    plots.gp += "set logscale y\nset ylabel 'page programs per hour'\nplot $flash using 1:2:xtic(4) with boxes\n";
    plots.gp += "unset logscale y\nset yrange [0:*]\nset ylabel 'ticks lost to one power cut'\n"
                "plot $flash using 1:3:xtic(4) with boxes\n";
    plots.end();

    // The rule: the fewest ticks lost to the cut; then the fewest page programs (flash wear and
    // time in the ISR); then the fewest hazards.
    const Scheme* best = &schemes[0];
    for (const auto& x : schemes) {
        const auto key = [](const Scheme& a) { return std::make_tuple(a.ticks_lost_to_cut(), a.programs_per_h, a.hazards); };
        if (key(x) < key(*best)) best = &x;
    }
    const Scheme& seed = schemes[0];  // page_per_sample with a chip erase at every start
    md += "**Conclusion** (rule: the fewest ticks lost to the cut, then the fewest page programs, then the fewest "
          "hazards). ";
    // schemes[1]: the seed's writes keeping the log, so the erase's share of the loss is measured.
    const double erase_cost = seed.ticks_lost_to_cut() - schemes[1].ticks_lost_to_cut();
    md += fmt::format("The seed's scheme (a page program per sample, a chip erase at every start) runs {} page programs "
                      "an hour with {} hazards in 20 s, and one power cut costs it {} ticks{}. ",
                      n(seed.programs_per_h), n(seed.hazards), n(seed.ticks_lost_to_cut()),
                      erase_cost > 0 ? fmt::format(", {} of them because the restart erases the log", n(erase_cost)) : "");
    md += fmt::format("**Choice: `{}`, {}**: {} ticks lost to the cut, {} page programs an hour ({:.1f} times fewer), "
                      "{} hazards without a cut, a longest ISR of {} µs against {} µs.\n\n",
                      best->write, best->erase == "true" ? "with a chip erase at start" : "keeping the log",
                      n(best->ticks_lost_to_cut()), n(best->programs_per_h), seed.programs_per_h / best->programs_per_h,
                      n(best->hazards), n(best->isr_max_us), n(seed.isr_max_us));
    c = {"flash writes", "a page program per sample, chip erase at start", best->label(),
         fmt::format("ticks lost to a power cut {} → {}; page programs per hour {} → {}", n(seed.ticks_lost_to_cut()),
                     n(best->ticks_lost_to_cut()), n(seed.programs_per_h), n(best->programs_per_h))};
    return md;
}

std::string bus_section(const Sweep& s, Plots& plots, const std::string& fig_dir, Choice& c) {
    const std::string kb = "device.accel_bus";
    std::string md = "## 4. The aux jumper: the accelerometer on the MCU's bus or behind the IMU-3000\n\n";
    md += "20 s of `scenarios/walk.yaml` with the MMA8451Q on the MCU's I2C2 (`device.accel_bus: mcu`, jumpers J2/J3 "
          "at 1-2: the logger reads both FIFOs) or read by the IMU-3000's aux master into the gyro FIFO (`gyro_aux`, "
          "2-3: one FIFO read a tick). Per tick: the Timer1 ISR's time (mean and longest), the transactions on each "
          "bus and the time the MCU's bus is busy (START to STOP).\n\n";
    md += "| bus | T1 ISR mean | T1 ISR longest | MCU bus busy per tick | MCU bus transactions per tick | aux bus "
          "transactions per tick | gyro FIFO margin | sleep | battery life | lost ticks | incl. error |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|\n";
    struct Row {
        std::string bus;
        double isr_mean_us, isr_max_us, busy_us, battery_h;
    };
    std::vector<Row> rows;
    for (const std::string b : {"mcu", "gyro_aux"}) {
        const Point& p = s.at({{kb, b}});
        const double ticks = p.summary_at("cpu.isr.T1.count");
        Row r{b, p.summary_at("cpu.isr.T1.mean_us"), p.summary_at("cpu.isr.T1.max_us"),
              p.summary_at("bus.i2c.busy_s") * 1e6 / ticks, p.figure("battery_life_h")};
        md += fmt::format("| `{}` | {} µs | {} µs | {} µs | {} | {} | {} B | {} % | {} h | {} | {}° |\n", b,
                          n(r.isr_mean_us), n(r.isr_max_us), n(r.busy_us), f(p.summary_at("bus.i2c.transactions") / ticks, 2),
                          f(p.summary_at("bus.i2c_aux.transactions") / ticks, 2), n(p.figure("fifo_gyro_margin_bytes")),
                          f(100 * p.figure("sleep_fraction"), 2), f(r.battery_h, 3), n(p.figure("lost_ticks")),
                          f(p.figure("inclination_rmse_deg"), 3));
        rows.push_back(r);
    }
    md += "\n![ISR and bus time per tick, MCU bus against the aux jumper](design-space/accel_bus.png)\n\n";
    std::string dat;
    for (std::size_t i = 0; i < rows.size(); ++i)
        dat += fmt::format("{} {} {} {} \"{}\"\n", i, rows[i].isr_mean_us, rows[i].isr_max_us, rows[i].busy_us,
                           rows[i].bus);
    plots.png(fig_dir + "/accel_bus.png", 2);
    plots.gp += "$bus << EOD\n" + dat + "EOD\n";
    plots.gp += "set style fill solid 0.6\nset boxwidth 0.35\nset grid ytics\nset xrange [-0.6:1.6]\nset yrange [0:*]\n"
                "set xtics noenhanced\nset key top center horizontal\nset offsets 0, 0, graph 0.12, 0\n";
    plots.gp += "set ylabel 'Timer1 ISR, µs'\nplot $bus using ($1-0.18):2:xtic(5) with boxes title 'mean', "
                "$bus using ($1+0.18):3 with boxes title 'longest'\n";
    plots.gp += "unset key\nset ylabel 'MCU bus busy per tick, µs'\nplot $bus using 1:4:xtic(5) with boxes\n";
    plots.end();

    // The rule: the shorter mean ISR (the CPU's awake time each tick, so the current).
    const Row& mcu = rows[0];
    const Row& best = rows[1].isr_mean_us < rows[0].isr_mean_us ? rows[1] : rows[0];
    const Row& other = &best == &rows[0] ? rows[1] : rows[0];
    md += "**Conclusion** (rule: the shorter mean Timer1 ISR, the CPU's time awake each tick). ";
    md += fmt::format("**Choice: `{}`**: a mean ISR of {} µs against {} µs ({:+.0f} µs a tick), the MCU's bus busy {} µs "
                      "a tick against {} µs, {} h of battery against {} h.\n\n",
                      best.bus, n(best.isr_mean_us), n(other.isr_mean_us), best.isr_mean_us - other.isr_mean_us,
                      n(best.busy_us), n(other.busy_us), f(best.battery_h, 3), f(other.battery_h, 3));
    c = {"accelerometer bus", "mcu (J2/J3 1-2)", best.bus == "mcu" ? "mcu (J2/J3 1-2)" : "gyro_aux (J2/J3 2-3)",
         fmt::format("mean T1 ISR {} µs → {} µs; MCU bus busy {} µs → {} µs a tick", n(mcu.isr_mean_us),
                     n(best.isr_mean_us), n(mcu.busy_us), n(best.busy_us))};
    return md;
}

}  // namespace emu::cli::design
