#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <stdexcept>

#include <fmt/format.h>

#include "tools/host/filters/all.hpp"
#include "tools/host/quat.hpp"

namespace emu::host {

void FilterParams::set(const std::string& text) {
    const std::size_t eq = text.find('=');
    if (eq == std::string::npos || eq == 0)
        throw std::invalid_argument(fmt::format("--param '{}': expected name=value, e.g. beta=0.05", text));
    const std::string name = text.substr(0, eq), value = text.substr(eq + 1);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || errno != 0 || !std::isfinite(v))
        throw std::invalid_argument(fmt::format("--param '{}': '{}' is not a finite number", text, value));
    values[name] = v;
}

std::string ParamSpec::refuses(double v) const {
    if (!(v >= min_value && v <= max_value))
        return fmt::format("out of range: expected {}{} to {} ({})", whole ? "a whole number " : "", min_value, max_value, meaning);
    if (whole && v != std::floor(v)) return fmt::format("not a whole number ({})", meaning);
    return "";
}

double ParamValues::operator()(const std::string& name) const {
    const auto it = all.find(name);
    if (it == all.end()) throw std::logic_error("filter parameter '" + name + "' is not declared");
    return it->second;
}

const std::vector<FilterInfo>& filter_registry() {
    static const std::vector<FilterInfo> r = {filters::seed_ekf_info(),      filters::gekf_info(),          filters::robust_info(),
                                              filters::gyro_info(),          filters::accel_info(),
                                              filters::complementary_info(), filters::madgwick_info(),
                                              filters::mahony_info()};
    return r;
}

const FilterInfo& find_filter(const std::string& name) {
    std::string names;
    for (const auto& f : filter_registry()) {
        if (f.name == name) return f;
        names += (names.empty() ? "" : ", ") + f.name;
    }
    throw std::invalid_argument(fmt::format("unknown filter '{}' (filters: {})", name, names));
}

ParamValues resolve_params(const FilterInfo& info, const FilterParams& given) {
    ParamValues v;
    for (const auto& p : info.params) v.all[p.name] = p.default_value;
    for (const auto& [name, value] : given.values) {
        if (!v.all.count(name)) {
            std::string names;
            for (const auto& p : info.params) names += (names.empty() ? "" : ", ") + p.name;
            throw std::invalid_argument(fmt::format("filter '{}' has no parameter '{}' (parameters: {})", info.name,
                                                    name, names.empty() ? "none" : names));
        }
        const auto spec = std::find_if(info.params.begin(), info.params.end(), [&name = name](const ParamSpec& ps) { return ps.name == name; });
        if (const std::string why = spec->refuses(value); !why.empty())
            throw std::invalid_argument(fmt::format("filter '{}': parameter {} = {} is {}", info.name, name, value, why));
        v.all[name] = value;
    }
    return v;
}

FilterParams without_gyro_delay(const std::string& filter, FilterParams given) {
    for (const auto& spec : find_filter(filter).params)
        if (spec.name == "gyro_delay_s" && !given.values.count(spec.name)) given.values[spec.name] = 0.0;
    return given;
}

namespace {

// A sample whose specific force can be gravity (0.5 g < |f| < 1.5 g): where a filter may start.
bool gravity_like(const ImuSample& s) { return s.accel_g.norm() > 0.5 && s.accel_g.norm() < 1.5; }

// The backward pass of a smoother (FilterInfo::make_backward) and its combination with the
// forward estimates in `out`: the gravity direction is the weighted mean of the two (weights
// 1/(p + floor)), the heading the forward pass's (the backward pass has its own, arbitrary).
void smooth_backward(const FilterInfo& info, const ParamValues& pv, const std::vector<ImuSample>& samples,
                     const Eigen::Matrix3d& b_from_s, double rate_hz, std::vector<OrientationSample>& out) {
    std::unique_ptr<Filter> f = info.make_backward(pv);
    if (!f) return;  // the filter's parameters asked for the forward pass alone
    f->set_sensor_axes(b_from_s);
    const std::size_t n = samples.size();
    std::size_t k1 = n - 1;
    while (k1 > 0 && !gravity_like(samples[k1])) --k1;
    const auto accel_b = [&](const ImuSample& s) -> Eigen::Vector3d { return b_from_s * s.accel_g; };
    const auto gyro_back = [&](const ImuSample& s) -> Eigen::Vector3d {
        return -(b_from_s * (s.gyro_dps * quat::kRadPerDeg));
    };
    const double floor = info.smooth_floor;
    // Sample i's backward estimate b combined with out[i].
    const auto combine = [&](std::size_t i, const Filter::Estimate& b) {
        OrientationSample& o = out[i];
        const double pf = std::isfinite(o.p_trace) ? o.p_trace : 0.0, pb = b.p_trace;
        // Weights 1/(p + floor), scaled by both denominators: one division per sample.
        const double vf = pf + floor, vb = pb + floor;
        const Eigen::Vector3d df = quat::down_in_body(o.q_nb), db = quat::down_in_body(b.q_nb);
        const Eigen::Vector3d u = vb * df + vf * db;  // along the combined direction d
        // q = q_f ⊗ δ with δ the shortest rotation taking d to d_f, so that down_in_body(q) = d:
        // δ ∝ (1 + d·d_f, d × d_f), here times |u| (one square root less than FromTwoVectors).
        Eigen::Quaterniond delta;
        delta.w() = u.norm() + u.dot(df);
        delta.vec() = u.cross(df);
        const double n2 = delta.squaredNorm();
        if (n2 > 1e-20 * u.squaredNorm())
            delta.coeffs() *= 1.0 / std::sqrt(n2);
        else  // d opposite d_f: any half turn about an axis normal to both
            delta = Eigen::Quaterniond::FromTwoVectors(u, df);
        o.q_nb = quat::mul(o.q_nb, delta).normalized();
        o.p_trace = vf * vb / (vf + vb) - floor;  // 1 / (1/vf + 1/vb) − floor
    };
    // A step may revise the estimates of the last samples (Filter::revised) while they are
    // revisable(): those wait in `pending` (sample i first, then i+1, ...); the rest are
    // combined at once, so the pass holds a spell's samples, not the recording's.
    std::deque<Filter::Estimate> pending;
    for (std::size_t i = n; i-- > 0;) {
        const ImuSample& s = samples[i];
        if (i == n - 1)
            f->start(accel_b(samples[k1]), gyro_back(samples[k1]));
        else if (i < k1)
            f->step_flagged(accel_b(s), gyro_back(s), rate_hz > 0 ? 1.0 / rate_hz : samples[i + 1].t_s - s.t_s,
                            s.accel_clipped, s.gyro_clipped);
        pending.push_front({f->q_nb(), f->p_trace()});
        const std::vector<Filter::Estimate>& rev = f->revised();
        if (rev.size() > pending.size())
            throw std::logic_error("fuse: filter " + info.name + " revised an estimate it had not kept revisable");
        for (std::size_t j = 0; j < rev.size(); ++j) pending[j] = rev[rev.size() - 1 - j];
        for (const std::size_t keep = f->revisable(); pending.size() > keep;) {
            combine(i + pending.size() - 1, pending.back());
            pending.pop_back();
        }
    }
    for (std::size_t j = pending.size(); j-- > 0;) combine(j, pending[j]);  // pending[j] is sample j now (i = 0)
}

// fuse's forward pass: each estimate to `emit`, in order; a filter's revisions of estimates
// already emitted to `revise(rev, k)` (rev.back() is sample k's).
template <typename Emit, typename Revise>
void forward_pass(const FilterInfo& info, const ParamValues& pv, const ImuSeries& series, double rate_hz,
                  const Eigen::Matrix3d& b_from_s, Emit&& emit, Revise&& revise) {
    std::unique_ptr<Filter> f = info.make(pv);
    f->set_sensor_axes(b_from_s);
    // Every filter starts from the accelerometer's tilt, so it starts at the first sample that
    // can be gravity (0.5 g < |f| < 1.5 g): with the aux jumper the first accelerometer record
    // is all zeros (docs/formats.md: the aux data lag one sample), and a start from it takes
    // the slower filters seconds to forget. Samples before it get the start attitude.
    const auto& samples = series.samples;
    const auto it = std::find_if(samples.begin(), samples.end(), gravity_like);
    const std::size_t k0 = it == samples.end() ? 0 : static_cast<std::size_t>(it - samples.begin());
    const auto accel_b = [&](const ImuSample& s) -> Eigen::Vector3d { return b_from_s * s.accel_g; };
    const auto gyro_b = [&](const ImuSample& s) -> Eigen::Vector3d { return b_from_s * (s.gyro_dps * quat::kRadPerDeg); };
    for (std::size_t k = 0; k < samples.size(); ++k) {
        const ImuSample& s = samples[k];
        if (!std::isfinite(s.t_s) || !s.accel_g.allFinite() || !s.gyro_dps.allFinite())
            throw std::invalid_argument(fmt::format("fuse: sample {} (t_s={}) has a value that is not a finite number",
                                                    k + 1, s.t_s));
        if (k > 0 && !(s.t_s > samples[k - 1].t_s))
            throw std::invalid_argument(fmt::format("fuse: sample {}: t_s={} does not increase (previous {})", k + 1,
                                                    s.t_s, samples[k - 1].t_s));
        if (k == 0)
            f->start(accel_b(samples[k0]), gyro_b(samples[k0]));
        else if (k > k0)  // samples before the start sample hold the start attitude
            f->step_flagged(accel_b(s), gyro_b(s), rate_hz > 0 ? 1.0 / rate_hz : s.t_s - samples[k - 1].t_s,
                            s.accel_clipped, s.gyro_clipped);
        emit(OrientationSample{s.t_s, f->q_nb(), f->p_trace()});
        // A revision replaces estimates already emitted (Filter::revised): the last ones, the
        // current sample's included.
        if (const std::vector<Filter::Estimate>& rev = f->revised(); !rev.empty()) revise(rev, k);
    }
}

// fuse's checks before the first sample; the filter's entry and its parameters.
const FilterInfo& checked_filter(const ImuSeries& series, const std::string& filter, const FilterParams& params,
                                 double rate_hz, ParamValues& pv) {
    const FilterInfo& info = find_filter(filter);
    pv = resolve_params(info, params);
    if (series.samples.empty()) throw std::invalid_argument("fuse: no samples");
    if (rate_hz < 0 || !std::isfinite(rate_hz))
        throw std::invalid_argument(fmt::format("fuse: rate {} Hz; expected > 0 (or 0: use t_s)", rate_hz));
    return info;
}

// fuse() once its filter and parameters are checked.
std::vector<OrientationSample> fuse_checked(const FilterInfo& info, const ParamValues& pv, const ImuSeries& series,
                                            const Mount& mount, double rate_hz) {
    const Eigen::Matrix3d b_from_s = mount.body_from_sensor();
    std::vector<OrientationSample> out;
    out.reserve(series.samples.size());
    forward_pass(
        info, pv, series, rate_hz, b_from_s, [&out](const OrientationSample& e) { out.push_back(e); },
        [&out](const std::vector<Filter::Estimate>& rev, std::size_t k) {
            for (std::size_t j = 0; j < rev.size() && j <= k; ++j) {
                OrientationSample& o = out[k - j];
                o.q_nb = rev[rev.size() - 1 - j].q_nb;
                o.p_trace = rev[rev.size() - 1 - j].p_trace;
            }
        });
    if (info.make_backward) smooth_backward(info, pv, series.samples, b_from_s, rate_hz, out);
    return out;
}

}  // namespace

std::vector<OrientationSample> fuse(const ImuSeries& series, const std::string& filter, const FilterParams& params,
                                    const Mount& mount, double rate_hz) {
    ParamValues pv;
    const FilterInfo& info = checked_filter(series, filter, params, rate_hz, pv);
    return fuse_checked(info, pv, series, mount, rate_hz);
}

void fuse_each(const ImuSeries& series, const std::string& filter, const FilterParams& params, const Mount& mount,
               const std::function<void(const OrientationSample&)>& each, double rate_hz) {
    ParamValues pv;
    const FilterInfo& info = checked_filter(series, filter, params, rate_hz, pv);
    if (info.make_backward) {  // a smoother: every forward estimate first
        for (const auto& e : fuse_checked(info, pv, series, mount, rate_hz)) each(e);
        return;
    }
    const Eigen::Matrix3d b_from_s = mount.body_from_sensor();
    // Only a smoother revises (robust, offline; it went through fuse() above): an estimate
    // handed out cannot be taken back.
    forward_pass(info, pv, series, rate_hz, b_from_s, each, [&info](const std::vector<Filter::Estimate>&, std::size_t) {
        throw std::logic_error("fuse_each: filter " + info.name + " revised an estimate already handed out");
    });
}

}  // namespace emu::host
