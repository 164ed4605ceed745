// Orientation filters of the PC side and their registry (`emu fuse --list`).
//
// Every filter sees the samples in the body frame B (FRD): the caller maps sensor axes S to B
// with the mount (mount.hpp), so a filter never knows about the board. Accelerometer in g as
// specific force (at rest f_B = (0, 0, −1) g), gyro in rad/s. A filter estimates q_nb (body →
// NED, docs/conventions.md); gravity is along +z_N.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tools/host/filters/mount.hpp"
#include "tools/host/imu_series.hpp"
#include "tools/host/orientation.hpp"

namespace emu::host {

class Filter {
public:
    virtual ~Filter() = default;
    // The first sample: set the initial state (every filter starts from its tilt).
    virtual void start(const Eigen::Vector3d& accel_b_g, const Eigen::Vector3d& gyro_b_rps) = 0;
    // Each later sample, dt_s after the previous one.
    virtual void step(const Eigen::Vector3d& accel_b_g, const Eigen::Vector3d& gyro_b_rps, double dt_s) = 0;
    // Called once before start(): the body-frame direction of each sensor axis (column i =
    // sensor axis i in B), so that a filter can tell which body direction a clipped sensor axis
    // is. Filters that ignore clipping ignore it.
    virtual void set_sensor_axes(const Eigen::Matrix3d& body_from_sensor) { (void)body_from_sensor; }
    // A later sample with its clipping flags (ImuSample::accel_clipped/gyro_clipped: bit i =
    // sensor axis i at full scale). Filters that do not use them take it as step().
    virtual void step_flagged(const Eigen::Vector3d& accel_b_g, const Eigen::Vector3d& gyro_b_rps, double dt_s,
                              std::uint8_t accel_clipped, std::uint8_t gyro_clipped) {
        (void)accel_clipped;
        (void)gyro_clipped;
        step(accel_b_g, gyro_b_rps, dt_s);
    }
    virtual Eigen::Quaterniond q_nb() const = 0;
    // Trace of the error covariance, NaN for filters without one.
    virtual double p_trace() const { return std::numeric_limits<double>::quiet_NaN(); }
    // A filter that learns more about past samples later may revise its estimates of them
    // (robust: a clipped gyro spell's missed rotation is known only when the spell has ended).
    // After a step, revised() holds the estimates of the last revised().size() samples, the
    // current one last, oldest first; empty if the step revised nothing. fuse() puts them in
    // place of what q_nb()/p_trace() said then: offline, as a smoother's output is anyway.
    struct Estimate {
        Eigen::Quaterniond q_nb;
        double p_trace;
    };
    virtual const std::vector<Estimate>& revised() const {
        static const std::vector<Estimate> none;
        return none;
    }
    // How many of the last estimates (the current one included) a later step may still revise:
    // fuse() keeps that many back before it uses them. 0 for a filter that never revises.
    virtual std::size_t revisable() const { return 0; }
};

// One tunable parameter, with its default and where the default comes from, and the values it
// can take (resolve_params refuses others: a negative gain or noise gives nonsense that looks
// like a result, and a zero time constant divides by zero). Most are magnitudes, >= 0.
struct ParamSpec {
    std::string name;
    double default_value;
    std::string meaning;  // with unit and source, one line
    double min_value = 0, max_value = 1e6;
    bool whole = false;   // a switch or a count: whole numbers only
    // "" if v is a value this parameter can take, else why not ("out of range: expected 0 to
    // 1e+06 (meaning)"): the one check --param (resolve_params) and analysis.params share.
    std::string refuses(double v) const;
};

// Values given with --param name=value; the filter's defaults fill the rest.
struct FilterParams {
    std::map<std::string, double> values;
    // Parses "name=value"; throws std::invalid_argument naming the text.
    void set(const std::string& name_eq_value);
};

// The resolved parameters a factory receives: every ParamSpec name, default or given.
class ParamValues {
public:
    double operator()(const std::string& name) const;  // throws std::logic_error if not declared
    std::map<std::string, double> all;
};

struct FilterInfo {
    std::string name;
    std::string description;  // one line
    std::vector<ParamSpec> params;
    bool has_p_trace = false;
    std::function<std::unique_ptr<Filter>(const ParamValues&)> make;
    // A smoother: fuse() also runs the filter made by make_backward over the samples in reverse
    // (gyro negated) and combines the two estimates' gravity directions, each weighted by
    // 1/(p_trace + smooth_floor); heading from the forward pass. Offline only, as emu fuse is.
    // make_backward may return null: the parameters asked for the forward pass alone.
    std::function<std::unique_ptr<Filter>(const ParamValues&)> make_backward;
    double smooth_floor = 0;
};

// The filter `emu fuse`, `emu run` (the scenario's analysis.filter) and `emu results` use when
// none is named: one place, so that changing the default changes it everywhere.
inline constexpr const char* kDefaultFilter = "robust";

// All filters, in the order `emu fuse --list` prints them.
const std::vector<FilterInfo>& filter_registry();
// Throws std::invalid_argument listing the known names.
const FilterInfo& find_filter(const std::string& name);
// Defaults overridden by `given`; an unknown name throws std::invalid_argument naming the
// filter's parameters.
ParamValues resolve_params(const FilterInfo& info, const FilterParams& given);

// `given` for data whose gyro samples are on time (no filter delay to compensate): a filter that
// has a gyro_delay_s parameter (robust) gets 0 unless `given` sets it. For emulator runs, whose
// time base is aligned on the gyro, and for synthetic data with the exact rate.
FilterParams without_gyro_delay(const std::string& filter, FilterParams given);

// Runs `filter` over the series: maps each sample into B with the mount (v_B =
// mount.body_from_sensor() · v_S, gyro deg/s → rad/s) and steps the filter with dt = the
// difference of t_s, or 1/rate_hz if rate_hz > 0. One output sample per input sample, at the
// same t_s. Throws std::invalid_argument on an empty series, a time that does not increase
// or a non-finite value (naming the sample index and time).
std::vector<OrientationSample> fuse(const ImuSeries& series, const std::string& filter, const FilterParams& params,
                                    const Mount& mount, double rate_hz = 0);
// fuse, one estimate at a time: `each` gets the estimates fuse would return, in order, without
// their being held (a smoother, FilterInfo::make_backward, needs them all first: it holds them
// as fuse does). Throws what fuse throws, possibly after some estimates went out.
void fuse_each(const ImuSeries& series, const std::string& filter, const FilterParams& params, const Mount& mount,
               const std::function<void(const OrientationSample&)>& each, double rate_hz = 0);

}  // namespace emu::host
