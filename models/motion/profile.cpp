// A motion profile: segments in order, each blended in from the one before over a short
// window, sampled as the State of the sensor point (docs/conventions.md).
//
// Notes
// - Transition: where a segment does not start in the pose, rates and accelerations the one
//   before ends in (a new static attitude, breathing, a replay), over its first min(1 s, half
//   its duration) position is interpolated and attitude nlerp-ed from the previous segment (continued past its end) to
//   the new one with a quintic smoothstep weight, so p, v, a, q, omega, alpha stay continuous
//   (C2). 1 s is an assumption: long enough that re-orienting a static board by 90 deg peaks
//   at about 170 deg/s (inside the gyro's 250 deg/s), short enough not to eat short segments.
// - The profile starts at rest: a first segment that starts moving is blended in from its own
//   t = 0 pose held still. Before 0 the pose at 0 is held; after the end the last segment
//   continues (a held pose for all but sleep's breathing and replay's hold).
// - The lever arm is rigid: p_sensor = p_origin + R r, differentiated on jets, which is
//   a_origin + R (alpha x r + omega x (omega x r)).
// - Temperature: 25 C throughout (no thermal model of the logger on the body).
#include <algorithm>

#include "models/motion/segment.hpp"

namespace emu::motion {

namespace {

constexpr double kBlend_s = 1.0;  // assumed; see Notes
constexpr double kTemperature_c = 25.0;  // assumed room temperature; no thermal model

const std::vector<PrimitiveDef>& registry() {
    static const std::vector<PrimitiveDef> r = [] {
        std::vector<PrimitiveDef> all;
        for (auto f : {basic_primitives, walk_primitives, posture_primitives, fall_primitives, sleep_primitives,
                       replay_primitives})
            for (auto& d : f()) all.push_back(std::move(d));
        return all;
    }();
    return r;
}

bool same_jet(const PoseJ& a, const PoseJ& b) {
    constexpr double tol = 1e-9;
    const double sign = a.q.val().dot(b.q.val()) < 0 ? -1 : 1;
    const auto close4 = [&](const Eigen::Quaterniond& x, const Eigen::Quaterniond& y) {
        return (x.coeffs() - sign * y.coeffs()).norm() < tol;
    };
    return close4(a.q.val(), b.q.val()) && close4(a.q.d1(), b.q.d1()) && close4(a.q.d2(), b.q.d2()) &&
           (a.p.val() - b.p.val()).norm() < tol && (a.p.d1() - b.p.d1()).norm() < tol &&
           (a.p.d2() - b.p.d2()).norm() < tol;
}

class Profile : public Trajectory {
public:
    struct Item {
        std::unique_ptr<Segment> seg;
        double start = 0, blend = 0;
    };
    Profile(std::vector<Item> items, const Mount& mount) : items_(std::move(items)), lever_(mount.lever_arm_b_m) {
        for (const auto& it : items_) total_ = std::max(total_, it.start + it.seg->duration_s);
    }

    double duration_s() const override { return total_; }

    State at(double t_s) const override {
        State s;
        s.temperature_c = kTemperature_c;
        if (items_.empty()) return s;
        PoseJ pose = pose_at(t_s);
        const JV ps = pose.p + rotate(pose.q, JV::constant(lever_));
        const Eigen::Quaterniond q = pose.q.val();
        const Eigen::Quaterniond qc = q.conjugate();
        const Eigen::Quaterniond w = qc * pose.q.d1();
        const Eigen::Quaterniond a = qc * pose.q.d2();
        s.q_nb = q;
        s.omega_b_dps = 2 * w.vec() / kDeg;
        s.alpha_b_dps2 = 2 * a.vec() / kDeg;
        s.p_n_m = ps.val();
        s.v_n_mps = ps.d1();
        s.a_n_mps2 = ps.d2();
        const Eigen::Vector3d g(0, 0, kStandardGravity);
        s.f_b_g = q.toRotationMatrix().transpose() * (s.a_n_mps2 - g) / kStandardGravity;
        return s;
    }

    // at(t_s).omega_b_dps from the attitude alone, with at()'s operations.
    Eigen::Vector3d omega_b_dps(double t_s) const override {
        if (items_.empty()) return Eigen::Vector3d::Zero();
        const JQ qj = attitude_at(t_s);
        const Eigen::Quaterniond w = qj.val().conjugate() * qj.d1();
        return 2 * w.vec() / kDeg;
    }
    double temperature_c(double) const override { return kTemperature_c; }

private:
    PoseJ pose_at(double t) const {
        if (t < 0) return items_.front().seg->at(J(0.0, 0.0, 0.0));  // held: no derivatives
        std::size_t k = 0;
        while (k + 1 < items_.size() && items_[k + 1].start <= t) ++k;  // few segments: linear is fine
        const Item& it = items_[k];
        const J tau(t - it.start, 1.0, 0.0);
        PoseJ b = it.seg->at(tau);
        if (it.blend <= 0 || tau.v >= it.blend) return b;
        const PoseJ a = k == 0 ? it.seg->at(J(0.0, 0.0, 0.0)) : items_[k - 1].seg->at(J(t - items_[k - 1].start, 1.0, 0.0));
        const J s = smoothstep(tau / it.blend);
        return {nlerp(a.q, b.q, s), a.p + s * (b.p - a.p)};
    }

    // pose_at(t).q, each segment asked for its attitude only.
    JQ attitude_at(double t) const {
        if (t < 0) return items_.front().seg->attitude(J(0.0, 0.0, 0.0));
        std::size_t k = 0;
        while (k + 1 < items_.size() && items_[k + 1].start <= t) ++k;
        const Item& it = items_[k];
        const J tau(t - it.start, 1.0, 0.0);
        JQ b = it.seg->attitude(tau);
        if (it.blend <= 0 || tau.v >= it.blend) return b;
        const JQ a = k == 0 ? it.seg->attitude(J(0.0, 0.0, 0.0))
                            : items_[k - 1].seg->attitude(J(t - items_[k - 1].start, 1.0, 0.0));
        return nlerp(a, b, smoothstep(tau / it.blend));
    }

    std::vector<Item> items_;
    Eigen::Vector3d lever_;
    double total_ = 0;
};

}  // namespace

const std::vector<PrimitiveInfo>& primitives() {
    static const std::vector<PrimitiveInfo> table = [] {
        std::vector<PrimitiveInfo> out;
        for (const auto& d : registry()) {
            PrimitiveInfo pi{d.type, d.meaning, {}};
            for (const auto& p : d.params)
                pi.params.push_back({p.key, p.kind, p.def, p.meaning + "; " + range_text(p), p.choices});
            out.push_back(std::move(pi));
        }
        return out;
    }();
    return table;
}

std::unique_ptr<Trajectory> make_profile(const std::vector<SegmentSpec>& segments, const Mount& mount,
                                         std::uint64_t seed, const std::string& base_dir) {
    std::vector<Profile::Item> items;
    Context ctx;
    ctx.mount = mount;
    ctx.seed = seed;
    ctx.base_dir = base_dir;
    double t = 0;
    for (std::size_t i = 0; i < segments.size(); ++i) {
        const SegmentSpec& spec = segments[i];
        auto def = std::find_if(registry().begin(), registry().end(), [&](const PrimitiveDef& d) { return d.type == spec.type; });
        if (def == registry().end()) {
            std::string names;
            for (const auto& d : registry()) names += (names.empty() ? "" : ", ") + d.type;
            throw MotionError("", "unknown motion type '" + spec.type + "'; valid types: " + names);
        }
        Params params(*def, spec);
        ctx.index = static_cast<int>(i);
        Profile::Item item;
        item.seg = def->make(params, ctx);
        item.start = t;
        // Blend only where the joint would not be C2 by itself: a different pose, or motion on
        // either side (a blend towards a pose that is already there would slow the new motion).
        const PoseJ b0 = item.seg->at(J(0.0, 1.0, 0.0));
        const PoseJ a1 = items.empty() ? item.seg->at(J(0.0, 0.0, 0.0))
                                       : items.back().seg->at(J(items.back().seg->duration_s, 1.0, 0.0));
        if (!same_jet(a1, b0)) item.blend = std::min(kBlend_s, 0.5 * item.seg->duration_s);
        t += item.seg->duration_s;
        const PoseJ end = item.seg->at(J(item.seg->duration_s, 0.0, 0.0));
        ctx.q0 = end.q.val().normalized();
        ctx.p0 = end.p.val();
        items.push_back(std::move(item));
    }
    return std::make_unique<Profile>(std::move(items), mount);
}

}  // namespace emu::motion
