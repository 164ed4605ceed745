// `emu plot DIR [--out DIR/plots]`: PNG figures of a run folder (tools/host/plot.hpp,
// docs/plots.md).
#include <cstdio>
#include <exception>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "host_commands.hpp"
#include "tools/host/plot.hpp"

namespace emu::cli {

HostCommand add_plot_command(CLI::App& app) {
    struct Args {
        std::string dir, out, gnuplot = "gnuplot";
        double zoom_start_s = -1, zoom_length_s = 0.35;
        int width_px = 1400, height_px = 900;
    };
    auto a = std::make_shared<Args>();
    HostCommand c;
    c.sub = app.add_subcommand("plot", "draw PNG figures of a run folder (orientation, errors, P, samples per tick, FIFO/ISR)");
    c.sub->add_option("dir", a->dir, "Run folder: the --out of emu run, with any of truth.csv, orientation.csv, "
                                     "orientation_gyro.csv, ticks.csv, trace.json, motion.csv")
        ->required();
    c.sub->add_option("--out,-o", a->out, "Folder for the PNGs (default: DIR/plots); gnuplot scripts and data go "
                                          "to OUT/gnuplot/");
    c.sub->add_option("--gnuplot", a->gnuplot, "gnuplot executable (default: gnuplot on PATH)");
    c.sub->add_option("--zoom-start-s", a->zoom_start_s,
                      "Start of fifo_isr.png's zoomed window, s (default: the Timer1 ISR nearest the middle)")
        ->check(CLI::NonNegativeNumber);
    c.sub->add_option("--zoom-length-s", a->zoom_length_s, "Length of that window, s (default 0.35: about 3 ticks)")
        ->check(CLI::PositiveNumber);
    c.sub->add_option("--width", a->width_px, "Figure width in pixels (default 1400)")->check(CLI::Range(200, 10000));
    c.sub->add_option("--height", a->height_px, "Figure height in pixels (default 900)")->check(CLI::Range(200, 10000));
    c.sub->footer(
        "Each figure is drawn only when its inputs are in DIR (docs/plots.md):\n"
        "  orientation.png       roll/pitch: orientation.csv vs truth.csv, with orientation_gyro.csv\n"
        "  error.png             roll/pitch error, estimate - truth (wrapped)\n"
        "  p_trace.png           trace of P (orientation.csv's p_trace column)\n"
        "  samples_per_tick.png  ticks.csv: samples per tick, lost samples, histogram\n"
        "  fifo_isr.png          trace.json: FIFO fill, ISR/I2C/flash/sleep timeline, ISR durations\n"
        "  motion.png            motion.csv (emu motion) vs truth.csv: velocity and displacement\n"
        "Examples:\n"
        "  emu run scenarios/cmg_roll.yaml --out out/cmg --trace perfetto\n"
        "  emu plot out/cmg                      # -> out/cmg/plots/*.png\n"
        "  emu plot out/cmg --out /tmp/p --zoom-start-s 20 --zoom-length-s 0.5\n"
        "  gnuplot out/cmg/plots/gnuplot/error.gp   # redraw one figure after editing its script\n"
        "Needs gnuplot (Debian: gnuplot-nox; scripts/install-deps.sh). Exit 0 ok, 2 bad input or no gnuplot.");
    c.run = [a]() -> int {
        try {
            emu::host::PlotOptions o;
            o.gnuplot = a->gnuplot;
            o.zoom_start_s = a->zoom_start_s;
            o.zoom_length_s = a->zoom_length_s;
            o.width_px = a->width_px;
            o.height_px = a->height_px;
            const std::string out = a->out.empty() ? a->dir + "/plots" : a->out;
            const auto r = emu::host::make_plots(a->dir, out, o);
            for (const auto& w : r.written) fmt::print("wrote   {}\n", w);
            for (const auto& s : r.skipped) fmt::print("skipped {}\n", s);
            if (r.written.empty()) {
                fmt::print(stderr, "emu plot: nothing to plot in {}\n", a->dir);
                return 2;
            }
            return 0;
        } catch (const std::exception& e) {
            fmt::print(stderr, "emu plot: {}\n", e.what());
            return 2;
        }
    };
    return c;
}

}  // namespace emu::cli
