// emu run's progress line (emu/sim/progress.hpp): on any stream, at a steady wall-clock pace,
// with the time left, never above 100 % while a transfer runs past the duration, and invisible to
// the simulation.
#include <doctest/doctest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "emu/sim/progress.hpp"
#include "support/scratch.hpp"

namespace fs = std::filesystem;

namespace {

fs::path scratch() { return emu::test::scratch_folder("progress"); }

std::string read_file(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

int run(const std::string& args, const fs::path& err) {
    const int status = std::system((std::string(EMU_BINARY) + " " + args + " > /dev/null 2> " + err.string()).c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST_CASE("progress: the line gives the share done and the time left, and past the duration the transfer") {
    using emu::sim::Progress;
    const std::string a = Progress::line(30, 60, 0.01, 0);
    CHECK(a.find("t = 30.0 / 60.0 s (50 %)") != std::string::npos);
    CHECK(a.find("3000x real time") != std::string::npos);
    CHECK(a.find("about 0 s left") != std::string::npos);
    CHECK(Progress::line(3600, 28800, 1.0, 0).find("about 7 s left") != std::string::npos);
    CHECK(Progress::line(10, 28800, 10.0, 0).find("about 7 h 59 min left") != std::string::npos);
    // A transfer after the recording: no "186 %", the bytes received instead.
    const std::string t = Progress::line(13950, 7500, 30, 2'100'000);
    CHECK(t.find('%') == std::string::npos);
    CHECK(t.find("recording done at 7500.0 s") != std::string::npos);
    CHECK(t.find("transfer: 2100 kB received") != std::string::npos);
}

TEST_CASE("progress: not on a terminal, a line every few seconds of a long run, the PC side announced, and the same outputs as -q") {
    const std::string scenario = "run " + std::string(EMU_SOURCE_DIR) + "/scenarios/walk.yaml --set duration_s=14 ";
    // 14 s of walking at 2x real time: 7 s of wall time, so at least one line at 5 s.
    const fs::path err = scratch() / "stderr.txt";
    REQUIRE(run(scenario + "--realtime 2 --out " + (scratch() / "with").string(), err) == 0);
    const std::string e = read_file(err);
    CAPTURE(e);
    CHECK(e.find("emu: t = ") != std::string::npos);
    CHECK(e.find("left\n") != std::string::npos);  // whole lines in a log, no carriage returns
    CHECK(e.find('\r') == std::string::npos);
    CHECK(e.find("emu: simulation done; the PC side") != std::string::npos);
    // -q: nothing of it; and the outputs are byte for byte the same (its events change nothing).
    const fs::path err_q = scratch() / "stderr_q.txt";
    REQUIRE(run(scenario + "-q --out " + (scratch() / "quiet").string(), err_q) == 0);
    CHECK(read_file(err_q).find("emu: t = ") == std::string::npos);
    for (const auto& f : fs::directory_iterator(scratch() / "with")) {
        const std::string name = f.path().filename().string();
        if (name == "timing.json" || !f.is_regular_file()) continue;
        CAPTURE(name);
        if (name == "summary.json") {  // --realtime adds uart.live (its pacing); nothing else may differ
            auto a = nlohmann::json::parse(read_file(f.path())), b = nlohmann::json::parse(read_file(scratch() / "quiet" / name));
            a["uart"].erase("live");
            CHECK(a == b);
            continue;
        }
        CHECK(read_file(f.path()) == read_file(scratch() / "quiet" / name));
    }
}
