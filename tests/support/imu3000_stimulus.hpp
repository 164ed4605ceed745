// IMU-3000 test inputs shared by the chip tests (tests/chips) and the conformance replays
// (tests/conformance): a constant angular rate at a fixed die temperature, and a noiseless
// configuration, so that register values can be asserted to the LSB.
#pragma once

#include <Eigen/Core>

#include "models/chips/imu3000.hpp"
#include "models/core/stimulus.hpp"

namespace emu::test {

// A constant angular rate (deg/s per axis) at a constant temperature (deg C).
inline emu::ImuStimulus constant_rate(double x_dps, double y_dps, double z_dps, double temp_c = 25.0) {
    emu::ImuStimulus s;
    s.angular_rate_dps = [=](double) { return Eigen::Vector3d(x_dps, y_dps, z_dps); };
    s.temperature_c = [=](double) { return temp_c; };
    return s;
}

// The default configuration with the rate noise off (the outputs are the exact transfer function).
inline emu::chips::Imu3000::Config quiet() {
    emu::chips::Imu3000::Config c;
    c.noise_density_dps_rthz = 0.0;
    return c;
}

}  // namespace emu::test
