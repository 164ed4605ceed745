// `emu check -j N` runs its scenarios in parallel and prints exactly what a serial run prints:
// the same lines on stdout, the same messages on stderr, in the order the scenarios were given,
// and the same exit code. Runs the real binary.
#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include "support/scratch.hpp"
#include "tools/host/process_pool.hpp"

namespace fs = std::filesystem;

namespace {

struct Out {
    int exit_code;
    std::string out, err;
};

fs::path scratch() { return emu::test::scratch_folder("check-parallel"); }

std::string slurp(const fs::path& p) {
    std::stringstream ss;
    ss << std::ifstream(p).rdbuf();
    return ss.str();
}

Out check(const std::string& args) {
    const fs::path o = scratch() / "stdout.txt", e = scratch() / "stderr.txt";
    // The children's outputs go to a temporary folder of this test's own, checked empty below.
    fs::create_directories(scratch() / "tmp");
    const int status = std::system(("TMPDIR=" + (scratch() / "tmp").string() + " " + std::string(EMU_BINARY) + " check " +
                                    args + " > " + o.string() + " 2> " + e.string())
                                       .c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(o), emu::host::without_asan_stack_warning(slurp(e))};
}

fs::path scenario(const std::string& rel, const std::string& text) {
    const fs::path p = scratch() / rel;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p;
}

}  // namespace

TEST_CASE("check: -j 2 prints the same lines, messages and exit code as -j 1, in the order given") {
    // The first scenario is the slowest (walk on the IMU board), so that with -j 2 later ones end
    // first and must wait for it; two have the same file name in different folders (their outputs
    // must not collide); one fails a check, one is bad input with a message on stderr.
    const std::string walk = std::string(EMU_SOURCE_DIR) + "/scenarios/walk.yaml";
    const std::string list = scenario("slow.yaml", "name: slow\ninclude: " + walk +
                                                       "\nduration_s: 2\nexpect: {inclination_beats: []}\n").string() + " " +
                             scenario("a/same.yaml", "name: same_a\nduration_s: 0.5\nseed: 1\nfirmware: selftest\n").string() + " " +
                             scenario("b/same.yaml", "name: same_b\nduration_s: 0.5\nseed: 2\nfirmware: selftest\n").string() + " " +
                             scenario("busy.yaml", "name: busy\nduration_s: 0.5\nfirmware: selftest_busy_uart\n"
                                                   "expect: {min_sleep_fraction: 0.9}\n").string() + " " +
                             scenario("bad.yaml", "name: bad\nfirmware: selftest\ndurration_s: 1\n").string();
    const Out serial = check(list + " -j 1");
    const Out parallel = check(list + " -j 2");
    CAPTURE(serial.out);
    CAPTURE(serial.err);
    CAPTURE(parallel.out);
    CAPTURE(parallel.err);
    CHECK(serial.exit_code == 2);  // bad input outranks a failed check
    CHECK(parallel.exit_code == serial.exit_code);
    CHECK(parallel.out == serial.out);
    CHECK(parallel.err == serial.err);
    // What the serial run printed, in the scenarios' order.
    const auto at = [&](const std::string& s) { return serial.out.find(s); };
    CHECK(at("PASS  " + (scratch() / "slow.yaml").string()) < at("PASS  " + (scratch() / "a/same.yaml").string()));
    CHECK(at("PASS  " + (scratch() / "a/same.yaml").string()) < at("PASS  " + (scratch() / "b/same.yaml").string()));
    CHECK(at("PASS  " + (scratch() / "b/same.yaml").string()) < at("FAIL  " + (scratch() / "busy.yaml").string()));
    CHECK(at("FAIL  " + (scratch() / "busy.yaml").string()) < at("ERROR " + (scratch() / "bad.yaml").string()));
    CHECK(serial.out.find("min_sleep_fraction: ") != std::string::npos);
    CHECK(serial.err.find("durration_s") != std::string::npos);
    // No output folder or stderr file of a child is left behind.
    CHECK(fs::is_empty(scratch() / "tmp"));
}

TEST_CASE("check: -j 0 is bad input") {
    const Out r = check(std::string(EMU_SOURCE_DIR) + "/scenarios/walk.yaml -j 0");
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("--jobs: Value 0 not in range 1 to 4096") != std::string::npos);
}

// --junit: a testsuite per scenario, a testcase per check, failures with value and limit, an
// <error> for a scenario that did not run; well-formed (Python's XML parser reads it) and the
// same bytes for -j 1 and -j 2.
TEST_CASE("check: --junit writes a JUnit report of every check, the same for -j 1 and -j 2") {
    const fs::path walk = fs::path(EMU_SOURCE_DIR) / "scenarios" / "walk.yaml";
    const fs::path tight = scenario("junit/tight.yaml", "include: " + walk.string() + "\nexpect:\n  max_isr_us: 1\n");
    const fs::path bad = scenario("junit/bad.yaml", "name: bad\nduration_s: 1\n");  // no firmware: key
    const std::string args = (fs::path(EMU_SOURCE_DIR) / "scenarios" / "selftest.yaml").string() + " " + tight.string() + " " +
                             bad.string() + " --set duration_s=3 --junit ";
    const fs::path j1 = scratch() / "j1.xml", j2 = scratch() / "j2.xml";
    const Out a = check(args + j1.string() + " -j 1");
    const Out b = check(args + j2.string() + " -j 2");
    CAPTURE(a.out);
    CAPTURE(a.err);
    CHECK(a.exit_code == 2);
    CHECK(b.exit_code == 2);
    const std::string x = slurp(j1);
    CHECK(x == slurp(j2));
    CHECK(x.find("<testsuites name=\"emu check\"") != std::string::npos);
    CHECK(x.find("<testcase classname=\"tight\" name=\"max_isr_us\">") != std::string::npos);
    CHECK(x.find("(limit 1)") != std::string::npos);
    CHECK(x.find("<testcase classname=\"selftest\" name=\"max_isr_us\"/>") != std::string::npos);
    CHECK(x.find("<error message=\"the scenario did not run\">") != std::string::npos);
    CHECK(x.find("key &apos;firmware&apos; is missing") != std::string::npos);  // the loader's message, escaped
    // A parser that is not ours reads it, and its counts add up.
    const std::string py = "import sys, xml.etree.ElementTree as E\n"
                           "r = E.parse(sys.argv[1]).getroot()\n"
                           "cases = r.findall('./testsuite/testcase')\n"
                           "f = sum(1 for c in cases if c.find('failure') is not None)\n"
                           "e = sum(1 for c in cases if c.find('error') is not None)\n"
                           "assert int(r.get('tests')) == len(cases) and int(r.get('failures')) == f and int(r.get('errors')) == e, r.attrib\n"
                           "assert f >= 1 and e == 1 and len(r.findall('testsuite')) == 3\n";
    std::ofstream(scratch() / "junit_check.py") << py;
    CHECK(std::system(("/usr/bin/python3 " + (scratch() / "junit_check.py").string() + " " + j1.string()).c_str()) == 0);
}

TEST_CASE("check: --junit into a folder that does not exist is an error naming it") {
    const Out r = check((fs::path(EMU_SOURCE_DIR) / "scenarios" / "selftest.yaml").string() +
                        " --set duration_s=1 --junit /nonexistent-dir/report.xml");
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("--junit /nonexistent-dir/report.xml") != std::string::npos);
}
