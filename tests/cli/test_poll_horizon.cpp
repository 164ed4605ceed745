// A poll still waiting when the run's end (the horizon) arrives is not a hang if a word it
// waits for is shifting (issue #10: a 1500 s run failed on SPI1STAT/poll-forever 3 us before its
// end); a poll that nothing can end still is. tests/firmware/fw_poll_horizon.c; the same through
// the CLI: walk.yaml ended inside the logger's I2C and SPI polls.
#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "support/fw_harness.hpp"
#include "support/scratch.hpp"

namespace {

// The firmware's SPI word takes 1.024 ms; the run ends 0.5 ms in.
void run_to_horizon(emu::test::FwHarness& h) {
    h.mcu->ctx.horizon = sc_core::sc_time(0.5, sc_core::SC_MS);
    h.run_for(0.0005);
}

}  // namespace

TEST_CASE("poll at the horizon: waiting for an SPI word that completes after the end is not poll-forever") {
    emu::test::FwHarness h("fw_poll_horizon");
    run_to_horizon(h);
    CHECK(h.diag.count("SPI1STAT", "poll-forever") == 0);
    CHECK(h.diag.errors() == 0);
    CHECK(h.global<std::uint32_t>("done") == 0);  // still waiting: the word had not completed
}

TEST_CASE("poll at the horizon: polling SPIRBF with no word written is still poll-forever") {
    emu::test::FwHarness h("fw_poll_horizon");
    h.global<std::uint32_t>("no_word") = 1;
    run_to_horizon(h);
    CHECK(h.diag.count("SPI1STAT", "poll-forever") == 1);
}

TEST_CASE("poll at the horizon: walk.yaml ending inside the logger's I2C or SPI wait reports no hang") {
    // Found by scanning duration_s over one Timer1 ISR: 2.603 s ends in an I2C2CON wait (SEN,
    // PEN, ...), 2.607 s in an SPI1STAT.SPIRBF wait of the flash programming (both were
    // poll-forever errors).
    const std::string walk = std::string(EMU_SOURCE_DIR) + "/scenarios/walk.yaml";
    for (const std::string d : {"2.603", "2.607", "2.60225"}) {
        CAPTURE(d);
        const auto out = emu::test::scratch_folder("poll") / "out";
        std::filesystem::remove_all(out);
        const std::string cmd = std::string(EMU_BINARY) + " run " + walk + " -q --set duration_s=" + d + " --out " + out.string() + " > /dev/null 2>&1";
        const int status = std::system(cmd.c_str());
        std::stringstream ss;
        ss << std::ifstream(out / "summary.json").rdbuf();
        const std::string s = ss.str();
        CAPTURE(s.substr(0, 2000));
        CHECK(s.find("poll-forever") == std::string::npos);
        CHECK(nlohmann::json::parse(s)["findings"]["errors"] == 0);
        // Exit 1 is allowed: a run cut inside the flash programming of a tick leaves that tick
        // incomplete, which max_pc_lost_ticks counts (2.607 s).
        CHECK(WIFEXITED(status));
        CHECK(WEXITSTATUS(status) <= 1);
    }
}
