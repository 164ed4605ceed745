// The pieces a motion profile is made of (internal to models/motion): one Segment per scenario
// segment, built from validated parameters and the pose the previous segment ended in.
//
// Notes
// - A segment is a pure function of its local time tau (0 at its start), written on jets so
//   every derivative is analytic. Beyond its duration a segment continues smoothly (a held
//   pose for those that end at rest); the profile blends the next segment in from that.
// - Each primitive is declared as data (PrimitiveDef: parameters with kinds, defaults, ranges,
//   choices); Params validates a SegmentSpec against it, so the checks, the error messages and
//   the table primitives() returns come from one place.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "models/motion/jet.hpp"
#include "models/motion/trajectory.hpp"

namespace emu::motion {

class Segment {
public:
    virtual ~Segment() = default;
    virtual PoseJ at(J tau) const = 0;
    // at(tau).q, for a caller that needs no position (the gyro's samples); a segment whose
    // position costs more than its attitude computes it alone, giving the same doubles.
    virtual JQ attitude(J tau) const { return at(tau).q; }
    double duration_s = 0;
};

// Where the segment starts and what it may draw on.
struct Context {
    Eigen::Quaterniond q0 = Eigen::Quaterniond::Identity();  // attitude at the start
    Eigen::Vector3d p0 = Eigen::Vector3d::Zero();            // segment origin at the start, N
    Mount mount;
    std::uint64_t seed = 0;
    int index = 0;  // position in the profile, names the random stream
    std::string base_dir;
};

struct ParamDef {
    std::string key;
    std::string kind;  // "number" or "word"
    std::string def;   // default as text; "" = required; "current" etc. = optional, no fixed value
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool lo_open = false;  // lo excluded
    std::string meaning;  // units and what it does, without the range
    std::vector<std::string> choices;
};

class Params;
struct PrimitiveDef {
    std::string type;
    std::string meaning;
    std::vector<ParamDef> params;
    std::function<std::unique_ptr<Segment>(const Params&, const Context&)> make;
};

// A SegmentSpec checked against its PrimitiveDef (throws MotionError on construction).
class Params {
public:
    Params(const PrimitiveDef& def, const SegmentSpec& spec);
    bool has(const std::string& key) const;  // given in the spec
    double num(const std::string& key) const;  // given or default
    std::optional<double> opt(const std::string& key) const;  // given, or default if numeric
    std::string word(const std::string& key) const;
    [[noreturn]] void fail(const std::string& key, const std::string& what) const;
    const std::string& type() const { return def_.type; }

private:
    const ParamDef& find(const std::string& key) const;
    const PrimitiveDef& def_;
    const SegmentSpec& spec_;
};

std::string range_text(const ParamDef& p);
std::string num_text(double x);  // shortest readable form, for messages

// Each primitive file contributes its definitions.
std::vector<PrimitiveDef> basic_primitives();      // static, rotate, tremor
std::vector<PrimitiveDef> walk_primitives();       // walk
std::vector<PrimitiveDef> posture_primitives();    // sit_to_stand, stand_to_sit, lie_down, get_up
std::vector<PrimitiveDef> fall_primitives();       // fall
std::vector<PrimitiveDef> sleep_primitives();      // sleep
std::vector<PrimitiveDef> replay_primitives();     // replay

// Heading (rad) of a segment whose attitude is q: the yaw of its forward axis, or for a
// lying segment the direction its feet point (+z_B projected on the horizontal).
double heading_of(const Eigen::Quaterniond& q);

// The lying attitude at a heading (feet pointing that way): supine, prone, left, right side down.
Eigen::Quaterniond lying_attitude(double heading_rad, const std::string& posture);

// Body axis of a word "x" | "y" | "z".
Eigen::Vector3d axis_of(const std::string& w);

// A cubic spline on increasing knots, evaluated on jets (C2). Natural end conditions, or
// periodic (y.front() == y.back(), the period is x.back() - x.front()). Two knots: linear.
class CubicSpline {
public:
    CubicSpline() = default;
    CubicSpline(std::vector<double> x, std::vector<double> y, bool periodic = false);
    J operator()(J t) const;  // clamped to the end values outside [x0, xn]; periodic wraps
    bool empty() const { return x_.empty(); }
    double x0() const { return x_.front(); }
    double x1() const { return x_.back(); }
    // Piece i as a cubic in dt = t - x[i]: c0 + c1 dt + c2 dt^2 + c3 dt^3.
    std::size_t pieces() const { return x_.size() - 1; }
    void coeffs(std::size_t i, double c[4]) const;
    const std::vector<double>& knots() const { return x_; }

private:
    std::size_t piece(double t) const;
    std::vector<double> x_, y_, m_;  // m = second derivatives at the knots
    bool periodic_ = false;
};

}  // namespace emu::motion
