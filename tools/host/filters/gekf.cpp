// gekf: gravity-direction error-state (multiplicative) EKF with gyro-bias states and adaptive
// trust in the accelerometer. Our design, from standard parts:
//
//   nominal   q_nb, b (gyro bias, rad/s, body); q ← q ⊗ exp((ω_m − b)·dt)
//   error     δx = [δθ (3, body-frame rotation vector: q = q̂ ⊗ exp(δθ)); δb (3)]
//             (multiplicative EKF: Lefferts, Markley & Shuster 1982; Markley 2003 JGCD 26(2);
//             Solà 2017 "Quaternion kinematics for the error-state Kalman filter" §7)
//   F         δθ' = exp(−[ω̂]× dt)·δθ − dt·δb,   δb' = δb
//   Q         gyro white noise σ_g²·dt on δθ, bias random walk σ_b²·dt on δb (Solà 2017 §7.2.3)
//   z         the direction of the specific force, z = f_B/|f_B|, against h = −R_nbᵀ·e_z (the
//             up direction in B; f_B = (0, 0, −1) g at rest); H = [[h]×, 0]
//   R         σ² I with σ² = σ_a² + (k_f·(|f| − 1 g))² + (k_w·|ω|)²: the accelerometer is
//             trusted less when |f| departs from 1 g (translational acceleration, Sabatini 2006
//             IEEE TBME 53(7) §II-C; Suh 2010 IEEE TIM 59(12)) or when the body turns fast
//             (centripetal and tangential acceleration at the lever arm grow with ω); beyond
//             | |f| − 1 g | > f_reject_g the update is skipped. The variance is per 100 Hz
//             sample and scales with 0.01 s/dt (see step()). No χ² innovation gate: on BROAD it
//             changed nothing, and a gate can lock a filter out for good once it is far off.
//
// Heading (rotation about the vertical) is unobservable without a magnetometer: its variance
// grows and yaw drifts, as for every 6-D filter; roll and pitch do not.
//
// Tuning (the defaults): a grid over accel_noise, k_f, k_w, gyro_noise_dps and bias_rw_dps_s on
// BROAD trial 10 at its own rate (285.7 Hz) together with the two synthetic motions of
// tests/host/test_filters.cpp (0.5 Hz roll sine; roll/pitch/yaw with a ±0.3 g sway), then
// checked without change on trial 12 and on both trials at 100 Hz quantised as the device.
// The same defaults serve emulator runs. docs/filters.md has the numbers.
#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "tools/host/filters/all.hpp"
#include "tools/host/quat.hpp"

namespace emu::host::filters {
namespace {

using Mat6 = Eigen::Matrix<double, 6, 6>;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
    Eigen::Matrix3d s;
    s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return s;
}

class Gekf final : public Filter {
public:
    explicit Gekf(const ParamValues& p)
        : sg_(p("gyro_noise_dps") * quat::kRadPerDeg),
          sb_(p("bias_rw_dps_s") * quat::kRadPerDeg),
          sa_(p("accel_noise")),
          kf_(p("k_f")),
          kw_(p("k_w") / quat::kRadPerDeg),
          f_reject_(p("f_reject_g")),
          f_dead_(p("f_deadband_g")),
          p0_att_(std::pow(p("p0_att_deg") * quat::kRadPerDeg, 2)),
          p0_bias_(std::pow(p("p0_bias_dps") * quat::kRadPerDeg, 2)),
          bias_max_(p("bias_max_dps") * quat::kRadPerDeg) {}

    void start(const Eigen::Vector3d& a, const Eigen::Vector3d& w) override {
        q_ = quat::tilt_from_down(-a);
        w_prev_ = w;
        b_.setZero();
        p_.setZero();
        p_.topLeftCorner<3, 3>() = p0_att_ * Eigen::Matrix3d::Identity();
        p_.bottomRightCorner<3, 3>() = p0_bias_ * Eigen::Matrix3d::Identity();
    }

    void step(const Eigen::Vector3d& a, const Eigen::Vector3d& w_m, double dt) override {
        // Prediction, with the step's mean rate (trapezoidal, as the gyro baseline).
        const Eigen::Vector3d w = 0.5 * (w_prev_ + w_m) - b_;
        w_prev_ = w_m;
        const Eigen::Quaterniond dq = quat::exp_rotvec(w * dt);
        q_ = quat::mul(q_, dq).normalized();
        Mat6 f = Mat6::Identity();
        f.topLeftCorner<3, 3>() = dq.toRotationMatrix().transpose();  // exp(−[ω]× dt)
        f.topRightCorner<3, 3>() = -dt * Eigen::Matrix3d::Identity();
        p_ = f * p_ * f.transpose();
        p_.topLeftCorner<3, 3>().diagonal().array() += sg_ * sg_ * dt;
        p_.bottomRightCorner<3, 3>().diagonal().array() += sb_ * sb_ * dt;

        // Update with the gravity direction.
        const double fn = a.norm();
        const double df = std::abs(fn - 1.0);
        if (fn > 1e-6 && df <= f_reject_) {
            const Eigen::Vector3d z = a / fn;
            const Eigen::Vector3d h = -quat::down_in_body(q_);
            Eigen::Matrix<double, 3, 6> hm = Eigen::Matrix<double, 3, 6>::Zero();
            hm.leftCols<3>() = skew(h);
            // The direction error from motion is not white: it lasts as long as the motion, so
            // more samples per second carry no more information. The variance is stated per
            // 100 Hz sample and scaled by 0.01 s/dt, which makes the filter's behaviour
            // independent of the sample rate (the same tuning at 100 Hz and 285.7 Hz).
            // |f| within f_deadband_g of 1 g counts as 1 g, so that an accelerometer scale or offset
            // error of a few per cent (an uncalibrated MMA8451Q: ±2.5 % sensitivity, ±20 mg
            // offset, datasheet table 2) does not silence the accelerometer at rest.
            const double df_motion = std::max(0.0, df - f_dead_);
            const double var = (sa_ * sa_ + std::pow(kf_ * df_motion, 2) + std::pow(kw_ * w.norm(), 2)) * (0.01 / dt);
            const Eigen::Matrix3d s = hm * p_ * hm.transpose() + var * Eigen::Matrix3d::Identity();
            const Eigen::Vector3d y = z - h;
            const Eigen::Matrix<double, 6, 3> k = p_ * hm.transpose() * s.inverse();
            const Eigen::Matrix<double, 6, 1> dx = k * y;
            q_ = quat::mul(q_, quat::exp_rotvec(dx.head<3>())).normalized();
            b_ += dx.tail<3>();
            for (int i = 0; i < 3; ++i) b_(i) = std::clamp(b_(i), -bias_max_, bias_max_);
            // Joseph form keeps P positive definite (Bucy & Joseph 1968).
            const Mat6 ikh = Mat6::Identity() - k * hm;
            p_ = ikh * p_ * ikh.transpose() + var * k * k.transpose();
        }
        p_ = 0.5 * (p_ + p_.transpose());
    }

    Eigen::Quaterniond q_nb() const override { return q_; }
    double p_trace() const override { return p_.trace(); }

private:
    double sg_, sb_, sa_, kf_, kw_, f_reject_, f_dead_, p0_att_, p0_bias_, bias_max_;
    Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
    Eigen::Vector3d b_ = Eigen::Vector3d::Zero();
    Eigen::Vector3d w_prev_ = Eigen::Vector3d::Zero();
    Mat6 p_ = Mat6::Identity();
};

}  // namespace

FilterInfo gekf_info() {
    FilterInfo i;
    i.name = "gekf";
    i.description = "error-state EKF: gravity direction with adaptive trust, gyro-bias states (our design)";
    i.params = {
        {"gyro_noise_dps", 0.1, "gyro white noise and model error, deg/s/√Hz (IMU-3000 datasheet: 0.01; tuned)", 1e-9, 1e6},
        {"bias_rw_dps_s", 0.002, "gyro bias random walk, deg/s/√s (tuned)"},
        {"accel_noise", 0.1, "accelerometer direction noise at rest, rad per 100 Hz sample (tuned)", 1e-9, 1e6},
        {"k_f", 30.0, "extra direction noise per g of | |f| − 1 g |, rad/g (tuned)"},
        {"k_w", 0.03, "extra direction noise per deg/s of rate, rad/(deg/s) (tuned)"},
        {"f_deadband_g", 0.0, "| |f| − 1 g | below this counts as 0 (for uncalibrated data, e.g. 0.05), g"},
        {"f_reject_g", 0.5, "skip the update when | |f| − 1 g | exceeds this, g", 0, 100},
        {"p0_att_deg", 5.0, "initial attitude standard deviation, deg"},
        {"p0_bias_dps", 1.0, "initial gyro-bias standard deviation, deg/s"},
        {"bias_max_dps", 10.0, "bias estimates are clamped to ±this, deg/s"},
    };
    i.has_p_trace = true;
    i.make = [](const ParamValues& p) { return std::make_unique<Gekf>(p); };
    return i;
}

}  // namespace emu::host::filters
