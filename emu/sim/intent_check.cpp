#include "intent_check.hpp"

#include <cmath>

#include <fmt/format.h>

#include "models/core/timed_event.hpp"

namespace emu::sim {

using sc_core::sc_time;

namespace {

// Every 50 ms: the instants of the board's supply monitor (emu/board/imu_board.cpp,
// kMonitorPeriod), so the kernel gets no new event times and the firmware's timing, which the
// CPU's poll fast-forward ties to the kernel's events, stays what it was.
const sc_time kLookPeriod(50, sc_core::SC_MS);

// MMA8451Q datasheet Rev 10.3, CTRL_REG1 (0x2A) DR[2:0] bits 5:3, Table "System output data
// rate selection" (chips.md 1.5): 000 800 Hz ... 111 1.56 Hz.
constexpr double kAccelOdrHz[8] = {800, 400, 200, 100, 50, 12.5, 6.25, 1.56};
// XYZ_DATA_CFG (0x0E) FS[1:0]: 00 +-2 g, 01 +-4 g, 10 +-8 g, 11 reserved (chips.md 1.3 table).
constexpr double kAccelRangeG[4] = {2, 4, 8, 0};
// IMU-3000 register map RM-IMU-3000A, DLPF_FS (0x16) FS_SEL[4:3]: 250, 500, 1000, 2000 deg/s
// (chips.md 2.3).
constexpr double kGyroRangeDps[4] = {250, 500, 1000, 2000};

bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); }

int index_of(const double* table, int n, double v) {
    for (int i = 0; i < n; ++i)
        if (same(table[i], v)) return i;
    return -1;
}

std::string firmware_hint(const std::string& key, double want, double has, const std::string& unit,
                          const std::string& writes) {
    return fmt::format("The firmware configures the part itself; the scenario key only says what it is meant to "
                       "set. Either set {} to {} (what this firmware sets), or make the firmware's choice a parameter "
                       "that {} (FW_PARAM in firmware/mcu/fw_param.h, docs/firmware.md \"Firmware parameters\"; "
                       "the logger's: `emu fw info logger`), or build a variant in an emu_add_firmware(NAME SOURCES "
                       "...) line and run it with --firmware NAME. Until then this run is not the {} {} the scenario "
                       "asks for",
                       key, has, writes, want, unit);
}

}  // namespace

bool SensorSetting::operator==(const SensorSetting& o) const {
    return accel_in_use == o.accel_in_use && ctrl_reg1 == o.ctrl_reg1 && xyz_data_cfg == o.xyz_data_cfg &&
           gyro_in_use == o.gyro_in_use && smplrt_div == o.smplrt_div && dlpf_fs == o.dlpf_fs;
}

double mma8451q_odr_hz(std::uint8_t ctrl_reg1) { return kAccelOdrHz[(ctrl_reg1 >> 3) & 7]; }
double mma8451q_range_g(std::uint8_t xyz_data_cfg) { return kAccelRangeG[xyz_data_cfg & 3]; }
double imu3000_range_dps(std::uint8_t dlpf_fs) { return kGyroRangeDps[(dlpf_fs >> 3) & 3]; }

SensorSetting read_setting(const chips::Mma8451q& accel, chips::Imu3000& gyro, const sc_time& t) {
    SensorSetting s;
    // MMA8451Q: CTRL_REG1.ACTIVE (bit 0); the other fields are written in STANDBY only, so
    // ACTIVE means the driver's configuration is complete.
    s.accel_in_use = accel.active();
    s.ctrl_reg1 = accel.peek(chips::Mma8451q::CTRL_REG1);
    s.xyz_data_cfg = accel.peek(chips::Mma8451q::XYZ_DATA_CFG);
    // IMU-3000: the timing generator runs (PWR_MGM.SLEEP bit 6 = 0, CLK_SEL[2:0] != 7, RM
    // reg 62) and the firmware has written a configuration (the power-on values of FIFO_EN,
    // SMPLRT_DIV, DLPF_FS, INT_CFG and USER_CTRL are all 0x00, RM section 2): a gyro no
    // firmware touched runs at 8 kHz, which is no one's intent and no one's data.
    const std::uint8_t pwr = gyro.peek(chips::imu3000_reg::PWR_MGM, t);
    const bool running = !(pwr & 0x40) && (pwr & 0x07) != 7;
    s.smplrt_div = gyro.peek(chips::imu3000_reg::SMPLRT_DIV, t);
    s.dlpf_fs = gyro.peek(chips::imu3000_reg::DLPF_FS, t);
    const bool written = s.smplrt_div || s.dlpf_fs || gyro.peek(chips::imu3000_reg::FIFO_EN, t) || gyro.peek(chips::imu3000_reg::INT_CFG, t) ||
                         gyro.peek(chips::imu3000_reg::USER_CTRL, t);
    s.gyro_in_use = running && written;
    s.gyro_rate_hz = gyro.nominal_sample_rate_hz();
    return s;
}

IntentCheck::IntentCheck(sc_core::sc_module_name n, const SensorIntent& intent, const chips::Mma8451q& accel,
                         chips::Imu3000& gyro, Diagnostics& diag)
    : sc_module(n), intent_(intent), accel_(accel), gyro_(gyro), diag_(diag) {
    SC_METHOD(tick);
    sensitive << ev_;
    dont_initialize();
    emu::notify_at(ev_, kLookPeriod);
}

void IntentCheck::tick() {
    const sc_time t = sc_core::sc_time_stamp();
    look(t);
    // notify_at: the CPU's cache of the kernel's next activity counts notifications.
    emu::notify_at(ev_, t + kLookPeriod);
}

void IntentCheck::look(const sc_time& t) {
    const SensorSetting s = read_setting(accel_, gyro_, t);
    if (have_last_ && s == last_) compare(s, t);
    last_ = s;
    have_last_ = true;
}

void IntentCheck::compare(const SensorSetting& s, const sc_time& t) {
    if (s.accel_in_use) {
        const double odr = mma8451q_odr_hz(s.ctrl_reg1);
        if (!same(odr, intent_.accel_odr_hz)) {
            const int dr = index_of(kAccelOdrHz, 8, intent_.accel_odr_hz);
            mismatch("device.accel.odr_hz", intent_.accel_odr_hz, odr, "Hz",
                     fmt::format("MMA8451Q CTRL_REG1 = 0x{:02X}, DR = {}", s.ctrl_reg1, (s.ctrl_reg1 >> 3) & 7),
                     fmt::format("writes CTRL_REG1.DR = {} (bits 5:3) for {} Hz", dr, intent_.accel_odr_hz), t);
        }
        const double range = mma8451q_range_g(s.xyz_data_cfg);
        if (!same(range, intent_.accel_range_g)) {
            const int fs = index_of(kAccelRangeG, 3, intent_.accel_range_g);
            mismatch("device.accel.range_g", intent_.accel_range_g, range, "g",
                     fmt::format("MMA8451Q XYZ_DATA_CFG = 0x{:02X}, FS = {}", s.xyz_data_cfg, s.xyz_data_cfg & 3),
                     fmt::format("writes XYZ_DATA_CFG.FS = {} (bits 1:0) for +-{} g", fs, intent_.accel_range_g), t);
        }
    }
    if (s.gyro_in_use) {
        if (!same(s.gyro_rate_hz, intent_.gyro_rate_hz)) {
            // Fsample = Finternal / (SMPLRT_DIV + 1); Finternal 8 kHz with DLPF_CFG 0, else 1 kHz
            // (RM reg 21, 22; chips.md 2.3).
            const double d1 = 1000.0 / intent_.gyro_rate_hz - 1, d8 = 8000.0 / intent_.gyro_rate_hz - 1;
            const bool use1k = same(d1, std::round(d1)) && d1 >= 0 && d1 <= 255;
            const std::string writes =
                use1k ? fmt::format("writes SMPLRT_DIV = {} with DLPF_CFG 1..6 (1 kHz internal) for {} Hz",
                                    std::lround(d1), intent_.gyro_rate_hz)
                      : fmt::format("writes SMPLRT_DIV = {} with DLPF_CFG 0 (8 kHz internal) for {} Hz",
                                    std::lround(d8), intent_.gyro_rate_hz);
            mismatch("device.gyro.rate_hz", intent_.gyro_rate_hz, s.gyro_rate_hz, "Hz",
                     fmt::format("IMU-3000 SMPLRT_DIV = {}, DLPF_FS = 0x{:02X}, DLPF_CFG = {}", s.smplrt_div,
                                 s.dlpf_fs, s.dlpf_fs & 7),
                     writes, t);
        }
        const double range = imu3000_range_dps(s.dlpf_fs);
        if (!same(range, intent_.gyro_range_dps)) {
            const int fs = index_of(kGyroRangeDps, 4, intent_.gyro_range_dps);
            mismatch("device.gyro.range_dps", intent_.gyro_range_dps, range, "deg/s",
                     fmt::format("IMU-3000 DLPF_FS = 0x{:02X}, FS_SEL = {}", s.dlpf_fs, (s.dlpf_fs >> 3) & 3),
                     fmt::format("writes DLPF_FS.FS_SEL = {} (bits 4:3) for +-{} deg/s", fs, intent_.gyro_range_dps),
                     t);
        }
    }
}

void IntentCheck::mismatch(const std::string& key, double intended, double configured, const std::string& unit,
                           const std::string& registers, const std::string& how, const sc_time& t) {
    for (const auto& m : mismatches_)
        if (m.key == key) return;  // once per key: the first time it is seen
    mismatches_.push_back({key, intended, configured, registers, t});
    diag_.error(t, key.rfind("device.accel", 0) == 0 ? accel_.config().name : std::string(gyro_.basename()),
                "scenario-not-honoured",
                fmt::format("{}: the scenario intends {} {}, the firmware set {} {} ({}). {}", key, intended, unit,
                            configured, unit, registers, firmware_hint(key, intended, configured, unit, how)));
}

nlohmann::ordered_json IntentCheck::to_json() const {
    auto a = nlohmann::ordered_json::array();
    for (const auto& m : mismatches_)
        a.push_back({{"key", m.key}, {"intended", m.intended}, {"configured", m.configured},
                     {"registers", m.registers}, {"t_s", m.t.to_seconds()}});
    return a;
}

}  // namespace emu::sim
