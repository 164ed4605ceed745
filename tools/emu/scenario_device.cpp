// device: and mount: — how the board is built. Presets first, then the scenario's own values.
#include <fmt/format.h>

#include "scenario_keys.hpp"

namespace emu::cli {

namespace {

// The seed's measured calibration (Tables 5.2 and 5.3) gives output = scale * (reading -
// offset); the chip models take reading = true / scale + offset, so a chip's `scale` is the
// inverse of the table's. Clocks: the seed saw about 11 accelerometer and 9 gyro samples per
// 0.1 s tick at a nominal 100 Hz (section 5.4): +10 % and -10 %.
struct Preset {
    bool noise;
    Eigen::Vector3d accel_bias_g, accel_scale, gyro_bias_dps, gyro_scale;
    double accel_ppm, gyro_ppm;
};

Preset preset(const std::string& name) {
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero(), one = Eigen::Vector3d::Ones();
    if (name == "ideal") return {false, zero, one, zero, one, 0, 0};
    if (name == "datasheet_typical") return {true, zero, one, zero, one, 0, 0};
    // seed_board
    return {true,
            Eigen::Vector3d(0.0327, -0.0206, -0.0315),                        // Table 5.2 offsets, g
            Eigen::Vector3d(1 / 0.9890, 1 / 1.0232, 1 / 1.0015),              // Table 5.2 scale, inverted
            Eigen::Vector3d(-1.4801, 2.9907, -0.8698),                        // Table 5.3 offsets, deg/s
            Eigen::Vector3d(1 / 1.0279, 1 / 1.0129, 1 / 1.0135),              // Table 5.3 scale, inverted
            +100000, -100000};
}

// A 3x3 matrix as three rows of three numbers.
Eigen::Matrix3d read_matrix3(const Node& n, const std::string& key) {
    if (!n.is_list() || n.list.size() != 3)
        fail_at(n.where, fmt::format("key '{}': expected three rows [[a, b, c], [d, e, f], [g, h, i]]", key));
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r) m.row(r) = read_vec3(n.list[r], fmt::format("{}[{}]", key, r), -2, 2).transpose();
    return m;
}

// A correlation time shapes the bias-instability process only: with no instability it would
// be accepted and change nothing (issue #10: no key that does nothing).
void require_partner(const Node& v, const std::string& key, const Eigen::Vector3d& sigma, const std::string& partner) {
    if ((sigma.array() == 0.0).all())
        fail_at(v.where, fmt::format("key '{}': has no effect while {} is [0, 0, 0] (it is the correlation time of "
                                     "that process): set {} too, or remove this key",
                                     key, partner, partner));
}

}  // namespace

void read_device(const Node& n, Scenario& sc) {
    only_keys(n, "device", {"preset", "accel_bus", "accel", "gyro", "flash", "battery", "pc"});
    auto& s = sc.spec;
    auto& b = s.imu;
    s.preset = "seed_board";
    if (const Node* p = n.find("preset")) s.preset = read_word(*p, "device.preset", {"seed_board", "datasheet_typical", "ideal"});
    const Preset pr = preset(s.preset);
    b.accel.noise = pr.noise;
    b.accel.bias_g = pr.accel_bias_g;
    b.accel.scale = pr.accel_scale;
    b.accel.clock_ppm = pr.accel_ppm;
    b.accel.seed = s.seed;
    b.gyro.noise_density_dps_rthz = pr.noise ? b.gyro.noise_density_dps_rthz : 0.0;
    b.gyro.bias_dps = pr.gyro_bias_dps;
    b.gyro.scale = pr.gyro_scale;
    b.gyro.clock_ppm_internal = b.gyro.clock_ppm_pll = pr.gyro_ppm;
    b.gyro.seed = s.seed;
    b.flash.unique_id = 0x5EED000000000000ull ^ s.seed;

    if (const Node* j = n.find("accel_bus"))
        b.accel_bus = read_word(*j, "device.accel_bus", {"mcu", "gyro_aux"}) == "mcu" ? board::AccelBus::mcu
                                                                                      : board::AccelBus::gyro_aux;
    if (const Node* a = n.find("accel")) {
        only_keys(*a, "device.accel", {"odr_hz", "range_g", "clock_ppm", "clock_jitter_s", "bias_g", "scale", "noise",
                                       "bias_instability_g", "bias_corr_time_s", "random_walk_g_rts", "misalignment"});
        // What the firmware is to configure; the chip model runs whatever firmware writes.
        // Valid values are the part's (MMA8451Q CTRL_REG1.DR and XYZ_DATA_CFG.FS, chips.md 1.5).
        if (const Node* v = a->find("odr_hz"))
            s.accel_odr_hz = read_one_of(*v, "device.accel.odr_hz", {800, 400, 200, 100, 50, 12.5, 6.25, 1.56}, "Hz");
        if (const Node* v = a->find("range_g")) s.accel_range_g = read_one_of(*v, "device.accel.range_g", {2, 4, 8}, "g");
        if (const Node* v = a->find("clock_ppm")) b.accel.clock_ppm = read_number(*v, "device.accel.clock_ppm", -300000, 300000, "ppm");
        if (const Node* v = a->find("bias_g")) b.accel.bias_g = read_vec3(*v, "device.accel.bias_g", -2, 2);
        if (const Node* v = a->find("scale")) b.accel.scale = read_vec3(*v, "device.accel.scale", 0.5, 1.5);
        if (const Node* v = a->find("noise")) b.accel.noise = read_bool(*v, "device.accel.noise");
        if (const Node* v = a->find("clock_jitter_s")) b.accel.clock_jitter_s = read_number(*v, "device.accel.clock_jitter_s", 0, 1e-3, "seconds RMS");
        if (const Node* v = a->find("bias_instability_g")) b.accel.bias_instability = read_vec3(*v, "device.accel.bias_instability_g", 0, 1);
        if (const Node* v = a->find("bias_corr_time_s")) b.accel.bias_corr_time_s = read_number(*v, "device.accel.bias_corr_time_s", 1e-3, 1e6, "seconds");
        if (const Node* v = a->find("random_walk_g_rts")) b.accel.random_walk = read_vec3(*v, "device.accel.random_walk_g_rts", 0, 1);
        if (const Node* v = a->find("misalignment")) b.accel.misalignment = read_matrix3(*v, "device.accel.misalignment");
        if (const Node* v = a->find("bias_corr_time_s")) require_partner(*v, "device.accel.bias_corr_time_s", b.accel.bias_instability, "device.accel.bias_instability_g");
    }
    if (const Node* g = n.find("gyro")) {
        only_keys(*g, "device.gyro", {"rate_hz", "range_dps", "clock_ppm", "clock_jitter_s", "bias_dps", "scale", "noise",
                                      "bias_instability_dps", "bias_corr_time_s", "random_walk_dps_rts", "misalignment"});
        // Sample rates the IMU-3000 can make: 1 kHz / (SMPLRT_DIV + 1) or 8 kHz / (SMPLRT_DIV + 1).
        if (const Node* v = g->find("rate_hz")) {
            const double r = read_number(*v, "device.gyro.rate_hz", 1000.0 / 256, 8000, "Hz, 8 kHz or 1 kHz / (1..256)");
            const double div1k = 1000.0 / r, div8k = 8000.0 / r;
            const bool ok = (std::abs(div1k - std::round(div1k)) < 1e-9 && div1k >= 1 && div1k <= 256) ||
                            (std::abs(div8k - std::round(div8k)) < 1e-9 && div8k >= 1 && div8k <= 256);
            if (!ok)
                fail_at(v->where, fmt::format("key 'device.gyro.rate_hz': {} Hz is not 1000/(n+1) or 8000/(n+1) for "
                                              "SMPLRT_DIV n = 0..255 (e.g. 100, 125, 200, 250, 500, 1000)",
                                              v->scalar));
            s.gyro_rate_hz = r;
        }
        if (const Node* v = g->find("range_dps"))
            s.gyro_range_dps = read_one_of(*v, "device.gyro.range_dps", {250, 500, 1000, 2000}, "deg/s");
        if (const Node* v = g->find("clock_ppm"))
            b.gyro.clock_ppm_internal = b.gyro.clock_ppm_pll = read_number(*v, "device.gyro.clock_ppm", -300000, 300000, "ppm");
        if (const Node* v = g->find("bias_dps")) b.gyro.bias_dps = read_vec3(*v, "device.gyro.bias_dps", -100, 100);
        if (const Node* v = g->find("scale")) b.gyro.scale = read_vec3(*v, "device.gyro.scale", 0.5, 1.5);
        // true puts the datasheet's noise back (the ideal preset has none): it did nothing.
        if (const Node* v = g->find("noise"))
            b.gyro.noise_density_dps_rthz = read_bool(*v, "device.gyro.noise") ? chips::Imu3000::Config{}.noise_density_dps_rthz : 0.0;
        if (const Node* v = g->find("clock_jitter_s")) b.gyro.clock_jitter_s = read_number(*v, "device.gyro.clock_jitter_s", 0, 1e-3, "seconds RMS");
        if (const Node* v = g->find("bias_instability_dps")) b.gyro.bias_instability = read_vec3(*v, "device.gyro.bias_instability_dps", 0, 10);
        if (const Node* v = g->find("bias_corr_time_s")) b.gyro.bias_corr_time_s = read_number(*v, "device.gyro.bias_corr_time_s", 1e-3, 1e6, "seconds");
        if (const Node* v = g->find("random_walk_dps_rts")) b.gyro.random_walk = read_vec3(*v, "device.gyro.random_walk_dps_rts", 0, 10);
        if (const Node* v = g->find("misalignment")) b.gyro.misalignment = read_matrix3(*v, "device.gyro.misalignment");
        if (const Node* v = g->find("bias_corr_time_s")) require_partner(*v, "device.gyro.bias_corr_time_s", b.gyro.bias_instability, "device.gyro.bias_instability_dps");
    }
    if (const Node* f = n.find("flash")) {
        only_keys(*f, "device.flash", {"timing", "image"});
        if (const Node* v = f->find("timing"))
            b.flash.timing = read_word(*v, "device.flash.timing", {"typical", "max"}) == "typical"
                                 ? chips::Sst25vf064c::Timing::typical
                                 : chips::Sst25vf064c::Timing::maximum;
        if (const Node* v = f->find("image")) s.flash_image_in = read_text(*v, "device.flash.image");
    }
    if (const Node* bat = n.find("battery")) {
        only_keys(*bat, "device.battery", {"capacity_mAh", "initial_soc", "cells", "dropouts"});
        if (const Node* d = bat->find("dropouts")) {
            if (!d->is_list())
                fail_at(d->where, "key 'device.battery.dropouts': expected a list of {at_s: SECONDS, duration_s: SECONDS}");
            double last_end = -1;
            for (std::size_t i = 0; i < d->list.size(); ++i) {
                const Node& item = d->list[i];
                const std::string where = fmt::format("device.battery.dropouts[{}]", i);
                only_keys(item, where, {"at_s", "duration_s"});
                const Node& at = require(item, "at_s", where);
                chips::PowerSupply::Config::Dropout dr;
                dr.at_s = read_number(at, where + ".at_s", 0, 1e7, "a time in seconds >= 0");
                dr.duration_s = read_number(require(item, "duration_s", where), where + ".duration_s", 1e-6, 1e5, "seconds > 0");
                if (dr.at_s <= last_end)
                    fail_at(at.where, fmt::format("key '{}.at_s': {} s is before the previous dropout ends ({} s); list "
                                                  "dropouts in time order, without overlaps",
                                                  where, dr.at_s, last_end));
                last_end = dr.at_s + dr.duration_s;
                b.power.dropouts.push_back(dr);
            }
        }
        if (const Node* v = bat->find("capacity_mAh")) b.power.capacity_mAh = read_number(*v, "device.battery.capacity_mAh", 1, 1e5, "mAh");
        if (const Node* v = bat->find("initial_soc")) b.power.initial_soc = read_number(*v, "device.battery.initial_soc", 0, 1, "0 = empty, 1 = full");
        if (const Node* v = bat->find("cells")) b.power.cells = static_cast<int>(read_one_of(*v, "device.battery.cells", {3, 4, 5, 6}, "NiMH cells"));
    }
    if (const Node* pc = n.find("pc")) {
        only_keys(*pc, "device.pc", {"baud"});
        if (const Node* v = pc->find("baud")) b.pc.baud = s.pc_baud = read_number(*v, "device.pc.baud", 50, 1e6, "bits per second");
    }
}

void read_mount(const Node& n, Scenario& sc) {
    only_keys(n, "mount", {"roll_deg", "pitch_deg", "yaw_deg", "lever_arm_m"});
    auto& m = sc.spec.mount;
    if (const Node* v = n.find("roll_deg")) m.rotation.roll_deg = read_number(*v, "mount.roll_deg", -180, 180, "degrees");
    if (const Node* v = n.find("pitch_deg")) m.rotation.pitch_deg = read_number(*v, "mount.pitch_deg", -90, 90, "degrees");
    if (const Node* v = n.find("yaw_deg")) m.rotation.yaw_deg = read_number(*v, "mount.yaw_deg", -180, 180, "degrees");
    if (const Node* v = n.find("lever_arm_m")) m.lever_arm_b_m = read_vec3(*v, "mount.lever_arm_m", -2, 2);
}

}  // namespace emu::cli
