// What the scenario's device keys ask of the sensors (device.accel.odr_hz, device.accel.range_g,
// device.gyro.rate_hz, device.gyro.range_dps) against what the firmware wrote into the parts.
// The firmware configures the chips; the keys only say what it is meant to set. A key the
// firmware does not honour is an error finding (`scenario-not-honoured`) and fails the
// `scenario_not_honoured` check (docs/checks.md), instead of a run that silently looks like
// the default one (issue #10, section 4).
//
// When: a sensor's configuration counts once it is in use (MMA8451Q ACTIVE; IMU-3000 running
// with a configuration the firmware wrote) and has not changed between two looks 50 ms apart
// (a driver writes its registers one after another: the state between two writes is not what
// it configures). It is looked at every 50 ms and at the end of the run.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <systemc>

#include "models/chips/imu3000.hpp"
#include "models/chips/mma8451q.hpp"
#include "models/core/diagnostics.hpp"

namespace emu::sim {

// The scenario's values (RunSpec::accel_odr_hz, ...).
struct SensorIntent {
    double accel_odr_hz = 100, accel_range_g = 2, gyro_rate_hz = 100, gyro_range_dps = 250;
};

// One look at the parts' registers.
struct SensorSetting {
    bool accel_in_use = false;
    std::uint8_t ctrl_reg1 = 0, xyz_data_cfg = 0;  // MMA8451Q 0x2A, 0x0E
    bool gyro_in_use = false;
    std::uint8_t smplrt_div = 0, dlpf_fs = 0;      // IMU-3000 0x15, 0x16
    double gyro_rate_hz = 0;                        // from SMPLRT_DIV and DLPF_CFG
    bool operator==(const SensorSetting& o) const;
};

SensorSetting read_setting(const chips::Mma8451q& accel, chips::Imu3000& gyro, const sc_core::sc_time& t);

// Register values to units (datasheet tables; chips.md 1.5, 2.3).
double mma8451q_odr_hz(std::uint8_t ctrl_reg1);
double mma8451q_range_g(std::uint8_t xyz_data_cfg);
double imu3000_range_dps(std::uint8_t dlpf_fs);

class IntentCheck : public sc_core::sc_module {
public:
    SC_HAS_PROCESS(IntentCheck);
    IntentCheck(sc_core::sc_module_name n, const SensorIntent& intent, const chips::Mma8451q& accel,
                chips::Imu3000& gyro, Diagnostics& diag);

    // The last look, at the end of the run (before the summary is written).
    void finish(const sc_core::sc_time& t) { look(t); }

    struct Mismatch {
        std::string key;        // "device.accel.odr_hz"
        double intended, configured;
        std::string registers;  // "CTRL_REG1 = 0x19 (DR = 3)"
        sc_core::sc_time t;     // when first seen
    };
    const std::vector<Mismatch>& mismatches() const { return mismatches_; }
    // For summary.json: device.not_honoured.
    nlohmann::ordered_json to_json() const;

private:
    void tick();
    void look(const sc_core::sc_time& t);
    void compare(const SensorSetting& s, const sc_core::sc_time& t);
    void mismatch(const std::string& key, double intended, double configured, const std::string& unit,
                  const std::string& registers, const std::string& how, const sc_core::sc_time& t);

    SensorIntent intent_;
    const chips::Mma8451q& accel_;
    chips::Imu3000& gyro_;
    Diagnostics& diag_;
    SensorSetting last_;
    bool have_last_ = false;
    std::vector<Mismatch> mismatches_;
    sc_core::sc_event ev_;
};

}  // namespace emu::sim
