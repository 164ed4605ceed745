// The pieces the design-space report's sections share (design_space_report.cpp,
// design_space_flash_bus.cpp): one gnuplot script that draws every plot, and each question's
// choice for the summary table.
#pragma once

#include <string>

#include <fmt/format.h>

#include "design_space.hpp"
#include "tools/host/plot_gnuplot.hpp"

namespace emu::cli::design {

// One gnuplot script draws every plot (data inline, as data blocks): one gnuplot process.
struct Plots {
    std::string gp;
    void png(const std::string& path, int panels) {
        gp += fmt::format("set terminal pngcairo size {},420 enhanced font 'DejaVu Sans,10'\nset output {}\n",
                          440 * panels, host::plot::gp_string(path));
        gp += fmt::format("set multiplot layout 1,{}\n", panels);
    }
    void end() { gp += "unset multiplot\nunset output\nreset\n"; }
};

struct Choice {
    std::string question, seed, chosen, why;  // why: the numbers, seed's → chosen
};

std::string flash_section(const Sweep& s, Plots& plots, const std::string& fig_dir, Choice& c);
std::string bus_section(const Sweep& s, Plots& plots, const std::string& fig_dir, Choice& c);

}  // namespace emu::cli::design
