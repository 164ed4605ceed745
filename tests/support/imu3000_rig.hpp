// The bench of the IMU-3000 tests that play a host on the bus (tests/chips, tests/conformance):
// the MCU harness (simulated time and the diagnostics sink), one I2C bus with the gyro alone on it at 0x68 (AD0 low), and its stimulus.
// The test body plays the host on `bus` (the conformance replays through an I2cShim,
// conformance/imu3000_i2c_shim.hpp) and the replays end with require_no_findings(): correct use
// of the part leaves the diagnostics sink empty.
#pragma once

#include <utility>

#include <doctest/doctest.h>

#include "models/chips/imu3000.hpp"
#include "models/core/i2c.hpp"
#include "support/imu3000_stimulus.hpp"
#include "support/mcu_harness.hpp"

namespace emu::test {

struct Imu3000Rig {
    McuHarness h;
    emu::I2cBus bus{"i2c", h.diag};
    emu::ImuStimulus stim;  // the gyro keeps a reference: it lives as long as the rig
    emu::chips::Imu3000 gyro;
    explicit Imu3000Rig(emu::ImuStimulus s, const emu::chips::Imu3000::Config& cfg = quiet())
        : stim(std::move(s)), gyro("gyro", h.diag, stim, cfg) {
        bus.add_target(&gyro);
    }
};

// Fails the test case with each finding's source, code and message, if any.
inline void require_no_findings(const emu::Diagnostics& d) {
    for (const auto& f : d.findings())
        FAIL_CHECK("unexpected finding " << f.source << "/" << f.code << ": " << f.message);
    CHECK(d.findings().empty());
}

}  // namespace emu::test
