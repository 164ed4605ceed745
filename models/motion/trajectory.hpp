// Motion of the body segment the logger is strapped to, and what the sensor board on it feels
// (docs/conventions.md fixes the frames). Pure maths on Eigen: no SystemC (DESIGN.md).
//
// Frames: navigation frame N = NED (x north, y east, z down), flat non-rotating earth, gravity
// +9.80665 m/s^2 along +z. Body frame B of the segment = forward-right-down; at zero Euler
// angles B is aligned with N. Euler angles are ZYX: yaw about z, then pitch about y, then roll
// about x, taking N to B. The sensor frame S is the chips' own axes (aligned with each other on
// the board, seed 3.5): the board's Z axis comes out of its top face, so with the mount at zero
// the board lies face up when the segment is level: S = (x_B, -y_B, -z_B), and the
// accelerometer at rest reads +1 g on S z (MMA8451Q datasheet; the BROAD recordings).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "models/core/stimulus.hpp"

namespace emu::motion {

constexpr double kStandardGravity = 9.80665;  // m/s^2

// Everything true about the motion at one instant.
struct State {
    Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();  // rotates B vectors into N
    Eigen::Vector3d omega_b_dps = Eigen::Vector3d::Zero();     // body rate in B, deg/s
    Eigen::Vector3d alpha_b_dps2 = Eigen::Vector3d::Zero();    // its derivative in B, deg/s^2
    Eigen::Vector3d p_n_m = Eigen::Vector3d::Zero();           // position of the sensor in N, m
    Eigen::Vector3d v_n_mps = Eigen::Vector3d::Zero();         // its velocity in N, m/s
    Eigen::Vector3d a_n_mps2 = Eigen::Vector3d::Zero();        // its acceleration in N, m/s^2
    // Specific force at the sensor, in B, in g: (a - g) rotated into B.
    Eigen::Vector3d f_b_g = Eigen::Vector3d(0, 0, -1);
    double temperature_c = 25.0;
};

// Euler ZYX angles of q_nb, degrees: roll about x, pitch about y, yaw about z.
struct Euler {
    double roll_deg = 0, pitch_deg = 0, yaw_deg = 0;
};
Euler euler_of(const Eigen::Quaterniond& q_nb);
Eigen::Quaterniond quat_of(const Euler& e);

class Trajectory {
public:
    virtual ~Trajectory() = default;
    virtual State at(double t_s) const = 0;
    virtual double duration_s() const = 0;
    // Single fields of at(t_s), equal to them to the bit, for the chips' samples (each asks
    // for one quantity at its own instants); a trajectory may compute them alone.
    virtual Eigen::Vector3d omega_b_dps(double t_s) const { return at(t_s).omega_b_dps; }
    virtual double temperature_c(double t_s) const { return at(t_s).temperature_c; }
};

// One motion segment as a scenario names it, e.g. {type: "walk", numbers: {cadence_spm: 105,
// duration_s: 50}, words: {placement: "waist"}}. `line` is where it came from (for errors).
struct SegmentSpec {
    std::string type;
    std::map<std::string, double> numbers;
    std::map<std::string, std::string> words;
    std::map<std::string, std::vector<double>> lists;
    int line = 0;
};

// How the sensor board is mounted on the segment: a fixed rotation (ZYX degrees, applied on
// top of the face-up board) and the sensor's position in B relative to the segment's origin
// (the lever arm), metres.
struct Mount {
    Euler rotation;
    Eigen::Vector3d lever_arm_b_m = Eigen::Vector3d::Zero();
};

// A bad value in a segment: which key, and what was expected (the scenario loader turns it
// into "FILE:LINE:COL: error: key 'motion[2].walk.cadence_spm': ..."). key() is the parameter
// name ("cadence_spm"), or "" when the segment's type itself is unknown.
class MotionError : public std::runtime_error {
public:
    MotionError(std::string key, const std::string& what) : std::runtime_error(what), key_(std::move(key)) {}
    const std::string& key() const { return key_; }

private:
    std::string key_;
};

// What a primitive accepts, for validation and docs/scenarios.md.
struct ParamInfo {
    std::string key;         // "cadence_spm"
    std::string kind;        // "number", "word", "list"
    std::string default_;    // "" = required
    std::string meaning;     // "steps per minute, 60-140"
    std::vector<std::string> choices;  // for words
};
struct PrimitiveInfo {
    std::string type;  // "walk"
    std::string meaning;
    std::vector<ParamInfo> params;
};
const std::vector<PrimitiveInfo>& primitives();

// The whole profile: segments in order with C2-smooth transitions, starting at rest at the
// origin. Throws MotionError (unknown key, value out of range, unknown type, ...).
// `seed` feeds any randomness a primitive has (named streams, models/core/rng.hpp).
std::unique_ptr<Trajectory> make_profile(const std::vector<SegmentSpec>& segments, const Mount& mount,
                                         std::uint64_t seed, const std::string& base_dir = "");

// Sensor frame S from B (see the frames note above), including the mount rotation.
Eigen::Matrix3d sensor_from_body(const Mount& mount);

// What the chips feel: specific force (g), rate (deg/s) and temperature in S, from a
// trajectory that must outlive the stimulus.
ImuStimulus stimulus_of(const Trajectory& traj, const Mount& mount);

}  // namespace emu::motion
