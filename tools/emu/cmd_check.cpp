// `emu check A.yaml B.yaml ...`: runs each scenario as `emu run` in its own process (SystemC
// elaborates once per process), up to -j at a time, and reports each one's checks in the order
// given, so that the output of -j 4 is that of -j 1 line for line.
#include "cmd_check.hpp"
#include "tools/host/process_pool.hpp"
#include "tools/host/spawn.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace emu::cli {
namespace {

namespace fs = std::filesystem;

struct Options {
    std::vector<std::string> scenarios, sets;
    unsigned jobs = 1;
    std::string junit;  // --junit FILE ("" = none)
};

// What --junit writes for one scenario: a testsuite with a testcase per check.
struct CheckCase {
    std::string name;
    bool pass = true;
    std::string message;  // a failure's one line: value and limit
    std::string detail;   // its why
};
struct SuiteResult {
    std::string scenario;
    std::vector<CheckCase> checks;
    std::string error;       // the scenario did not run: what it said
    std::string run_failed;  // ok false with every check passing: the run's own errors
};

// One scenario's run: where its outputs and its stderr go, and how it ended.
struct Job {
    std::string scenario;
    fs::path out;        // --out of the child, removed once reported
    fs::path err;        // the child's stderr, replayed when the job is reported
    int exit_code = -1;
    std::string spawn_error;
};

// Prints what a serial run would have printed for this job: the child's stderr, then one
// PASS/FAIL/ERROR line. Returns the job's contribution to the exit code (0, 1 or 2).
int report(const Job& job, SuiteResult& suite) {
    suite.scenario = job.scenario;
    std::fputs(job.spawn_error.c_str(), stderr);
    std::string child_stderr;
    {
        std::ifstream e(job.err);
        std::stringstream ss;
        ss << e.rdbuf();
        child_stderr = ss.str();
        std::fputs(child_stderr.c_str(), stderr);
    }
    std::fflush(stderr);
    int worst = 0;
    const auto finish = [&] {
        std::fflush(stdout);
        std::error_code ec;
        fs::remove_all(job.out, ec);
        fs::remove(job.err, ec);
        return worst;
    };
    if (job.exit_code == 2 || job.exit_code < 0) {
        std::printf("ERROR %s: the scenario did not run (see the message above)\n", job.scenario.c_str());
        suite.error = job.spawn_error + host::without_asan_stack_warning(child_stderr);
        if (suite.error.empty()) suite.error = "the scenario did not run";
        worst = 2;
        return finish();
    }
    std::ifstream f(job.out / "summary.json");
    nlohmann::ordered_json s;
    try {
        f >> s;
    } catch (const std::exception&) {
        std::printf("ERROR %s: no summary.json\n", job.scenario.c_str());
        suite.error = "no summary.json\n" + host::without_asan_stack_warning(child_stderr);
        worst = 2;
        return finish();
    }
    int failed = 0, total = 0;
    std::string why;
    for (const auto& [name, c] : s["checks"].items()) {
        ++total;
        CheckCase cc;
        cc.name = name;
        cc.pass = c["pass"].get<bool>();
        if (!cc.pass) {
            cc.message = fmt::format("{} (limit {})",
                                     c["value"].is_number() ? fmt::format("{:g}", c["value"].get<double>()) : "not measured",
                                     c["threshold"].is_number() ? fmt::format("{:g}", c["threshold"].get<double>()) : "none");
            cc.detail = c["why"].get<std::string>() +
                        (c.contains("first_t_s") ? fmt::format(" (first at t={:.6f} s)", c["first_t_s"].get<double>()) : "");
        }
        suite.checks.push_back(cc);
        if (c["pass"].get<bool>()) continue;
        ++failed;
        why += fmt::format("\n    {}: {}{}", name, c["why"].get<std::string>(),
                           c.contains("first_t_s") ? fmt::format(" (first at t={:.6f} s)", c["first_t_s"].get<double>()) : "");
    }
    const bool ok = s["ok"].get<bool>();
    if (!ok && failed == 0) suite.run_failed = "the run itself found errors: see its summary.json (findings)";
    if (ok)
        std::printf("PASS  %s (%d check%s)\n", job.scenario.c_str(), total, total == 1 ? "" : "s");
    else
        std::printf("FAIL  %s: %d of %d checks failed%s%s\n", job.scenario.c_str(), failed, total,
                    failed == 0 ? " (the run itself found errors: see its summary.json)" : "", why.c_str());
    worst = ok ? 0 : 1;
    return finish();
}

std::string xml_escape(const std::string& in) {
    std::string out;
    for (const char ch : in) {
        switch (ch) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        case '\'': out += "&apos;"; break;
        default:
            // XML 1.0 allows no control characters but tab, newline and carriage return.
            if (static_cast<unsigned char>(ch) < 0x20 && ch != '\t' && ch != '\n' && ch != '\r') out += '?';
            else out += ch;
        }
    }
    return out;
}

// JUnit XML as CI systems render it (Jenkins, GitLab, GitHub's test reporters): a testsuite per
// scenario, a testcase per check; a scenario that did not run is one testcase with <error>.
// No times or host names: the file is the same for any -j and on every machine.
std::string junit_xml(const std::vector<SuiteResult>& suites) {
    int tests = 0, failures = 0, errors = 0;
    std::string body;
    for (const auto& s : suites) {
        const std::string cls = xml_escape(fs::path(s.scenario).stem().string());
        std::string cases;
        int t = 0, f = 0, e = 0;
        if (!s.error.empty()) {
            ++t, ++e;
            cases += fmt::format("    <testcase classname=\"{}\" name=\"run\">\n      <error message=\"the scenario did not "
                                 "run\">{}</error>\n    </testcase>\n",
                                 cls, xml_escape(s.error));
        }
        for (const auto& c : s.checks) {
            ++t;
            if (c.pass) {
                cases += fmt::format("    <testcase classname=\"{}\" name=\"{}\"/>\n", cls, xml_escape(c.name));
                continue;
            }
            ++f;
            cases += fmt::format("    <testcase classname=\"{}\" name=\"{}\">\n      <failure message=\"{}\">{}</failure>\n"
                                 "    </testcase>\n",
                                 cls, xml_escape(c.name), xml_escape(c.message), xml_escape(c.detail));
        }
        if (!s.run_failed.empty()) {
            ++t, ++f;
            cases += fmt::format("    <testcase classname=\"{}\" name=\"run\">\n      <failure message=\"{}\"/>\n"
                                 "    </testcase>\n",
                                 cls, xml_escape(s.run_failed));
        }
        body += fmt::format("  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"{}\">\n{}  </testsuite>\n",
                            xml_escape(s.scenario), t, f, e, cases);
        tests += t, failures += f, errors += e;
    }
    return fmt::format("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"emu check\" tests=\"{}\" "
                       "failures=\"{}\" errors=\"{}\">\n{}</testsuites>\n",
                       tests, failures, errors, body);
}

int run_check(const Options& o) {
    const std::string exe = host::self_exe();
    std::vector<Job> jobs(o.scenarios.size());
    const std::string base = fmt::format("{}/emu-check-{}", fs::temp_directory_path().string(), getpid());
    for (std::size_t i = 0; i < jobs.size(); ++i) {
        jobs[i].scenario = o.scenarios[i];
        // The index keeps two scenarios of the same name (a/walk.yaml, b/walk.yaml) apart.
        const std::string stem = fmt::format("{}-{}-{}", base, i, fs::path(o.scenarios[i]).stem().string());
        jobs[i].out = stem;
        jobs[i].err = stem + ".stderr";
    }
    int worst = 0;
    std::vector<SuiteResult> suites(jobs.size());
    const auto make = [&](std::size_t i) {
        host::PoolTask t;
        t.args = {exe, "run", jobs[i].scenario, "-q", "--out", jobs[i].out.string()};
        for (const auto& set : o.sets) t.args.insert(t.args.end(), {"--set", set});
        t.stderr_path = jobs[i].err.string();
        return t;
    };
    const auto done = [&](std::size_t i, const host::PoolEnd& end) {
        Job& job = jobs[i];
        // A child a signal ended did not run to its end: bad input's ERROR, as before.
        job.exit_code = end.exit_code >= 128 ? 2 : end.exit_code;
        if (!end.spawn_error.empty()) {
            job.spawn_error = fmt::format("emu check: {}\n", end.spawn_error);
            job.exit_code = 2;
        }
        const int w = report(job, suites[i]);
        if (w == 2 || (w == 1 && worst == 0)) worst = w;
    };
    host::run_pool(jobs.size(), o.jobs, make, done);
    if (!o.junit.empty()) {
        // Written whole beside, then renamed: a reader never sees half a report.
        const std::string tmp = o.junit + fmt::format(".partial-{}", getpid());
        {
            std::ofstream f(tmp, std::ios::binary);
            f << junit_xml(suites);
            if (!f) {
                std::fprintf(stderr, "emu check: --junit %s: cannot write it: %s\n", o.junit.c_str(), std::strerror(errno));
                std::error_code ec;
                fs::remove(tmp, ec);
                return 2;
            }
        }
        std::error_code ec;
        fs::rename(tmp, o.junit, ec);
        if (ec) {
            std::fprintf(stderr, "emu check: --junit %s: %s\n", o.junit.c_str(), ec.message().c_str());
            return 2;
        }
    }
    return worst;
}

}  // namespace

HostCommand add_check_command(CLI::App& app) {
    auto o = std::make_shared<Options>();
    o->jobs = std::max(1u, std::thread::hardware_concurrency());
    auto* sub = app.add_subcommand("check", "Run scenarios and report their expect: checks (exit 1 if any fails).");
    sub->add_option("scenarios", o->scenarios, "Scenario files, e.g. scenarios/*.yaml")->required();
    sub->add_option("--set", o->sets, "Override a key in every scenario, e.g. --set duration_s=10");
    sub->add_option("-j,--jobs", o->jobs,
                    "Scenarios run at once, each in its own process (default: every core, here " +
                        std::to_string(o->jobs) + "); the output is the same for any -j")
        ->check(CLI::Range(1u, 4096u));
    sub->add_option("--junit", o->junit,
                    "Also write FILE as JUnit XML (a testsuite per scenario, a testcase per check, <error> for a "
                    "scenario that did not run), for CI systems' test reports");
    sub->footer("Checks and their meaning: docs/checks.md. Example: emu check scenarios/walk.yaml scenarios/fall_forward.yaml "
                "-j 2 --junit report.xml");
    return {sub, [o] { return run_check(*o); }};
}

}  // namespace emu::cli
