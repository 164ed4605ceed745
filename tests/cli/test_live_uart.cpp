// emu run --uart and --realtime (emu/sim/live_uart.hpp): the PC end of the board's serial link
// on a pty, a TCP port or the terminal, tested with the programs users talk to a board with:
// pyserial (tests/cli/live_uart_pyserial.py) and picocom in tmux (tests/cli/live_uart_picocom.sh).
#include <doctest/doctest.h>

#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "support/scratch.hpp"

namespace fs = std::filesystem;

namespace {

fs::path scratch() { return emu::test::scratch_folder("live-uart"); }
const std::string kScenario = std::string(EMU_SOURCE_DIR) + "/tests/cli/live_uart.yaml";

std::string read_file(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

int shell(const std::string& cmd, std::string* output = nullptr) {
    const fs::path log = scratch() / "shell.txt";
    const int status = std::system((cmd + " > " + log.string() + " 2>&1").c_str());
    if (output) *output = read_file(log);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string emu_bin() { return EMU_BINARY; }

}  // namespace

TEST_CASE("live uart: pyserial holds the logger's dialogue over --uart pty (s, e, r) and the flash shows it") {
    std::string out;
    const int rc = shell("/usr/bin/python3 " + std::string(EMU_SOURCE_DIR) + "/tests/cli/live_uart_pyserial.py " + emu_bin() +
                             " " + kScenario + " " + (scratch() / "pyserial").string(),
                         &out);
    CAPTURE(out);
    CHECK(rc == 0);
}

TEST_CASE("live uart: a person types at picocom in tmux and sees the logger's replies") {
    std::string out;
    const int rc = shell(std::string(EMU_SOURCE_DIR) + "/tests/cli/live_uart_picocom.sh " + emu_bin() + " " + kScenario + " " +
                             (scratch() / "picocom").string(),
                         &out);
    CAPTURE(out);
    CHECK(rc == 0);
}

// The poll events of the live endpoint (one every 5 ms of simulated time) are kernel events
// that change nothing the firmware can see: with no input, every output is that of the run
// without --uart, summary.json's uart.live aside. (They did change the ISR times until a poll
// fast-forward split by a kernel event ended one loop period earlier than a whole one:
// tests/mcu/test_cpu.cpp "a fast-forwarded poll ends ...".)
TEST_CASE("live uart: a pty nobody opens changes no output byte (the poll events are invisible to the firmware)") {
    const fs::path plain = scratch() / "plain", live = scratch() / "live";
    const std::string args = " run " + std::string(EMU_SOURCE_DIR) + "/scenarios/walk.yaml -q --set duration_s=20 --out ";
    REQUIRE(shell(emu_bin() + args + plain.string()) == 0);
    std::string log;
    REQUIRE(shell(emu_bin() + args + live.string() + " --uart pty", &log) == 0);
    CAPTURE(log);
    CHECK(log.find("UART to the PC on /dev/pts/") != std::string::npos);
    for (const auto& e : fs::directory_iterator(plain)) {
        const std::string name = e.path().filename().string();
        if (name == "timing.json" || name == "summary.json" || !e.is_regular_file()) continue;
        CAPTURE(name);
        CHECK(read_file(e.path()) == read_file(live / name));
    }
    auto a = nlohmann::json::parse(read_file(plain / "summary.json"));
    auto b = nlohmann::json::parse(read_file(live / "summary.json"));
    REQUIRE(b["uart"].contains("live"));
    CHECK(b["uart"]["live"]["endpoint"] == "pty");
    CHECK(b["uart"]["live"]["bytes_from_pc"] == 0);
    CHECK(b["uart"]["live"]["bytes_to_pc"] == a["uart"]["pc_received_bytes"]);
    b["uart"].erase("live");
    CHECK(a == b);
}

TEST_CASE("live uart: stdio takes the commands from a pipe and gives the replies on stdout, the summary on stderr") {
    const fs::path out = scratch() / "stdio";
    // The NUL wakes the sleeping part (U1MODE.WAKE); the s comes a simulated second later.
    const std::string cmd = "(sleep 0.4; printf '\\000s'; sleep 0.4) | " + emu_bin() + " run " + kScenario +
                            " --set duration_s=5 -q --out " + out.string() + " --uart stdio --realtime 5 > " +
                            (scratch() / "stdout.bin").string() + " 2> " + (scratch() / "stderr.txt").string();
    const int status = std::system(cmd.c_str());
    const std::string so = read_file(scratch() / "stdout.bin"), se = read_file(scratch() / "stderr.txt");
    CAPTURE(so);
    CAPTURE(se);
    CHECK(WIFEXITED(status));
    CHECK(so == "logger\r\nOK r\r\nOK s\r\n");         // the board's bytes only
    CHECK(se.find("result") != std::string::npos);     // the summary went to stderr
    CHECK(read_file(out / "uart.bin") == so);
}

TEST_CASE("live uart: tcp waits for its client, which gets the replies to what it sends") {
    const fs::path out = scratch() / "tcp";
    // A free port, found by the kernel: emu prints it; a client script reads it from the log.
    const fs::path log = scratch() / "tcp.log";
    const std::string client =
        "import re,socket,sys,time\n"
        "for _ in range(200):\n"
        "    m = re.search(r'tcp 127.0.0.1:(\\d+)', open(sys.argv[1]).read())\n"
        "    if m: break\n"
        "    time.sleep(0.05)\n"
        "s = socket.create_connection(('127.0.0.1', int(m.group(1))))\n"
        "time.sleep(0.3); s.sendall(b'\\0s'); got = b''\n"
        "end = time.time() + 5\n"
        "while b'OK s' not in got and time.time() < end: got += s.recv(64)\n"
        "print(got)\n";
    std::ofstream(scratch() / "client.py") << client;
    const std::string cmd = emu_bin() + " run " + kScenario + " --set duration_s=5 -q --out " + out.string() +
                            " --uart tcp:0 --realtime 5 > " + log.string() + " 2>&1 & /usr/bin/python3 " +
                            (scratch() / "client.py").string() + " " + log.string() + " > " +
                            (scratch() / "client.txt").string() + " 2>&1; wait";
    const int status = std::system(cmd.c_str());
    const std::string got = read_file(scratch() / "client.txt"), emu_log = read_file(log);
    CAPTURE(got);
    CAPTURE(emu_log);
    CHECK(WIFEXITED(status));
    CHECK(got.find("OK s") != std::string::npos);
    CHECK(emu_log.find("waiting for a client") != std::string::npos);
    const auto s = nlohmann::json::parse(read_file(out / "summary.json"));
    CHECK(s["uart"]["live"]["endpoint"] == "tcp");
    CHECK(s["uart"]["live"]["bytes_from_pc"] == 2);
}

TEST_CASE("live uart: a bad --uart or --realtime is an error that says what to give") {
    std::string out;
    CHECK(shell(emu_bin() + " run " + kScenario + " --uart serial0", &out) == 2);
    CHECK(out.find("give pty") != std::string::npos);
    CHECK(shell(emu_bin() + " run " + kScenario + " --uart tcp:http", &out) == 2);
    CHECK(out.find("not a port number") != std::string::npos);
    CHECK(shell(emu_bin() + " run " + kScenario + " --realtime fast", &out) == 2);
    CHECK(out.find("--realtime fast: not a speed-up factor") != std::string::npos);
    CHECK(shell(emu_bin() + " run " + kScenario + " --realtime 0", &out) == 2);
}

TEST_CASE("live uart: --realtime paces the simulation at the factor given") {
    const auto t0 = std::chrono::steady_clock::now();
    REQUIRE(shell(emu_bin() + " run " + kScenario + " --set duration_s=2 --set analysis.enabled=false -q --out " +
                  (scratch() / "paced").string() + " --realtime 4") == 0);
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK(wall_s >= 0.5);  // 2 s simulated at 4x real time: 0.5 s at least, however fast the host
    CHECK(wall_s < 10.0);
}
