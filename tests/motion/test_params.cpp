// Parameter checking: every bad value throws MotionError naming the key, with the valid range
// or choices in the message; the primitive table documents every key.
#include <doctest/doctest.h>

#include <fstream>

#include "motion_helpers.hpp"
#include "support/scratch.hpp"

using namespace emu::motion;
using namespace motion_test;

namespace {

// The MotionError of one bad segment (after a good one), or a failure.
MotionError error_of(const SegmentSpec& s) {
    try {
        make_profile({seg("static", {{"duration_s", 1}}), s}, Mount{}, 1);
    } catch (const MotionError& e) {
        return e;
    }
    FAIL("no MotionError for a " << s.type);
    return MotionError("", "");
}

}  // namespace

TEST_CASE("motion: every parameter error throws MotionError naming the key and the valid values") {
    struct Case {
        SegmentSpec spec;
        std::string key, in_message;
    };
    SegmentSpec listy = seg("walk", {{"duration_s", 3}});
    listy.lists["cadence_spm"] = {100, 110};
    const Case cases[] = {
        {seg("jog", {{"duration_s", 3}}), "", "walk"},
        {seg("walk", {{"duration_s", 3}, {"speed_mps", 1}}), "speed_mps", "cadence_spm"},
        {seg("walk", {{"duration_s", 3}, {"cadence_spm", 200}}), "cadence_spm", "60 to 140"},
        {seg("walk", {{"duration_s", 3}, {"cadence_spm", 59.9}}), "cadence_spm", "60 to 140"},
        {seg("walk", {{"cadence_spm", 100}}), "duration_s", "missing"},
        {seg("walk", {{"duration_s", 3}}, {{"placement", "knee"}}), "placement", "waist, wrist, ankle"},
        {seg("walk", {{"duration_s", 3}, {"placement", 2}}), "placement", "word"},
        {seg("walk", {{"duration_s", 3}}, {{"cadence_spm", "fast"}}), "cadence_spm", "number"},
        {listy, "cadence_spm", "list"},
        {seg("walk", {{"duration_s", -1}}), "duration_s", "> 0"},
        {seg("walk", {{"duration_s", 3}, {"step_length_m", 2}}), "step_length_m", "0.2 to 1.2"},
        {seg("static", {{"duration_s", 0}}), "duration_s", "> 0"},
        {seg("static", {{"duration_s", 1}, {"pitch_deg", 95}}), "pitch_deg", "-90 to 90"},
        {seg("rotate", {{"duration_s", 5}}, {{"axis", "w"}}), "axis", "x, y, z"},
        {seg("rotate", {{"duration_s", 5}}, {{"waveform", "square"}}), "waveform", "sine, step, ramp, constant"},
        {seg("rotate", {{"duration_s", 5}, {"freq_hz", 0}}), "freq_hz", "> 0"},
        {seg("rotate", {{"duration_s", 5}, {"freq_hz", 1}}, {{"waveform", "step"}}), "freq_hz", "does not apply"},
        {seg("rotate", {{"duration_s", 5}, {"amplitude_deg", 1}}, {{"waveform", "constant"}}), "amplitude_deg", "does not apply"},
        {seg("rotate", {{"duration_s", 1}, {"freq_hz", 0.5}}), "duration_s", "rise_s"},
        {seg("rotate", {{"duration_s", 5}, {"rise_s", 3}}, {{"waveform", "ramp"}}), "rise_s", "duration_s / 2"},
        {seg("fall", {}, {{"direction", "sideways"}}), "direction", "forward, backward, lateral"},
        {seg("fall", {{"impact_g", 50}}), "impact_g", "1.2 to 20"},
        {seg("fall", {{"duration_s", 1}}), "duration_s", "shorter"},
        {seg("fall", {{"duration_s", 30}, {"lie_s", 3}}), "lie_s", "not both"},
        {seg("fall", {}, {{"side", "left"}}), "side", "lateral"},
        {seg("sleep", {{"duration_s", 60}}, {{"posture", "sitting"}}), "posture", "supine, prone, left, right"},
        {seg("sleep", {{"duration_s", 60}, {"plm_per_hour", -1}}), "plm_per_hour", "0 to 200"},
        {seg("tremor", {{"duration_s", 6}, {"freq_hz", 20}}), "freq_hz", "3 to 12"},
        {seg("sit_to_stand", {{"trunk_flexion_deg", 100}}), "trunk_flexion_deg", "0 to 80"},
        {seg("lie_down", {}, {{"posture", "upside"}}), "posture", "supine"},
        {seg("get_up", {{"duration_s", 0.1}}), "duration_s", "0.5 to 30"},
        {seg("replay", {}), "file", "missing"},
        {seg("replay", {}, {{"file", "/nonexistent/x.csv"}}), "file", "cannot open"},
        {seg("replay", {}, {{"file", "x.csv"}, {"frame", "world"}}), "frame", "sensor, body"},
    };
    for (const Case& c : cases) {
        CAPTURE(c.spec.type);
        CAPTURE(c.key);
        const MotionError e = error_of(c.spec);
        CHECK(e.key() == c.key);
        CHECK(std::string(e.what()).find(c.in_message) != std::string::npos);
        MESSAGE(e.what());
    }
}

TEST_CASE("motion: bad replay files throw MotionError on the file key with the line") {
    static int n = 0;  // a fresh folder each call, as mkdtemp gave
    const std::string dir = (emu::test::scratch_folder("motion-params") / std::to_string(n++)).string();
    std::filesystem::create_directories(dir);
    auto write = [&](const char* name, const char* text) {
        std::ofstream(dir + "/" + name) << text;
        return seg("replay", {}, {{"file", name}});
    };
    const std::pair<SegmentSpec, std::string> cases[] = {
        {write("a.csv", "t_s,qw,qx\n0,1,0\n1,1,0\n"), "missing qy, qz"},
        {write("b.csv", "t_s,ax_g,ay_g,az_g\n0,0,0,1\n0,0,0,1\n"), "b.csv:3: t_s must increase"},
        {write("c.csv", "t_s,ax_g,ay_g,az_g\n0,0,0,1\n1,0,x,1\n"), "c.csv:3: 'x' is not a number"},
        {write("d.csv", "t_s,ax_g,ay_g,az_g\n0,0,0,1\n1,0,1\n"), "d.csv:3: 3 cells"},
        {write("e.csv", "ax_g,ay_g,az_g\n0,0,1\n0,0,1\n"), "rate_hz"},
        {write("f.csv", "t_s,ax_g,ay_g,az_g\n0,0,0,1\n"), "at least 2"},
        // Bounded (found by tests/fuzz): a device is refused before a read, a line beyond 64 KiB at its line.
        {seg("replay", {}, {{"file", "/dev/zero"}}), "not a regular file"},
        {write("g.csv", ("t_s,ax_g,ay_g,az_g\n0,0,0,1\n" + std::string(70000, '1')).c_str()), "g.csv:3: a line longer than 65536"},
    };
    for (const auto& [spec, msg] : cases) {
        CAPTURE(msg);
        try {
            make_profile({spec}, Mount{}, 1, dir);
            FAIL("no error");
        } catch (const MotionError& e) {
            CHECK(std::string(e.what()).find(msg) != std::string::npos);
            CHECK((e.key() == "file" || e.key() == "rate_hz"));
            MESSAGE(e.what());
        }
    }
    // t_s and rate_hz together.
    const SegmentSpec both = seg("replay", {{"rate_hz", 10}}, {{"file", "b.csv"}});
    CHECK_THROWS_AS(make_profile({both}, Mount{}, 1, dir), MotionError);
}

TEST_CASE("motion: the primitive table lists every primitive with documented keys") {
    const char* want[] = {"static", "rotate", "walk", "sit_to_stand", "stand_to_sit", "lie_down", "get_up",
                          "fall", "sleep", "tremor", "replay"};
    for (const char* w : want) {
        CAPTURE(w);
        const auto& t = primitives();
        auto it = std::find_if(t.begin(), t.end(), [&](const PrimitiveInfo& p) { return p.type == w; });
        REQUIRE(it != t.end());
        CHECK(!it->meaning.empty());
        for (const ParamInfo& p : it->params) {
            CHECK(!p.meaning.empty());
            CHECK((p.kind == "number" || p.kind == "word"));
            if (p.kind == "word" && p.key != "file") CHECK(!p.choices.empty());
        }
    }
    // Defaults are valid: every primitive with only its required keys builds.
    for (const auto& p : primitives()) {
        if (p.type == "replay") continue;
        SegmentSpec s = seg(p.type);
        for (const auto& k : p.params)
            if (k.default_.empty()) s.numbers[k.key] = 10;
        CHECK_NOTHROW(make_profile({s}, Mount{}, 1));
    }
}
