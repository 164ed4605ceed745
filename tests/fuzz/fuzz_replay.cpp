// libFuzzer target: the replay CSV reader (models/motion/replay.cpp, docs/conventions.md
// "Replay CSV"), reached as a scenario reaches it: a profile of one `replay` segment whose file
// is the input. The first input byte picks the segment's options (rate_hz for files without
// t_s, orientation body_ned/sensor_enu, frame sensor/body); the rest is the file. The only
// error allowed out is MotionError. A profile that builds is sampled at a few instants.
// tests/fuzz/corpus/replay/ holds heads of truth.csv and imu.csv (both replay as they are).
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "models/motion/trajectory.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace emu::motion;
    if (size == 0) return 0;
    const std::uint8_t opt = data[0];
    const std::string path = emu::fuzz::write_scratch("replay.csv", data + 1, size - 1);
    SegmentSpec seg;
    seg.type = "replay";
    seg.words["file"] = path;
    if (opt & 1) seg.numbers["rate_hz"] = 100;
    seg.words["orientation"] = (opt & 2) ? "sensor_enu" : "body_ned";
    seg.words["frame"] = (opt & 4) ? "body" : "sensor";
    if (opt & 8) seg.numbers["duration_s"] = 0.05;
    try {
        const auto traj = make_profile({seg}, Mount{}, 1, "");
        for (const double t_s : {0.0, 0.013, 0.05, 1.0})
            (void)traj->at(t_s);
    } catch (const MotionError&) {
    }
    return 0;
}
