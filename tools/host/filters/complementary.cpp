// complementary: the classic first-order complementary filter on roll and pitch (Higgins 1975,
// "A comparison of complementary and Kalman filtering", IEEE TAES 11(3); Colton 2007, "The
// balance filter", MIT): angle = α·(angle + rate·dt) + (1 − α)·angle_accel with α = τ/(τ + dt),
// i.e. the gyro high-passed and the accelerometer low-passed at the crossover 1/(2πτ).
// The rates are the ZYX Euler rates of the body rate (Titterton & Weston 2004, eq. 3.52):
//   φ̇ = p + (q sφ + r cφ) tθ,   θ̇ = q cφ − r sφ,   ψ̇ = (q sφ + r cφ)/cθ
// yaw is integrated only. The accelerometer angles are those of the `accel` baseline; the blend
// takes the short way round ±180° in roll.
#include <algorithm>
#include <cmath>

#include "tools/host/filters/all.hpp"
#include "tools/host/quat.hpp"

namespace emu::host::filters {
namespace {

class Complementary final : public Filter {
public:
    explicit Complementary(const ParamValues& p) : tau_s_(p("tau_s")) {}

    void start(const Eigen::Vector3d& a, const Eigen::Vector3d& w) override {
        w_prev_ = w;
        const Eigen::Vector3d e = quat::to_euler(quat::tilt_from_down(-a));
        roll_ = e.x();
        pitch_ = e.y();
        yaw_ = 0;
    }

    void step(const Eigen::Vector3d& a, const Eigen::Vector3d& w_m, double dt) override {
        const Eigen::Vector3d w = 0.5 * (w_prev_ + w_m);  // trapezoidal, as the gyro baseline
        w_prev_ = w_m;
        const double sr = std::sin(roll_), cr = std::cos(roll_);
        // Keep away from the gimbal lock of the Euler rates (|pitch| < 89.9°).
        const double cp = std::max(std::cos(pitch_), 1.7e-3), tp = std::sin(pitch_) / cp;
        const double roll_g = roll_ + dt * (w.x() + (w.y() * sr + w.z() * cr) * tp);
        const double pitch_g = pitch_ + dt * (w.y() * cr - w.z() * sr);
        yaw_ += dt * (w.y() * sr + w.z() * cr) / cp;
        const Eigen::Vector3d e = quat::to_euler(quat::tilt_from_down(-a));
        const double alpha = tau_s_ / (tau_s_ + dt);
        const double d_roll = std::remainder(e.x() - roll_g, 2 * quat::kPi);
        roll_ = std::remainder(roll_g + (1 - alpha) * d_roll, 2 * quat::kPi);
        pitch_ = std::clamp(alpha * pitch_g + (1 - alpha) * e.y(), -quat::kPi / 2, quat::kPi / 2);
        yaw_ = std::remainder(yaw_, 2 * quat::kPi);
    }

    Eigen::Quaterniond q_nb() const override { return quat::from_euler(roll_, pitch_, yaw_); }

private:
    double tau_s_;
    double roll_ = 0, pitch_ = 0, yaw_ = 0;
    Eigen::Vector3d w_prev_ = Eigen::Vector3d::Zero();
};

}  // namespace

FilterInfo complementary_info() {
    FilterInfo i;
    i.name = "complementary";
    i.description = "first-order complementary filter on roll and pitch (Higgins 1975), crossover tau_s";
    i.params = {{"tau_s", 1.0, "time constant of the crossover, s (Colton 2007 suggests ~1 s for slow motion)", 0.001, 1000}};
    i.make = [](const ParamValues& p) { return std::make_unique<Complementary>(p); };
    return i;
}

}  // namespace emu::host::filters
