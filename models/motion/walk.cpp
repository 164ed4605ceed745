// walk: level walking at a cadence and step length, seen by a logger on the waist (lower
// trunk), the wrist or the ankle (distal shank).
//
// Notes
// - Steady gait with a smooth start and stop (speed and every oscillation ramp in over two
//   steps, or a quarter of the segment if shorter): gait initiation and termination are not
//   modelled step by step. Walking starts from upright; put get_up or sit_to_stand before it.
// - Waist: the centre of mass is a sinusoid at step frequency vertically (lowest at heel
//   strike) and at stride frequency laterally (towards the stance leg), amplitudes from
//   Orendurff et al. 2004 interpolated in speed; the forward speed oscillates at step
//   frequency. Each heel strike adds a short shock: a Gaussian dip of position (a "Mexican
//   hat" in acceleration) sized so the vertical acceleration peaks kWaistPeak_g above
//   gravity; its integral is zero, so it changes no velocity or mean position. Pelvic
//   obliquity, rotation and tilt after Perry & Burnfield 2010 (roll +-3, yaw +-4 at stride
//   frequency, pitch +-1.5 deg at step frequency).
// - Wrist: trunk translation (heel-strike shocks halved: assumed attenuation through shoulder
//   and arm) plus a straight arm pendulum from the shoulder, length kArm_m, swinging
//   opposite to the ipsilateral leg. The wrist segment's attitude is identity when the arm
//   hangs still. Elbow flexion is folded into a mean forward inclination.
// - Ankle: the shank angle follows a periodic spline through typical sagittal shank angles
//   (stance 60 % of the stride); the ankle stays put during stance, swings one stride forward
//   from heel-off to heel strike and lifts kAnkleLift_m; a sharp heel-strike shock of
//   kAnklePeak_g. No foot roll-over, no ankle abduction.
#include <algorithm>
#include <cmath>

#include "models/motion/segment.hpp"

namespace emu::motion {

namespace {

constexpr double g0 = kStandardGravity;

// Vertical and mediolateral peak-to-peak centre-of-mass excursion against walking speed:
// Orendurff et al., J Rehabil Res Dev 41(6A) 2004: vertical 2.7 cm at 0.7 m/s to 4.8 cm at
// 1.6 m/s; mediolateral 6.9 cm to 3.8 cm. Interpolated linearly, clamped outside.
double lerp_speed(double v, double at07, double at16) {
    const double u = std::clamp((v - 0.7) / 0.9, 0.0, 1.0);
    return at07 + u * (at16 - at07);
}
// Lower-trunk vertical acceleration peaks about 0.5-1 g above gravity just after heel strike
// at comfortable speed (Zijlstra & Hof, Gait Posture 18 2003; Moe-Nilssen, Clin Biomech 13
// 1998): 0.75 g assumed, independent of speed.
constexpr double kWaistPeak_g = 0.75;
// Antero-posterior trunk acceleration: about +-0.2 g at step frequency, with a braking shock at
// heel strike of similar size (same sources; assumed values in their range).
constexpr double kWaistAp_g = 0.2, kWaistApShock_g = 0.2;
constexpr double kWaistShockSigma_s = 0.020;  // heel-strike transient at L3-L5 ~40 ms wide (assumed)
constexpr double kWaistRoll_deg = 3, kWaistYaw_deg = 4, kWaistPitch_deg = 1.5;  // Perry & Burnfield 2010
constexpr double kWristShockTransmission = 0.5;  // assumed
// Shoulder to wrist, straight arm: upper arm 0.186 H + forearm 0.146 H (Winter, Biomechanics
// and Motor Control of Human Movement, 4th ed. 2009, Table 4.1) for H = 1.70 m.
constexpr double kArm_m = 0.56;
// Arm swing: about +-18 deg at 1.2 m/s, growing with speed (Collins et al., Proc R Soc B 2009;
// Meyns et al. 2013 review); forearm inclined forward by 8 deg on average (elbow flexion).
constexpr double kArmSwing_deg = 18, kArmMean_deg = 8, kArmRefSpeed = 1.2;
// Tibial (distal shank) acceleration at heel strike in walking: 2-4 g (Lafortune et al.,
// J Biomech 1996); 3 g assumed, ~16 ms wide.
constexpr double kAnklePeak_g = 3.0, kAnkleShockSigma_s = 0.008;
constexpr double kAnkleLift_m = 0.12;  // ankle marker lift in early swing (Winter 1992 foot trajectory; assumed)
constexpr double kStance = 0.6;        // stance fraction of the stride (Perry & Burnfield 2010)
constexpr double kRefStep_m = 0.65;    // shank angles below are for this step length

// Sagittal shank angle, deg, against stride phase from ipsilateral heel strike (distal end
// forward positive = pitch up): heel strike ~+20, toe off (60 %) ~-45, terminal swing ~+25.
// Shape after Perry & Burnfield 2010 (thigh and knee angles combined); assumed.
const std::vector<double> kShankPhase{0, 0.15, 0.35, 0.5, 0.62, 0.75, 0.88, 1.0};
const std::vector<double> kShankDeg{20, 8, -8, -22, -45, -15, 25, 20};

// Sum of Gaussian position dips -depth exp(-(t - t_k)^2 / 2 s^2) at t_k = t0 + k period: the
// acceleration peaks depth / s^2 at each t_k.
J shocks(J t, double t0, double period, double sigma, double depth) {
    J sum = 0.0;
    const double reach = 6 * sigma;
    const long k0 = static_cast<long>(std::ceil((t.v - reach - t0) / period));
    const long k1 = static_cast<long>(std::floor((t.v + reach - t0) / period));
    for (long k = k0; k <= k1; ++k) {
        const J dt = t - (t0 + k * period);
        sum -= depth * exp(-(dt * dt) / (2 * sigma * sigma));
    }
    return sum;
}

J frac(J x) { return {x.v - std::floor(x.v), x.d, x.dd}; }

class Walk : public Segment {
public:
    Walk(const Params& p, const Context& c) : q0_(c.q0), p0_(c.p0) {
        duration_s = p.num("duration_s");
        cadence_ = p.num("cadence_spm");
        step_ = p.num("step_length_m");
        placement_ = p.word("placement");
        ankle_ = placement_ == "ankle";
        wrist_ = placement_ == "wrist";
        waist_ = placement_ == "waist";
        // At the waist the side changes nothing: refused, not ignored (issue #10, as fall's side).
        if (p.has("side") && placement_ == "waist") p.fail("side", "side applies to placement wrist or ankle only");
        side_ = p.word("side") == "right" ? 1 : -1;
        heading_ = p.opt("heading_deg") ? *p.opt("heading_deg") * kDeg : heading_of(c.q0);
        f_step_ = cadence_ / 60;
        T_step_ = 1 / f_step_;
        w_step_ = 2 * M_PI * f_step_;
        speed_ = step_ * f_step_;
        ramp_ = std::min(2 * T_step_, duration_s / 4);
        vert_amp_ = 0.5 * 0.01 * lerp_speed(speed_, 2.7, 4.8);
        ml_amp_ = 0.5 * 0.01 * lerp_speed(speed_, 6.9, 3.8);
        const double com_peak = vert_amp_ * w_step_ * w_step_;  // m/s^2 at heel strike
        shock_v_ = std::max(0.1 * g0, kWaistPeak_g * g0 - com_peak);
        shank_ = CubicSpline(kShankPhase, kShankDeg, true);
        shank_scale_ = std::clamp(step_ / kRefStep_m, 0.5, 1.6);
    }

    // Expected peak upward acceleration at heel strike in steady gait, g (for tests/docs).
    double heel_strike_peak_g() const {
        if (placement_ == "ankle") return kAnklePeak_g;
        return (vert_amp_ * w_step_ * w_step_ + shock_v_ * (placement_ == "wrist" ? kWristShockTransmission : 1)) / g0;
    }

    PoseJ at(J t) const override {
        const double T = duration_s;
        const J e = window(t, T, ramp_), E = window_integral(t, T, ramp_);
        const Eigen::Matrix3d rh = Eigen::AngleAxisd(heading_, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        const J th = w_step_ * t, ths = 0.5 * th;  // step and stride phase, rad; left heel strike at 0
        if (ankle_) return ankle(t, e, E, rh);
        // Trunk translation in the heading frame (x forward, y right, z down).
        const double sv = kWaistShockSigma_s;
        const double tr = wrist_ ? kWristShockTransmission : 1.0;
        J up = -vert_amp_ * cos(th) + shocks(t, 0, T_step_, sv, tr * shock_v_ * sv * sv);
        J fwd = (kWaistAp_g * g0 / (w_step_ * w_step_)) * sin(th) - shocks(t, 0, T_step_, sv, tr * kWaistApShock_g * g0 * sv * sv);
        J lat = -ml_amp_ * sin(ths);
        JV d{speed_ * E + e * fwd, e * lat, -(e * up)};
        if (waist_) return {waist_attitude(e, th, ths), JV::constant(p0_) + rh * d};
        // Wrist: arm pendulum, opposite to the ipsilateral leg (left arm furthest back at left heel strike).
        const J beta = arm_angle(e, ths);
        const JV arm{kArm_m * sin(beta), 0.0, kArm_m * (cos(beta) - 1.0)};
        return {wrist_attitude(e, ths, beta), JV::constant(p0_) + rh * (d + arm)};
    }

    // The attitude alone, as at() computes it (the same operations, so the same doubles): the
    // gyro samples it at 1 kHz and needs no position.
    JQ attitude(J t) const override {
        const J e = window(t, duration_s, ramp_);
        const J th = w_step_ * t, ths = 0.5 * th;
        if (ankle_) return ankle_attitude(e, ankle_phase(t));
        if (waist_) return waist_attitude(e, th, ths);
        return wrist_attitude(e, ths, arm_angle(e, ths));
    }

private:
    J yaw(J e, J ths) const { return e * (kWaistYaw_deg * kDeg) * cos(ths); }
    JQ waist_attitude(J e, J th, J ths) const {
        const J roll = e * (kWaistRoll_deg * kDeg) * sin(ths);
        const J pitch = e * (kWaistPitch_deg * kDeg) * sin(th);
        return rot_z(heading_ + yaw(e, ths)) * rot_y(pitch) * rot_x(roll);
    }
    J arm_angle(J e, J ths) const {
        const double swing = kArmSwing_deg * std::clamp(speed_ / kArmRefSpeed, 0.5, 1.5);
        return e * (kDeg * (kArmMean_deg + side_ * swing * cos(ths)));
    }
    JQ wrist_attitude(J e, J ths, J beta) const { return rot_z(heading_ + yaw(e, ths)) * rot_y(beta); }
    // Stride phase of this ankle, 0 at its heel strike (the right strikes half a stride after the left).
    double ankle_offset() const { return side_ > 0 ? 0.5 : 0.0; }
    J ankle_phase(J t) const { return frac(0.5 * f_step_ * t - ankle_offset()); }
    JQ ankle_attitude(J e, J phi) const {
        const J gamma = e * (shank_scale_ * kDeg) * shank_(phi);
        return rot_z(heading_) * rot_y(gamma);
    }

    PoseJ ankle(J t, J e, J E, const Eigen::Matrix3d& rh) const {
        const double off = ankle_offset();
        const double f_stride = 0.5 * f_step_, stride = 2 * step_;
        const J phi = ankle_phase(t);
        // Forward: still in stance until heel-off (at 0.5), one stride on by heel strike.
        const J h = phi.v < 0.5 ? J(0.0) : smoothstep((phi - 0.5) / 0.5);
        const J fwd = speed_ * E + e * (stride * (h - phi));
        const J lift = kAnkleLift_m * bump((phi - 0.5) / (1 - 0.5), 0.4);
        const double sa = kAnkleShockSigma_s;
        const J up = e * (lift + shocks(t, off / f_stride, 1 / f_stride, sa, kAnklePeak_g * g0 * sa * sa));
        const JV d{fwd, 0.0, -up};
        return {ankle_attitude(e, phi), JV::constant(p0_) + rh * d};
    }

    Eigen::Quaterniond q0_;
    Eigen::Vector3d p0_;
    double cadence_ = 0, step_ = 0, heading_ = 0, f_step_ = 0, T_step_ = 0, w_step_ = 0, speed_ = 0, ramp_ = 0;
    double vert_amp_ = 0, ml_amp_ = 0, shock_v_ = 0, shank_scale_ = 1;
    int side_ = -1;
    std::string placement_;
    // placement_ as flags: at() runs for every sensor sample (a string compare each time was
    // 1 % of a walk run's host instructions).
    bool ankle_ = false, wrist_ = false, waist_ = false;
    CubicSpline shank_;
};

}  // namespace

std::vector<PrimitiveDef> walk_primitives() {
    return {{"walk",
             "level walking with trunk sway, heel-strike shocks, arm swing (wrist) or shank swing (ankle)",
             {{"duration_s", "number", "", 0, 30 * 24 * 3600.0, true, "segment length, s", {}},
              {"cadence_spm", "number", "105", 60, 140, false, "steps per minute (both feet)", {}},
              {"step_length_m", "number", "0.65", 0.2, 1.2, false, "step length, m; speed = step_length_m cadence_spm / 60", {}},
              {"placement", "word", "waist", 0, 0, false, "where the logger is worn", {"waist", "wrist", "ankle"}},
              {"side", "word", "left", 0, 0, false, "which wrist or ankle", {"left", "right"}},
              {"heading_deg", "number", "current", -360, 360, false,
               "walking direction, deg from north towards east (default: the current heading)", {}}},
             [](const Params& p, const Context& c) -> std::unique_ptr<Segment> { return std::make_unique<Walk>(p, c); }}};
}

}  // namespace emu::motion
