// Inputs the fuzzers found (tests/fuzz/regressions/, docs/testing.md "Fuzzing"), run through the
// same entry point as the release build ships it, so they stay fixed without clang.
#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/run_emu.hpp"
#include "support/scratch.hpp"

namespace fs = std::filesystem;

namespace {

using emu::test::run_emu_in;

}  // namespace

TEST_CASE("fuzz regression: a replay segment whose file is /dev/zero is exit 2 naming it, at once") {
    // fuzz_scenario: the replay reader read /dev/zero as one endless line (a hang, then out of memory).
    const fs::path dir = emu::test::scratch_folder("fuzzreg");
    const std::string scenario = std::string(EMU_SOURCE_DIR) + "/tests/fuzz/regressions/scenario/replay_dev_zero.yaml";
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = run_emu_in("run " + scenario + " --out " + (dir / "out").string(), dir);
    const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CAPTURE(r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("replay_dev_zero.yaml:6:") != std::string::npos);
    CHECK(r.output.find("/dev/zero' is not a regular file") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "out"));
    CHECK(took_s < 30);  // a refusal, not a read: the hang it was ran until the memory ran out
}
