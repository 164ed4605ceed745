// seed_ekf: the seed's 7-state quaternion extended Kalman filter, as its section 6.4 describes it
// (after Bachmann et al. 2001, "Inertial and magnetic posture tracking for inserting humans
// into networked virtual environments", ACM VRST; the seed's ref. [6]).
//
//   state   x = [ω (3, rad/s, body); q (4, q_nb)]                               (§6.4.4)
//   process ω̇ = (−ω + w)/τ, q̇ = ½ q ⊗ ω, τ = 0.5 s                         (eqs. 6.24–6.25)
//   F       discretised Jacobian, eq. 6.29: e^(−δ/τ) on ω, I + δ/2·∂(q⊗ω)/∂q on q and
//           δ/2·∂(q⊗ω)/∂ω coupling q to ω; δ = the sample interval (0.01 s at the seed's 100 Hz)
//   Q       from the process model (§6.4.4 prints no formula): the discrete covariance of the
//           first-order Gauss–Markov rate, D/(2τ)·(1 − e^(−2δ/τ)) on ω, 0 on q (Bachmann 2001)
//   z       [gyro ω (rad/s); q from the accelerometer's roll and pitch, eqs. 6.20–6.22], C = I
//   R       diag(0.2, 0.2, 0.2, 1e-5, 1e-5, 1e-5, 1e-5), as printed (§6.4.4)
//   x̂0, P0 not given by the seed: ω = 0, q = the first accelerometer quaternion, P0 = I
//
// Corrections of the seed's printing errors (docs/filters.md says each with its evidence):
//  1. eq. 6.12, the quaternion product, is misprinted (s0 = q1r1 + q2r2 + q3r3 has lost q0r0 and
//     its signs; the vector part has the cross product's sign flipped). We use the Hamilton
//     product, the one under which eq. 6.22 is the ZYX quaternion and eq. 6.29's Jacobian is the
//     derivative of ½ q ⊗ ω: written out below as its right-multiplication matrix (omega) and
//     its derivative in ω (xi), as the seed's eqs. 6.25-6.29 are.
//  2. eq. 6.21, pitch = atan(a_z / √(a_y² + a_z²)), must read a_x in the numerator: the pitch
//     is the elevation of the x axis (the seed's source, ref. [71] Wang, Hsu & Liu 2010, and
//     Pedley, Freescale AN3461 eq. 26, write a_x there; with a_z it gives −45° on a level board).
//     With the body FRD specific force f_B = (sθ, −sφcθ, −cφcθ): θ = atan2(f_x, √(f_y² + f_z²)).
//  3. eq. 6.26 rows 4 and 6 and eq. 6.29 row 4 have index typos; F here is the exact Jacobian of
//     eq. 6.25 (the printed F agrees with it everywhere else).
//  4. q and −q are the same attitude: the accelerometer quaternion is flipped into the
//     hemisphere of the prediction before the update (otherwise C = I would average q and −q
//     near roll ±180°), and q is renormalised after each update (Bachmann 2001 does the same).
#include <cmath>

#include <Eigen/Dense>

#include "tools/host/filters/all.hpp"
#include "tools/host/quat.hpp"

namespace emu::host::filters {
namespace {

using Vec7 = Eigen::Matrix<double, 7, 1>;
using Mat7 = Eigen::Matrix<double, 7, 7>;

// eqs. 6.20 and 6.21 (corrected), 6.22: roll and pitch from the body specific force (f_B =
// (0, 0, −1) g at rest), then the ZYX quaternion with zero yaw. The same as
// quat::tilt_from_down(−f_b), kept written out so that each line reads as the seed's equation.
Eigen::Quaterniond accel_quaternion(const Eigen::Vector3d& f_b) {
    // eq. 6.20's three branches are atan2(−a_y, −a_z) for a specific force that reads −1 g on
    // z_B at rest (a_z < 0 is the upright case).
    const double roll = std::atan2(-f_b.y(), -f_b.z());
    const double pitch = std::atan2(f_b.x(), std::hypot(f_b.y(), f_b.z()));  // eq. 6.21 with a_x
    const double cp = std::cos(0.5 * pitch), sp = std::sin(0.5 * pitch);
    const double cr = std::cos(0.5 * roll), sr = std::sin(0.5 * roll);
    return Eigen::Quaterniond(cp * cr, cp * sr, sp * cr, -sp * sr);  // eq. 6.22
}

class SeedEkf final : public Filter {
public:
    explicit SeedEkf(const ParamValues& p)
        : tau_s_(p("tau_s")), d_(p("D")), r_rate_(p("r_rate")), r_quat_(p("r_quat")), p0_(p("p0")) {}

    void start(const Eigen::Vector3d& a, const Eigen::Vector3d&) override {
        x_.setZero();
        const Eigen::Quaterniond q = accel_quaternion(a);
        x_.segment<4>(3) << q.w(), q.x(), q.y(), q.z();
        p_ = p0_ * Mat7::Identity();
    }

    void step(const Eigen::Vector3d& a, const Eigen::Vector3d& w_meas, double dt) override {
        const double e = std::exp(-dt / tau_s_);
        const Eigen::Vector3d w = x_.head<3>();
        const Eigen::Vector4d q = x_.segment<4>(3);
        // ∂(q ⊗ ω)/∂q, the right-multiplication matrix of the pure quaternion (0, ω).
        Eigen::Matrix4d omega;
        omega << 0, -w.x(), -w.y(), -w.z(),  //
            w.x(), 0, w.z(), -w.y(),         //
            w.y(), -w.z(), 0, w.x(),         //
            w.z(), w.y(), -w.x(), 0;
        // ∂(q ⊗ ω)/∂ω (eq. 6.29's lower-left block, row 4 corrected).
        Eigen::Matrix<double, 4, 3> xi;
        xi << -q(1), -q(2), -q(3),  //
            q(0), -q(3), q(2),      //
            q(3), q(0), -q(1),      //
            -q(2), q(1), q(0);
        Mat7 f = Mat7::Zero();
        f.topLeftCorner<3, 3>() = e * Eigen::Matrix3d::Identity();
        f.block<4, 3>(3, 0) = 0.5 * dt * xi;
        f.block<4, 4>(3, 3) = Eigen::Matrix4d::Identity() + 0.5 * dt * omega;
        // Prediction: ω decays as the Gauss–Markov mean; q by one Euler step of eq. 6.25.
        Vec7 xp;
        xp.head<3>() = e * w;
        xp.segment<4>(3) = q + 0.5 * dt * omega * q;
        Mat7 qn = Mat7::Zero();
        qn.topLeftCorner<3, 3>() = (d_ / (2 * tau_s_)) * (1 - std::exp(-2 * dt / tau_s_)) * Eigen::Matrix3d::Identity();
        const Mat7 pp = f * p_ * f.transpose() + qn;
        // Measurement, C = I.
        Eigen::Quaterniond qa = accel_quaternion(a);
        Eigen::Vector4d qav(qa.w(), qa.x(), qa.y(), qa.z());
        if (qav.dot(xp.segment<4>(3)) < 0) qav = -qav;  // correction 4: same hemisphere
        Vec7 z;
        z.head<3>() = w_meas;
        z.segment<4>(3) = qav;
        Vec7 r;
        r << r_rate_, r_rate_, r_rate_, r_quat_, r_quat_, r_quat_, r_quat_;
        const Mat7 s = pp + Mat7(r.asDiagonal());
        const Mat7 k = pp * s.inverse();  // K = P⁻Cᵀ(CP⁻Cᵀ + R)⁻¹ with C = I (Fig 6.2)
        x_ = xp + k * (z - xp);
        p_ = (Mat7::Identity() - k) * pp;
        p_ = 0.5 * (p_ + p_.transpose());  // keep P symmetric against rounding
        x_.segment<4>(3).normalize();
    }

    Eigen::Quaterniond q_nb() const override { return Eigen::Quaterniond(x_(3), x_(4), x_(5), x_(6)); }
    double p_trace() const override { return p_.trace(); }

private:
    double tau_s_, d_, r_rate_, r_quat_, p0_;
    Vec7 x_ = Vec7::Zero();
    Mat7 p_ = Mat7::Identity();
};

}  // namespace

FilterInfo seed_ekf_info() {
    FilterInfo i;
    i.name = "seed_ekf";
    i.description = "the seed's 7-state quaternion EKF (section 6.4, Bachmann 2001), printing errors corrected";
    i.params = {
        {"tau_s", 0.5, "time constant of the limb-rate process model, s (seed §6.4.4: τ = 0.5 s)", 0.001, 1000},
        {"D", 1.0, "variance (PSD) of the process white noise w, (rad/s)²·s; Q_ω = D/(2τ)(1 − e^(−2δ/τ)) "
                   "(Bachmann 2001; the seed prints no value: 1 gives a 1 rad/s stationary rate spread)"},
        {"r_rate", 0.2, "measurement variance of the gyro rate, (rad/s)² (seed §6.4.4 R)", 1e-12, 1e6},
        {"r_quat", 1e-5, "measurement variance of each accelerometer quaternion component (seed §6.4.4 R)", 1e-12, 1e6},
        {"p0", 1.0, "initial covariance P0 = p0·I (not given by the seed)"},
    };
    i.has_p_trace = true;
    i.make = [](const ParamValues& p) { return std::make_unique<SeedEkf>(p); };
    return i;
}

}  // namespace emu::host::filters
