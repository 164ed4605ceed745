// robust: the default filter. Gyro strapdown with the accelerometer averaged in the gyro's own
// frame; an honest uncertainty that grows while the gyro is clipped; the rotation a clipped gyro
// could not report bridged by the body's inertia; run forward and backward over the recording
// and combined (a two-filter smoother: emu fuse works offline).
//
// Structure (the split of VQF: Laidig & Seel 2023, "VQF: Highly accurate IMU orientation
// estimation with bias estimation and magnetic disturbance rejection", Information Fusion 91;
// our own code and our own gain law):
//
//   q_nb = q_a ⊗ q_g
//   q_g   body → I, the gyro alone: q_g ← q_g ⊗ exp((ω − b)·dt), ω the rate at the step's middle.
//   ā_I   the specific force carried into I (a_I = R(q_g)·f_B) and averaged there.
//   q_a   I → NED, a tilt only: each step it turns R(q_a)·ā_I onto "up" (0, 0, −1).
//
// Why averaging in I rejects linear acceleration (the principle): f = g + a_lin, and the mean of
// a_lin over a window T in an inertial frame is Δv/T. A worn or hand-held sensor's velocity is
// bounded (|v| ≲ 1–2 m/s), so the mean specific force over seconds is gravity to within
// 2·v_max/T whatever the taps, steps or vibration did inside the window — as long as the frame
// the mean is taken in does not turn, and I turns only by the gyro's error. The samples are
// weighted alike: weighting each by its momentary quality biases the mean when the quality
// follows the motion's phase (gekf's walk, docs/filters.md). The mean is two first-order stages
// (attenuation 1/(ωτ)², as VQF's second-order low-pass).
//
// The gyro's group delay: a MEMS gyro's samples are its digital low-pass filter's output, which
// lags the motion (IMU-3000 register map, DLPF_CFG table: 4.8 ms at the logger's 42 Hz; our
// model's 2nd-order Butterworth at 42 Hz: 5.4 ms). The rate for the step from t−dt to t is the
// rate at t − dt/2 + gyro_delay_s, interpolated between the step's two samples (0 gives the
// trapezoidal rule of the other filters). On BROAD, 4 ms is best on all eight trials
// (docs/filters.md).
//
// The gyro clipped (ImuSample::gyro_clipped: the decoder's end counts, device_like, or
// `emu fuse --gyro-range-dps`): a clipped axis reads a
// lower bound on the rate, so while it is clipped the attitude's uncertainty p (rad², of ā_I's
// direction) grows by clip_rate_sigma_dps per second, and the average's gain rises from its
// steady dt/tau_s to p/(p + r), r the sample's apparent-tilt variance: larger when | |f| − 1 g |
// has been large over the last f_window_s (it is a lower bound on |a_lin|, and motion
// acceleration lasts). A clipped accelerometer sample has |f| ≥ 2 g, so the same rule counts at
// least 1 g of linear acceleration in it and its neighbours. When the gyro's spell ends, the
// rotation it missed is bridged (bridge_spell) and the spell is filtered again with it (a replay
// from the state before the spell), so that what follows starts from the better attitude;
// offline (smooth = 1) the replayed attitudes also replace the spell's own estimates, which took
// full scale for the rate (Filter::revised; on BROAD 07/09 as the device records them
// 11.9/7.7° → 9.0/6.1°).
//
// Smoothing: the backward pass meets each clipped spell from its other end, where its own error
// is small; the two estimates of gravity are weighted by 1/(p + (1°)²) (fuse(),
// FilterInfo::make_backward). On BROAD's fast rotation at 100 Hz this more than halves the error.
//
// Gyro bias: estimated at rest (rate and specific force within thresholds of their 0.5 s means for
// rest_s; the bias then follows the mean rate), as VQF's rest detection.
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "tools/host/filters/all.hpp"
#include "tools/host/quat.hpp"

namespace emu::host::filters {
namespace {

class Robust final : public Filter {
public:
    explicit Robust(const ParamValues& p)
        : tau_s_(p("tau_s")),
          r_(std::pow(p("accel_tilt_noise_deg") * quat::kRadPerDeg, 2)),
          kf_(p("k_f")),
          s_clip_(p("clip_rate_sigma_dps") * quat::kRadPerDeg),
          bridge_sigma_(p("bridge_sigma")),
          e_max_(p("clip_rate_max_dps") * quat::kRadPerDeg),
          f_window_s_(p("f_window_s")),
          rest_w_(p("rest_gyro_dps") * quat::kRadPerDeg),
          rest_a_(p("rest_accel_g")),
          rest_s_(p("rest_s")),
          bias_tau_(p("bias_tau_s")),
          gyro_delay_s_(p("gyro_delay_s")),
          p0_(std::pow(p("p0_deg") * quat::kRadPerDeg, 2)),
          bias_motion_tau_(p("bias_motion_tau_s")),
          bias_max_(p("bias_max_dps") * quat::kRadPerDeg),
          revise_(p("smooth") != 0) {}

    void set_sensor_axes(const Eigen::Matrix3d& body_from_sensor) override { b_from_s_ = body_from_sensor; }

    void start(const Eigen::Vector3d& a, const Eigen::Vector3d& w) override {
        x_.q_g = quat::tilt_from_down(-a);  // I = NED at the start
        x_.q_a = Eigen::Quaterniond::Identity();
        q_nb_ = x_.q_g;
        x_.acc1 = x_.acc2 = x_.q_g * a;
        // The start is one sample's tilt: as uncertain as that (p0_deg), and as any sample, more
        // when |f| is off 1 g (a record that begins in motion, or a backward pass that begins in
        // the middle of a stride).
        f_ms_ = std::pow(a.norm() - 1.0, 2);
        x_.p = p0_ + kf_ * kf_ * f_ms_;
        age_s_ = 0;
        w_prev_ = w;
        b_.setZero();
        lp_w_ = w;
        lp_a_ = a;
        rest_for_s_ = 0;
        rested_ = false;
        const Eigen::Vector3d v = b_from_s_.transpose() * w;
        for (int j = 0; j < 3; ++j) {
            spell_[j] = Spell{};
            spell_[j].prev1 = spell_[j].prev2 = std::abs(v(j));
        }
        buffering_ = false;
    }

    void step(const Eigen::Vector3d& a, const Eigen::Vector3d& w_m, double dt) override {
        step_flagged(a, w_m, dt, 0, 0);
    }

    // The accelerometer's clip flags need no rule of their own: a sample at full scale (±2 g) has
    // |f| ≥ 2 g, so the apparent-tilt noise below already counts at least 1 g of linear
    // acceleration in it and in its neighbours (f_window_s).
    void step_flagged(const Eigen::Vector3d& a, const Eigen::Vector3d& w_m, double dt, std::uint8_t /*aclip*/,
                      std::uint8_t gclip) override {
        revised_.clear();
        // The recent size of | |f| − 1 g | (its mean square over ~f_window_s): motion acceleration
        // lasts, so a sample near 1 g in the middle of a shake is no better than its neighbours.
        const double fn = a.norm();
        const double dev = fn - 1.0;
        const StepGains& g = gains(dt);
        f_ms_ += g.f_ms * (dev * dev - f_ms_);
        // The step's rate: at its middle shifted by the gyro's delay (see above), less the bias.
        const Input in{w_m + g.delay_x * (w_m - w_prev_) - b_, a, dt, fn, fn > 1e-6, f_ms_, g.r_scale, g.k_steady};
        w_prev_ = w_m;

        if (!buffering_ && (gclip || any_spell())) {
            begin_buffer();
        }
        follow_spells(w_m, gclip, t_buf_ + dt, dt);  // also keeps each axis's last two rates
        // Each clipped axis adds clip_rate_sigma·dt of uncertainty (gclip is 0 unless buffering).
        const int clipped_axes = (gclip & 1) + ((gclip >> 1) & 1) + ((gclip >> 2) & 1);
        const double p_clip = clipped_axes * std::pow(s_clip_ * dt, 2);
        if (buffering_) {
            inputs_.push_back(in);
            p_live_.push_back(p_clip);
            t_buf_ += dt;
        }
        advance(x_, in, Eigen::Vector3d::Zero(), p_clip);
        if (buffering_ && (!any_spell() || t_buf_ > kMaxReplay_s)) replay();
        q_nb_ = renormalised(quat::mul(x_.q_a, x_.q_g));
        if (!buffering_ && rest_for_s_ < rest_s_) update_motion_bias();
        update_rest_bias(a, w_m, dt, g);
        age_s_ += dt;
    }

    Eigen::Quaterniond q_nb() const override { return q_nb_; }
    const std::vector<Estimate>& revised() const override { return revised_; }
    // While a spell is buffered its samples are replayed (and revised) when it ends.
    std::size_t revisable() const override { return revise_ && buffering_ ? inputs_.size() : 0; }
    // The excess variance p, plus the youth of the average: until it has seen tau_s of samples
    // it is not yet the mean it is in steady state, and the smoother should lean on the other pass
    // (accel_tilt_noise_deg², fading linearly in the average's age).
    double p_trace() const override { return p_trace_of(x_.p, age_s_); }

private:
    double p_trace_of(double p, double age_s) const {
        const double young = std::max(0.0, 1.0 - age_s * inv_tau_s_);
        return p + r_ * young * young;
    }

    struct State {
        Eigen::Quaterniond q_g = Eigen::Quaterniond::Identity(), q_a = Eigen::Quaterniond::Identity();
        Eigen::Vector3d acc1 = Eigen::Vector3d::Zero(), acc2 = Eigen::Vector3d::Zero();  // the two stages, in I
        double p = 0;  // excess variance of acc2's direction over the steady average, rad²
        Eigen::Vector3d corr = Eigen::Vector3d::Zero();  // the step's tilt correction, NED rotation vector, rad
    };
    struct Input {
        Eigen::Vector3d w;  // the step's rate, bias removed, body, rad/s
        Eigen::Vector3d a;  // specific force at the step's end, body, g
        double dt;
        double fn;        // |a|, g
        bool use_accel;
        double f_ms;      // mean square of | |f| − 1 g | over the last f_window_s, g²
        double r_scale;   // 0.01 s / dt: the apparent-tilt variance is stated per 100 Hz sample
        double k_steady;  // the average's steady gain, dt / tau_s (at most 0.5)
    };

    // One step of the filter proper: the gyro (plus a bridged rotation), the average, the tilt.
    void advance(State& x, const Input& in, const Eigen::Vector3d& extra_rot, double p_add) const {
        x.q_g = renormalised(quat::mul(x.q_g, exp_small(in.w * in.dt + extra_rot)));
        x.p += p_add;
        if (in.use_accel) {
            // The apparent-tilt variance is stated per 100 Hz sample: motion acceleration is not
            // white, so more samples per second carry no more information (gekf's rule).
            const double dev = in.fn - 1.0;
            const double r = (r_ + kf_ * kf_ * std::max(dev * dev, in.f_ms)) * in.r_scale;
            const double kx = x.p / (x.p + r);
            const double k = std::max(in.k_steady, kx);
            x.p *= 1.0 - kx;
            x.acc1 += k * (x.q_g * in.a - x.acc1);
            x.acc2 += k * (x.acc1 - x.acc2);
        }
        // The shortest rotation from m = R(q_a)·ā (length L) to "up" (0, 0, −L):
        // c ∝ (L − m_z, −m_y, m_x, 0), whose squared length is 2L(L − m_z).
        const Eigen::Vector3d m = x.q_a * x.acc2;
        const double len = m.norm();
        const double c2 = 2.0 * len * (len - m.z());
        x.corr.setZero();
        if (c2 > 2e-12 * len * len) {  // 1 − cos of the angle > 1e-12
            const double s = 1.0 / std::sqrt(c2);
            const Eigen::Quaterniond c((len - m.z()) * s, -m.y() * s, m.x() * s, 0.0);
            x.q_a = renormalised(quat::mul(c, x.q_a));
            x.corr = 2.0 * c.vec();
        }
    }

    // exp of a rotation vector for the small angles of one step: the series of cos(θ/2) and
    // sin(θ/2)/θ in θ² to the θ¹⁰ term, exact to double precision for |θ| < 0.5 rad (a step of
    // 0.5 rad is 5000 °/s at 100 Hz); larger angles take quat::exp_rotvec. No sqrt, no libm call:
    // this is the step's longest dependency chain.
    static Eigen::Quaterniond exp_small(const Eigen::Vector3d& v) {
        const double h2 = 0.25 * v.squaredNorm();  // (θ/2)²
        if (h2 > 0.0625) return quat::exp_rotvec(v);
        const double c = 1 - h2 / 2 * (1 - h2 / 12 * (1 - h2 / 30 * (1 - h2 / 56 * (1 - h2 / 90))));
        const double sh = 0.5 * (1 - h2 / 6 * (1 - h2 / 20 * (1 - h2 / 42 * (1 - h2 / 72 * (1 - h2 / 110)))));
        return Eigen::Quaterniond(c, sh * v.x(), sh * v.y(), sh * v.z());
    }

    // A product of two unit quaternions is unit to rounding: one Newton step of 1/|q| keeps it
    // so (error O(ε²)) without a square root.
    static Eigen::Quaterniond renormalised(const Eigen::Quaterniond& q) {
        const double k = 1.5 - 0.5 * q.squaredNorm();
        return Eigen::Quaterniond(k * q.w(), k * q.x(), k * q.y(), k * q.z());
    }

    // The rate is smooth (bounded angular acceleration), so across a spell of t seconds beyond
    // full scale it follows the parabola that leaves full scale with the slope it had on the way
    // in and returns with the slope it has on the way out (s̄ the mean of the two, each from the
    // two samples on its side of the spell): an excess e(τ) = s̄/t·τ(t − τ) over full scale, a
    // missed rotation s̄·t²/6 about the sensor axis, known when the spell has ended (the second
    // sample after it). On BROAD's fast trials at 100 Hz this halves to quarters the error of the
    // missed rotation against taking full scale as the rate (docs/filters.md).
    struct Spell {
        enum { outside, inside, leaving } state = outside;
        double full = 0, sign = 1, slope_in = 0, t_in = 0, first_after = 0, t_first_after = 0;
        double prev1 = 0, prev2 = 0;  // |rate| of the last two samples on this axis, rad/s
        bool abrupt = false;          // entered by a jump its slope does not explain
    };
    struct Bridge {
        int axis;
        double sign, t_in, t, slope;
        double rotation(double t0, double t1) const {  // ∫ e over [t0, t1] of buffer time, rad
            const auto f = [&](double tau) {
                tau = std::clamp(tau, 0.0, t);
                return slope / t * (t * tau * tau / 2 - tau * tau * tau / 3);
            };
            return t > 0 ? f(t1 - t_in) - f(t0 - t_in) : 0.0;
        }
    };

    // Keep the steps from here on (and the state before them) for the replay.
    void begin_buffer() {
        buffering_ = true;
        before_ = x_;
        t_buf_ = 0;
        inputs_.clear();
        p_live_.clear();
        bridges_.clear();
        abrupt_ = false;
    }

    bool any_spell() const {
        for (const Spell& sp : spell_)
            if (sp.state != Spell::outside) return true;
        return false;
    }

    void follow_spells(const Eigen::Vector3d& w_m, std::uint8_t gclip, double t_now, double dt) {
        const Eigen::Vector3d v = b_from_s_.transpose() * w_m;  // sensor axes, rad/s
        for (int j = 0; j < 3; ++j) {
            Spell& sp = spell_[j];
            const double m = std::abs(v(j));
            const bool clipped = gclip & (1u << j);
            if (clipped && sp.state != Spell::inside) {
                if (sp.state == Spell::leaving) bridge_spell(sp, j, sp.first_after, dt);
                sp.state = Spell::inside;
                sp.full = m;
                sp.sign = v(j) >= 0 ? 1.0 : -1.0;
                sp.slope_in = std::max(0.0, (sp.prev1 - sp.prev2) / dt);
                sp.abrupt = abrupt_jump(m - sp.prev1, sp.slope_in, dt);
                sp.t_in = t_now - dt + (sp.slope_in > 0 ? std::min(dt, (m - sp.prev1) / sp.slope_in) : 0.5 * dt);
            } else if (!clipped && sp.state == Spell::inside) {
                sp.state = Spell::leaving;
                sp.first_after = m;
                sp.t_first_after = t_now;
            } else if (!clipped && sp.state == Spell::leaving) {
                bridge_spell(sp, j, m, dt);
            }
            sp.prev2 = sp.prev1;
            sp.prev1 = m;
        }
    }

    void bridge_spell(Spell& sp, int j, double after2, double dt) {
        const double slope_out = std::max(0.0, (sp.first_after - after2) / dt);
        const double t_out =
            sp.t_first_after - (slope_out > 0 ? std::min(dt, (sp.full - sp.first_after) / slope_out) : 0.5 * dt);
        const double t = std::max(0.0, t_out - sp.t_in);
        // At most clip_rate_max_dps beyond full scale at the parabola's top (s̄·t/4).
        const double slope = std::min(0.5 * (sp.slope_in + slope_out), t > 0 ? 4 * e_max_ / t : 0.0);
        bridges_.push_back({j, sp.sign, sp.t_in, t, slope});
        abrupt_ = abrupt_ || sp.abrupt || abrupt_jump(sp.full - sp.first_after, slope_out, dt);
        sp.state = Spell::outside;
    }

    // A smooth rate crosses full scale within a step of its last sample, so the jump to full
    // scale is at most one step of its slope; a jump of more than twice that (and more than
    // 20 °/s) is not a turn the gyro followed but a glitch or a knock, and its bridge is no
    // better than the clipped rate's uncertainty.
    static bool abrupt_jump(double jump, double slope, double dt) {
        return jump > 2.0 * std::max(slope * dt, 20.0 * quat::kRadPerDeg);
    }

    // The spells are over: filter them again from the state before them, with the bridged
    // rotations (rotations about two axes do not commute, so they go in step by step) and an
    // uncertainty of bridge_sigma of each instead of the clipped rate's. Offline (smooth = 1) the
    // replayed attitudes also replace what the spell's samples were given while it lasted
    // (revised()): those took the clipped rate for the rate.
    void replay() {
        State x = before_;
        double t = 0;
        // The buffer ends with the current step, whose age (after it: step_flagged adds dt last)
        // is age_s_ + its dt; t_buf_ is the buffer's length.
        const double age_end_s = inputs_.empty() ? age_s_ : age_s_ + inputs_.back().dt;
        if (revise_) revised_.reserve(inputs_.size());
        for (std::size_t k = 0; k < inputs_.size(); ++k) {
            const Input& in = inputs_[k];
            Eigen::Vector3d extra = Eigen::Vector3d::Zero();
            // A spell entered or left abruptly keeps the clipped rate's uncertainty (abrupt_jump).
            double p_add = abrupt_ ? p_live_[k] : 0.0;
            for (const Bridge& b : bridges_) {
                const double rot = b.rotation(t, t + in.dt);
                extra += b.sign * rot * b_from_s_.col(b.axis);
                p_add += bridge_sigma_ * bridge_sigma_ * rot * (b.slope * b.t * b.t / 6);
            }
            advance(x, in, extra, p_add);
            t += in.dt;
            if (revise_) revised_.push_back({renormalised(quat::mul(x.q_a, x.q_g)), p_trace_of(x.p, age_end_s - (t_buf_ - t))});
        }
        x_ = x;
        buffering_ = false;
        // A spell still open (the replay was forced by its length) goes on in a new buffer.
        for (Spell& sp : spell_) sp.t_in -= t_buf_, sp.t_first_after -= t_buf_;
        if (any_spell()) {
            begin_buffer();
        }
    }

    // The gains that depend on the step only through dt, computed again only when dt moves by
    // more than 1 ppm (a recording's dt is constant but for the last bits of its time stamps,
    // and divisions are the slow part of a step; a gain 1 ppm off changes nothing measurable).
    // The rotation itself always integrates over the exact dt.
    struct StepGains {
        double dt = -1, f_ms = 0, delay_x = 0, r_scale = 0, k_steady = 0, rest_mean = 0, rest_bias = 0;
    };
    const StepGains& gains(double dt) {
        if (std::abs(dt - gains_.dt) > 1e-6 * dt) {
            gains_.dt = dt;
            gains_.f_ms = std::min(1.0, dt / f_window_s_);
            gains_.delay_x = std::clamp(gyro_delay_s_ / dt - 0.5, -1.5, 1.0);
            gains_.r_scale = 0.01 / dt;
            gains_.k_steady = std::min(0.5, dt / tau_s_);
            gains_.rest_mean = std::min(1.0, dt / 0.5);  // the 0.5 s means of rest detection
            gains_.rest_bias = std::min(1.0, dt / bias_tau_);
        }
        return gains_;
    }

    // In motion: a gyro bias error δb turns I, so the average's direction in I turns and the tilt
    // correction undoes it at −R_nb·δb (its horizontal part: a bias about the vertical moves no
    // tilt). The correction rate seen in the body therefore feeds the bias, slowly (an integral
    // term with time constant bias_motion_tau_s: Mahony, Hamel & Pflimlin 2008; VQF's motion bias
    // estimation does the same with a Kalman gain). Not while a clipped spell is buffered, nor at
    // rest, where the rest estimate is better.
    void update_motion_bias() {
        if (!(bias_motion_tau_ > 0)) return;
        const Eigen::Vector3d corr_b = q_nb_.conjugate() * x_.corr;  // rad this step, body
        // Until the sensor has rested once the bias is unknown: the integral is three times faster.
        const double tau = rested_ ? bias_motion_tau_ : bias_motion_tau_ / 3.0;
        // The correction is as noisy as the accelerometer's apparent tilt: weighted by r0 / r.
        const double w_over_tau = r_ / (tau * (r_ + kf_ * kf_ * f_ms_));
        b_ -= w_over_tau * corr_b;  // the correction's rate corr_b/dt, integrated over dt with gain w/tau
        for (int i = 0; i < 3; ++i) b_(i) = std::clamp(b_(i), -bias_max_, bias_max_);
    }

    // Rest: rate and specific force stay within thresholds of their 0.5 s means for rest_s; the
    // bias then follows the mean rate with time constant bias_tau_s.
    void update_rest_bias(const Eigen::Vector3d& a, const Eigen::Vector3d& w_m, double dt, const StepGains& g) {
        const double k = g.rest_mean;
        lp_w_ += k * (w_m - lp_w_);
        lp_a_ += k * (a - lp_a_);
        const bool still = (w_m - lp_w_).squaredNorm() < rest_w_ * rest_w_ && (a - lp_a_).squaredNorm() < rest_a_ * rest_a_ &&
                           lp_w_.squaredNorm() < 9 * rest_w_ * rest_w_;
        rest_for_s_ = still ? rest_for_s_ + dt : 0.0;
        if (rest_for_s_ >= rest_s_ + bias_tau_) rested_ = true;
        if (rest_for_s_ >= rest_s_) {
            b_ += g.rest_bias * (lp_w_ - b_);
            for (int i = 0; i < 3; ++i) b_(i) = std::clamp(b_(i), -bias_max_, bias_max_);
        }
    }

    static constexpr double kMaxReplay_s = 2.0;  // a spell longer than this is replayed in parts

    const double tau_s_, r_, kf_, s_clip_, bridge_sigma_, e_max_, f_window_s_, rest_w_, rest_a_,
        rest_s_, bias_tau_, gyro_delay_s_, p0_, bias_motion_tau_, bias_max_;
    Eigen::Matrix3d b_from_s_ = Eigen::Matrix3d::Identity();
    State x_, before_;
    StepGains gains_;
    const bool revise_;  // smooth = 1: replays revise the spell's estimates (revised())
    const double inv_tau_s_ = 1.0 / tau_s_;
    Eigen::Quaterniond q_nb_ = Eigen::Quaterniond::Identity();  // q_a ⊗ q_g after the last step
    Eigen::Vector3d w_prev_ = Eigen::Vector3d::Zero();
    Eigen::Vector3d b_ = Eigen::Vector3d::Zero(), lp_w_ = Eigen::Vector3d::Zero(), lp_a_ = Eigen::Vector3d::Zero();
    double rest_for_s_ = 0;
    bool rested_ = false;  // the rest estimate has had bias_tau_s to settle
    double f_ms_ = 0;
    double age_s_ = 0;  // since start()
    Spell spell_[3];
    bool buffering_ = false;
    double t_buf_ = 0;
    std::vector<Input> inputs_;
    bool abrupt_ = false;
    std::vector<double> p_live_;  // the clipped rate's uncertainty of each buffered step
    std::vector<Bridge> bridges_;
    std::vector<Estimate> revised_;  // by the last step's replay, if any
};

}  // namespace

FilterInfo robust_info() {
    FilterInfo i;
    i.name = "robust";
    i.description = "gyro strapdown, accelerometer averaged in the gyro frame, clipped-gyro aware (our design)";
    i.params = {
        {"tau_s", 3.0, "accelerometer averaging time in steady state, s (VQF's tauAcc: 3)", 0.01, 1000},
        {"accel_tilt_noise_deg", 5.0, "apparent-tilt noise of one 100 Hz accelerometer sample, deg", 1e-6, 180},
        {"k_f", 3.0, "extra apparent-tilt noise per g of recent | |f| − 1 g |, rad/g (tuned; 1: the bare geometry)"},
        {"clip_rate_sigma_dps", 1000.0, "while the gyro is clipped, the attitude's uncertainty grows this fast, deg/s"},
        {"bridge_sigma", 0.5, "uncertainty of a bridged rotation, as a fraction of it"},
        {"clip_rate_max_dps", 2000.0, "a bridge's top is at most this far beyond full scale, deg/s"},
        {"f_window_s", 0.3, "how long | |f| − 1 g | is remembered in the apparent-tilt noise, s", 0.001, 1000},
        {"rest_gyro_dps", 2.0, "rest: rate within this of its 0.5 s mean, deg/s (VQF: 2)"},
        {"rest_accel_g", 0.05, "rest: specific force within this of its 0.5 s mean, g (VQF: 0.5 m/s²)"},
        {"rest_s", 1.5, "rest: that long, s (VQF: 1.5)", 0.01, 1000},
        {"bias_tau_s", 3.0, "at rest the bias follows the mean rate with this time constant, s", 0.01, 1e6},
        {"smooth", 1.0, "1: also run backward over the recording and combine (offline); 0: the forward pass alone, as on a device", 0, 1, true},
        {"p0_deg", 1.0, "uncertainty of the start attitude (the first sample's tilt), deg", 0, 180},
        {"gyro_delay_s", 0.004, "the gyro's samples lag the accelerometer's by this much (its filter's group delay), s", -0.1, 0.1},
        {"bias_motion_tau_s", 30.0, "in motion the bias takes up the tilt correction's rate with this time constant, s (0: off)"},
        {"bias_max_dps", 10.0, "bias estimates are clamped to ±this, deg/s"},
    };
    i.has_p_trace = true;
    i.make = [](const ParamValues& p) { return std::make_unique<Robust>(p); };
    // The backward pass runs time in reverse: the gyro's lag becomes a lead.
    i.make_backward = [](const ParamValues& p) -> std::unique_ptr<Filter> {
        if (p("smooth") == 0) return nullptr;
        ParamValues b = p;
        b.all["gyro_delay_s"] = -p("gyro_delay_s");
        return std::make_unique<Robust>(b);
    };
    i.smooth_floor = std::pow(1.0 * quat::kRadPerDeg, 2);
    return i;
}

}  // namespace emu::host::filters
