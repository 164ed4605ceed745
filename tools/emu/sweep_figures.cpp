#include "sweep_figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <stdexcept>


namespace emu::cli {

namespace {

// The FIFO depths: MMA8451Q 32 samples (docs/DESIGN's chips.md 1.1, [C]); IMU-3000 512 bytes
// (chips.md 2.4, [C]). The margin is what was left at the fullest moment.
constexpr int kAccelFifoSamples = 32;
constexpr int kGyroFifoBytes = 512;

const nlohmann::json* at(const nlohmann::json& j, const char* pointer) {
    const nlohmann::json::json_pointer p(pointer);
    return j.contains(p) && j[p].is_number() ? &j[p] : nullptr;
}

nlohmann::json value(const nlohmann::json& j, const char* pointer) {
    const auto* v = at(j, pointer);
    return v ? *v : nlohmann::json();
}

// The largest |a| (specific force, g) in a CSV with ax_g, ay_g, az_g columns; null without one.
// Read line by line: an 8-hour night's truth_accel.csv is hundreds of MB.
nlohmann::json peak_g(const std::string& path) {
    std::ifstream f(path);
    std::string line;
    if (!f || !std::getline(f, line)) return nullptr;
    std::vector<std::string> names;
    for (std::size_t from = 0;;) {
        const std::size_t comma = line.find(',', from);
        names.push_back(line.substr(from, comma == std::string::npos ? std::string::npos : comma - from));
        if (comma == std::string::npos) break;
        from = comma + 1;
    }
    const auto col = [&](const char* n) { return std::find(names.begin(), names.end(), n) - names.begin(); };
    const std::ptrdiff_t x = col("ax_g"), y = col("ay_g"), z = col("az_g"), n = static_cast<std::ptrdiff_t>(names.size());
    if (x == n || y == n || z == n) return nullptr;
    double peak = -1;
    // Only the columns up to the last of the three are parsed (truth.csv has 20).
    std::vector<double> v(static_cast<std::size_t>(std::max({x, y, z})) + 1);
    while (std::getline(f, line)) {
        const char* p = line.c_str();
        for (std::size_t i = 0; i < v.size(); ++i) {
            char* end = nullptr;
            v[i] = std::strtod(p, &end);
            if (end == p) throw std::runtime_error(path + ": not a number in column " + names[i]);
            p = *end == ',' ? end + 1 : end;
        }
        peak = std::max(peak, std::sqrt(v[x] * v[x] + v[y] * v[y] + v[z] * v[z]));
    }
    return peak < 0 ? nlohmann::json() : nlohmann::json(peak);
}

}  // namespace

const std::vector<SweepFigure>& sweep_figures() {
    static const std::vector<SweepFigure> f = {
        {"battery_life_h", "battery life at the run's mean current, h (power.battery_life_h)"},
        {"mean_current_ma", "mean supply current, mA (power.mean_current_ma)"},
        {"sleep_fraction", "fraction of the time the CPU slept (cpu.sleep_fraction)"},
        {"max_isr_us", "longest ISR of any source, us (max of cpu.isr.*.max_us)"},
        {"fifo_accel_overflows", "MMA8451Q FIFO overflows (fifo.accel.overflows)"},
        {"fifo_accel_margin", "MMA8451Q FIFO samples left at its fullest, of 32 (32 - fifo.accel.max_fill)"},
        {"fifo_gyro_overflows", "IMU-3000 FIFO overflows (fifo.gyro.overflows)"},
        {"fifo_gyro_margin_bytes", "IMU-3000 FIFO bytes left at its fullest, of 512 (512 - fifo.gyro.max_fill_bytes)"},
        {"lost_ticks", "Timer1 ticks the PC found missing (pc.lost.ticks)"},
        {"flash_hazards", "flash misuse the SST25VF064C model saw (flash.hazard_count)"},
        {"flash_page_programs", "page programs the flash ran (flash.page_programs)"},
        {"samples_clipped_accel", "accelerometer samples at full scale (pc.samples_clipped.accel)"},
        {"samples_clipped_gyro", "gyro samples at full scale (pc.samples_clipped.gyro)"},
        {"inclination_rmse_deg", "fused inclination error against truth, RMS, deg (orientation.inclination_rmse_deg)"},
        {"fall_peak_true_g", "largest true |a| at the sensor, g (truth.csv, truth_accel.csv): a fall's impact"},
        {"fall_peak_seen_g", "largest |a| the PC decoded, g (imu.csv): the impact as the logger saw it"},
        {"findings_errors", "error findings of the run (findings.errors)"},
    };
    return f;
}

std::vector<std::string> sweep_figure_names() {
    std::vector<std::string> names;
    for (const auto& f : sweep_figures()) names.push_back(f.name);
    return names;
}

nlohmann::ordered_json extract_figures(const nlohmann::json& s, const std::string& run_dir) {
    nlohmann::ordered_json f;
    f["battery_life_h"] = value(s, "/power/battery_life_h");
    f["mean_current_ma"] = value(s, "/power/mean_current_ma");
    f["sleep_fraction"] = value(s, "/cpu/sleep_fraction");
    nlohmann::json isr;
    if (s.contains("cpu") && s["cpu"].contains("isr"))
        for (const auto& [name, e] : s["cpu"]["isr"].items())
            if (e.contains("max_us") && e["max_us"].is_number() && (isr.is_null() || e["max_us"].get<double>() > isr.get<double>()))
                isr = e["max_us"];
    f["max_isr_us"] = isr;
    f["fifo_accel_overflows"] = value(s, "/fifo/accel/overflows");
    const auto* fill = at(s, "/fifo/accel/max_fill");
    f["fifo_accel_margin"] = fill ? nlohmann::json(kAccelFifoSamples - fill->get<int>()) : nlohmann::json();
    f["fifo_gyro_overflows"] = value(s, "/fifo/gyro/overflows");
    const auto* bytes = at(s, "/fifo/gyro/max_fill_bytes");
    f["fifo_gyro_margin_bytes"] = bytes ? nlohmann::json(kGyroFifoBytes - bytes->get<int>()) : nlohmann::json();
    f["lost_ticks"] = value(s, "/pc/lost/ticks");
    f["flash_hazards"] = value(s, "/flash/hazard_count");
    f["flash_page_programs"] = value(s, "/flash/page_programs");
    f["samples_clipped_accel"] = value(s, "/pc/samples_clipped/accel");
    f["samples_clipped_gyro"] = value(s, "/pc/samples_clipped/gyro");
    f["inclination_rmse_deg"] = value(s, "/orientation/inclination_rmse_deg");
    // truth.csv covers the whole run at 100 Hz; truth_accel.csv is at the accelerometer's own
    // sample instants but only from its last configuration on (docs/scenarios.md): the larger.
    nlohmann::json truth = peak_g(run_dir + "/truth.csv");
    const nlohmann::json at_samples = peak_g(run_dir + "/truth_accel.csv");
    if (at_samples.is_number() && (truth.is_null() || at_samples.get<double>() > truth.get<double>())) truth = at_samples;
    f["fall_peak_true_g"] = truth;
    f["fall_peak_seen_g"] = peak_g(run_dir + "/imu.csv");
    f["findings_errors"] = value(s, "/findings/errors");
    return f;
}

}  // namespace emu::cli
