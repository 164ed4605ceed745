// `emu run` counts the grid samples the filter is told are clipped (summary.json
// pc.samples_clipped, docs/decode.md): a fall that turns faster than the firmware's ±250 °/s
// clips the gyro, the waist walk does not. Runs the real binary.
#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "tools/host/imu_series.hpp"
#include "support/scratch.hpp"

namespace fs = std::filesystem;

namespace {

// Runs `emu run SCENARIO -q ARGS` into a fresh folder; returns its summary.json (and the folder).
nlohmann::json run(const std::string& scenario, const std::string& args, fs::path& out) {
    out = emu::test::scratch_folder("clip") / "out";
    fs::remove_all(out);
    const fs::path log = out.string() + ".txt";
    const std::string cmd = std::string(EMU_BINARY) + " run " + EMU_SOURCE_DIR + "/scenarios/" + scenario + " -q " +
                            args + " --out " + out.string() + " > " + log.string() + " 2>&1";
    const int status = std::system(cmd.c_str());
    std::stringstream ss;
    ss << std::ifstream(log).rdbuf();
    CAPTURE(ss.str());
    CHECK((WIFEXITED(status) && WEXITSTATUS(status) == 0));
    fs::remove(log);
    nlohmann::json s;
    std::ifstream(out / "summary.json") >> s;
    return s;
}

}  // namespace

TEST_CASE("clip run: a fast lateral fall clips the gyro (pc.samples_clipped.gyro > 0, as imu.csv says), the walk does not") {
    // The shipped falls descend in 0.7 s and turn at up to ~200 deg/s (truth.csv): no clip. In
    // 0.25 s the trunk turns at up to ~300 deg/s, past the IMU-3000's +-250 (FS_SEL = 0).
    fs::path out;
    const auto f = run("fall_lateral.yaml",
                       "--set duration_s=7 --set 'motion=[{static: {duration_s: 2}}, {fall: {direction: lateral, "
                       "descent_s: 0.25, lie_s: 3}}]' --set expect.max_inclination_rmse_deg=10",
                       out);
    const auto& pc = f["pc"];
    CAPTURE(pc.dump());
    REQUIRE(pc.contains("samples_clipped"));
    const auto gyro = pc["samples_clipped"]["gyro"].get<std::size_t>();
    CHECK(gyro > 5);
    CHECK(pc["saturated"]["gyro"].get<std::size_t>() > 5);
    CHECK(pc["samples_clipped"]["accel"].get<std::size_t>() > 0);  // the 3 g impact, over +-2 g
    // The rows counted are the rows imu.csv flags (one segment: the same rows).
    const auto imu = emu::host::read_imu_csv((out / "imu.csv").string());
    std::size_t flagged = 0;
    for (const auto& x : imu.samples) flagged += x.gyro_clipped ? 1 : 0;
    CHECK(flagged == gyro);
    fs::remove_all(out);

    const auto w = run("walk.yaml", "", out);
    CHECK(w["pc"]["samples_clipped"]["gyro"] == 0);
    CHECK(w["pc"]["samples_clipped"]["accel"] == 0);
    fs::remove_all(out);
}
