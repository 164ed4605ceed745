// Frames and what the chips feel: Euler ZYX <-> quaternion, S from B with the mount, and the
// stimulus the sensor models sample (docs/conventions.md).
//
// Notes
// - Euler angles at pitch +-90 deg (gimbal lock) come back with roll = 0 and the whole
//   rotation about the vertical in yaw.
// - The lever arm is already in the trajectory (make_profile takes the mount); the stimulus
//   only rotates B into S.
// - Temperature is what the trajectory says (25 C today: no thermal model).
#include <algorithm>
#include <cmath>

#include "models/motion/jet.hpp"
#include "models/motion/trajectory.hpp"

namespace emu::motion {

Euler euler_of(const Eigen::Quaterniond& q_nb) {
    const Eigen::Matrix3d r = q_nb.normalized().toRotationMatrix();  // R_nb = Rz(yaw) Ry(pitch) Rx(roll)
    Euler e;
    const double s = std::clamp(-r(2, 0), -1.0, 1.0);
    e.pitch_deg = std::asin(s) / kDeg;
    if (std::abs(s) > 1 - 1e-12) {
        e.roll_deg = 0;
        // R = Rz(yaw -+ roll) Ry(+-90): only the combination is defined; put it in yaw.
        e.yaw_deg = std::atan2(-r(0, 1), r(1, 1)) / kDeg;
    } else {
        e.roll_deg = std::atan2(r(2, 1), r(2, 2)) / kDeg;
        e.yaw_deg = std::atan2(r(1, 0), r(0, 0)) / kDeg;
    }
    return e;
}

Eigen::Quaterniond quat_of(const Euler& e) {
    using Eigen::AngleAxisd;
    using Eigen::Vector3d;
    return Eigen::Quaterniond(AngleAxisd(e.yaw_deg * kDeg, Vector3d::UnitZ()) *
                              AngleAxisd(e.pitch_deg * kDeg, Vector3d::UnitY()) *
                              AngleAxisd(e.roll_deg * kDeg, Vector3d::UnitX()));
}

Eigen::Matrix3d sensor_from_body(const Mount& mount) {
    // Face-up board: S0 = (x_B, -y_B, -z_B). The mount rotation R_m takes S vectors into S0
    // (as q_nb takes B into N), its Euler axes being the face-up board's own.
    const Eigen::Matrix3d s0_from_b = Eigen::Vector3d(1, -1, -1).asDiagonal();
    const Eigen::Matrix3d s0_from_s = quat_of(mount.rotation).toRotationMatrix();
    return s0_from_s.transpose() * s0_from_b;
}

ImuStimulus stimulus_of(const Trajectory& traj, const Mount& mount) {
    const Eigen::Matrix3d c_sb = sensor_from_body(mount);
    ImuStimulus s;
    s.specific_force_g = [&traj, c_sb](double t) -> Eigen::Vector3d { return c_sb * traj.at(t).f_b_g; };
    s.angular_rate_dps = [&traj, c_sb](double t) -> Eigen::Vector3d { return c_sb * traj.omega_b_dps(t); };
    s.temperature_c = [&traj](double t) { return traj.temperature_c(t); };
    return s;
}

}  // namespace emu::motion
