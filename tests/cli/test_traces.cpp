// Traces (issue #15 item 4): the files do not depend on how much the writers keep in memory
// (--trace-spill), --trace-window cuts the same changes out of the run, trace.json's slices
// all close and carry their args, sigrok-cli reads every 1-bit change of trace_logic.vcd,
// GTKWave's vcd2fst/fst2vcd round trip keeps every change of trace.vcd, and docs/scenarios.md
// lists exactly the signals of walk.yaml's trace.
#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/run_emu.hpp"
#include "support/scratch.hpp"

namespace fs = std::filesystem;

namespace {

fs::path scratch() { return emu::test::scratch_folder("traces"); }
const std::string kWalk = std::string(EMU_SOURCE_DIR) + "/scenarios/walk.yaml";

std::string read_file(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

// Runs walk.yaml with the PC side off: its checks then fail (exit 1, "not measured"), the
// files are written all the same.
fs::path run_walk(const std::string& name, const std::string& args) {
    const fs::path out = scratch() / name;
    fs::remove_all(out);
    const auto r = emu::test::run_emu_in("run " + kWalk + " -q --set analysis.enabled=false --out " + out.string() +
                                             " " + args,
                                         scratch());
    CAPTURE(r.output);
    REQUIRE((r.exit_code == 0 || r.exit_code == 1));
    REQUIRE(fs::exists(out / "summary.json"));
    return out;
}

bool have(const char* tool) { return std::system((std::string("command -v ") + tool + " >/dev/null 2>&1").c_str()) == 0; }

// A VCD read the simple way: per signal, its value changes (t_ns, value), repeats dropped.
struct Vcd {
    struct Sig {
        std::string path;  // scopes below the top one and the name: "cpu.ipl", "pins.SCK1"
        std::string name;  // the name alone, "[n]" joined: "cpu_ipl[0]" (what sigrok shows)
        int width = 0;
        std::vector<std::pair<std::uint64_t, std::string>> changes;
    };
    std::map<std::string, Sig> by_id;
    std::uint64_t t0 = 0;
    bool have_t0 = false;

    explicit Vcd(const std::string& text, bool x_is_0 = false) {
        std::istringstream in(text);
        std::vector<std::string> scope;
        std::string tok;
        std::uint64_t t = 0;
        auto until_end = [&]() {
            std::vector<std::string> v;
            while (in >> tok && tok != "$end") v.push_back(tok);
            return v;
        };
        auto set = [&](const std::string& id, std::string v) {
            auto it = by_id.find(id);
            REQUIRE_MESSAGE(it != by_id.end(), "unknown id " << id);
            if (x_is_0) std::replace(v.begin(), v.end(), 'x', '0');
            if (v.find_first_not_of('x') == std::string::npos) v = "x";
            if (v.size() > 1) {  // a vector: without leading zeros
                const auto nz = v.find_first_not_of('0');
                v = nz == std::string::npos ? "0" : v.substr(nz);
            }
            auto& ch = it->second.changes;
            if (ch.empty() || ch.back().second != v) {
                if (!ch.empty() && ch.back().first == t) ch.back().second = v;  // the last value at t counts
                else ch.emplace_back(t, v);
            }
        };
        while (in >> tok) {
            if (tok == "$scope") {
                const auto v = until_end();
                scope.push_back(v.at(1));
            } else if (tok == "$upscope") {
                until_end();
                scope.pop_back();
            } else if (tok == "$var") {
                const auto v = until_end();
                Sig s;
                s.width = std::stoi(v.at(1));
                for (std::size_t i = 3; i < v.size(); ++i) s.name += v[i];
                for (std::size_t i = 1; i < scope.size(); ++i) s.path += scope[i] + ".";
                s.path += s.name;
                by_id[v.at(2)] = s;
            } else if (tok == "$dumpvars" || tok == "$end") {
            } else if (tok[0] == '$') {
                until_end();
            } else if (tok[0] == '#') {
                t = std::stoull(tok.substr(1));
                if (!have_t0) t0 = t, have_t0 = true;
            } else if (tok[0] == 'b' || tok[0] == 'B') {
                std::string id;
                in >> id;
                set(id, tok.substr(1));
            } else {
                set(tok.substr(1), tok.substr(0, 1));
            }
        }
    }
    std::map<std::string, const Sig*> by(bool path) const {
        std::map<std::string, const Sig*> m;
        for (const auto& [id, s] : by_id) m[path ? s.path : s.name] = &s;
        return m;
    }
};

}  // namespace

TEST_CASE("traces: the files are the same bytes whatever the writers keep in memory") {
    // --trace-spill 3: a sorted run spilled every 3 changes (thousands of runs, merged in two
    // levels); 10^9: all in memory, one sort.
    const fs::path a = run_walk("spill-3", "--set duration_s=3 --trace vcd,logic,perfetto --trace-spill 3");
    const fs::path b = run_walk("spill-all", "--set duration_s=3 --trace vcd,logic,perfetto --trace-spill 1000000000");
    for (const char* f : {"trace.vcd", "trace_logic.vcd", "trace.json"}) {
        CAPTURE(f);
        const std::string x = read_file(a / f);
        CHECK(x.size() > 10000);
        CHECK(x == read_file(b / f));
    }
    for (const auto& e : fs::directory_iterator(a)) CHECK(e.path().filename().string().find(".run") == std::string::npos);
}

TEST_CASE("traces: --trace-window FROM:TO has the values at FROM and the same changes as the whole run") {
    const fs::path all = run_walk("window-all", "--set duration_s=3 --trace vcd,perfetto");
    const fs::path win = run_walk("window-1-2", "--set duration_s=3 --trace vcd,perfetto --trace-window 1:2");
    const Vcd va(read_file(all / "trace.vcd")), vw(read_file(win / "trace.vcd"));
    CHECK(vw.t0 == 1000000000u);
    const auto ma = va.by(true), mw = vw.by(true);
    CHECK(mw.size() >= 10);
    std::size_t compared = 0;
    for (const auto& [name, s] : ma) {
        CAPTURE(name);
        // What the whole run says from FROM (its value then, as a change at FROM) to TO.
        std::vector<std::pair<std::uint64_t, std::string>> want;
        for (const auto& c : s->changes) {
            if (c.first <= 1000000000u) want.assign(1, {1000000000u, c.second});
            else if (c.first <= 2000000000u) want.push_back(c);
        }
        if (s->changes.front().first > 2000000000u) {
            CHECK(mw.count(name) == 0);  // it first changes after the window
            continue;
        }
        REQUIRE(mw.count(name) == 1);
        auto got = mw.at(name)->changes;
        if (want.front().second == "x") want.erase(want.begin());
        if (!got.empty() && got.front().second == "x") got.erase(got.begin());
        CHECK(got == want);
        compared += got.size();
    }
    CHECK(compared > 100);
    // trace.json: every event inside the window.
    const auto j = nlohmann::json::parse(read_file(win / "trace.json"));
    std::size_t events = 0;
    for (const auto& e : j["traceEvents"]) {
        if (e["ph"] == "M") continue;
        ++events;
        CHECK(e["ts"].get<double>() >= 1e6);
        CHECK(e["ts"].get<double>() <= 2e6);
    }
    CHECK(events > 100);
}

TEST_CASE("traces: a bad --trace-window or --trace-spill is exit 2 naming what is valid") {
    for (const std::string w : {"2", "2:1", "1:1", "a:2", "-1:2", "1:2x"}) {
        CAPTURE(w);
        const auto r = emu::test::run_emu_in(
            "run " + kWalk + " -q --trace vcd --trace-window " + w + " --out " + (scratch() / "bad").string(), scratch());
        CHECK(r.exit_code == 2);
        CHECK(r.output.find("expected FROM:TO in seconds with 0 <= FROM < TO") != std::string::npos);
    }
    auto r = emu::test::run_emu_in("run " + kWalk + " -q --trace-window 1:2 --out " + (scratch() / "bad").string(),
                                   scratch());
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("--trace-window needs --trace") != std::string::npos);
    r = emu::test::run_emu_in("run " + kWalk + " -q --trace vcd --trace-spill 0 --out " + (scratch() / "bad").string(),
                              scratch());
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("1 or more") != std::string::npos);
    CHECK_FALSE(fs::exists(scratch() / "bad"));
}

TEST_CASE("traces: trace.json closes every slice, carries args, and has the findings as instant events") {
    // SCL held low for half a second: the firmware's I2C transfers fail, findings follow.
    const fs::path out = run_walk("json", "--set duration_s=3 --trace perfetto "
                                          "--set 'faults=[{kind: i2c_scl_low, from_s: 1.0, to_s: 1.5}]'");
    const auto j = nlohmann::json::parse(read_file(out / "trace.json"));
    const auto summary = nlohmann::json::parse(read_file(out / "summary.json"));
    std::map<int, std::string> track;
    std::map<int, std::vector<nlohmann::json>> open;
    std::map<std::string, nlohmann::json> first;  // "track/name" -> its first B
    std::size_t slices = 0, instants = 0;
    double last_ts = 0;
    for (const auto& e : j["traceEvents"]) {
        const std::string ph = e["ph"];
        if (ph == "M") {
            if (e.contains("tid")) track[e["tid"].get<int>()] = e["args"]["name"];
            continue;
        }
        const int tid = e["tid"];
        REQUIRE(track.count(tid) == 1);
        CHECK(e["ts"].get<double>() >= last_ts);  // sorted by time
        last_ts = e["ts"].get<double>();
        if (ph == "B") {
            open[tid].push_back(e);
            first.emplace(track[tid] + "/" + e["name"].get<std::string>(), e);
        } else if (ph == "E") {
            REQUIRE_FALSE(open[tid].empty());  // no end without a begin
            CHECK(open[tid].back()["name"] == e["name"]);
            open[tid].pop_back();
            ++slices;
        } else if (ph == "i") {
            CHECK(track[tid] == "findings");
            CHECK(e["args"].contains("message"));
            ++instants;
        }
    }
    for (const auto& [tid, st] : open) CHECK_MESSAGE(st.empty(), track[tid] << " has a slice left open");
    CHECK(slices > 200);
    CHECK(instants == summary["findings"]["list"].size());
    CHECK(instants > 0);
    REQUIRE(first.count("CPU/T1"));
    CHECK(first["CPU/T1"]["args"]["latency_ns"].get<long>() > 0);
    REQUIRE(first.count("I2C2/transaction"));
    const auto& txn = first["I2C2/transaction"]["args"];
    CHECK(std::regex_match(txn["address"].get<std::string>(), std::regex("0x[0-9A-F]{2}")));
    CHECK(txn.contains("direction"));
    CHECK(txn["bytes_written"].get<int>() + txn["bytes_read"].get<int>() > 0);
    REQUIRE(first.count("flash/busy"));
    CHECK(first["flash/busy"]["args"]["operation"].get<std::string>().size() > 0);
    CHECK(std::regex_match(first["flash/busy"]["args"]["address"].get<std::string>(), std::regex("0x[0-9A-F]{6}")));
}

TEST_CASE("traces: sigrok-cli reads every 1-bit change of trace_logic.vcd") {
    if (!have("sigrok-cli")) {
        WARN_MESSAGE(false, "sigrok-cli not installed (Debian: apt install sigrok-cli): not checked");
        return;
    }
    // sigrok makes samples at the 1 ns timescale (~15 ms of trace per second here): a short window.
    const fs::path out = run_walk("logic", "--set duration_s=2 --trace logic --trace-window 1:1.02");
    const std::string sr = (out / "sigrok.vcd").string();
    REQUIRE(std::system(("sigrok-cli -I vcd -i " + (out / "trace_logic.vcd").string() + " -O vcd > " + sr).c_str()) == 0);
    std::string text = read_file(sr);
    text.erase(0, text.find('$'));  // sigrok-cli puts a "META samplerate" line first
    const Vcd ours(read_file(out / "trace_logic.vcd"), true), theirs(text, true);
    const auto mo = ours.by(false), mt = theirs.by(false);
    CHECK(mo.size() == mt.size());  // every bit a channel, no two with one name
    std::size_t changes = 0;
    for (const auto& [name, s] : mo) {
        CAPTURE(name);
        REQUIRE(mt.count(name) == 1);
        CHECK(s->width == 1);
        std::vector<std::pair<std::uint64_t, std::string>> got;
        for (const auto& c : mt.at(name)->changes) got.emplace_back(c.first + ours.t0, c.second);  // sigrok starts at 0
        CHECK(got == s->changes);
        changes += s->changes.size() - 1;  // not the value at FROM
    }
    MESSAGE("sigrok-cli read " << changes << " changes of " << mo.size() << " 1-bit signals");
    CHECK(changes > 100);
}

TEST_CASE("traces: trace.vcd survives GTKWave's vcd2fst and fst2vcd with every change") {
    if (!have("vcd2fst") || !have("fst2vcd")) {
        WARN_MESSAGE(false, "vcd2fst/fst2vcd not installed (Debian: apt install gtkwave): not checked");
        return;
    }
    const fs::path out = run_walk("fst", "--set duration_s=2 --trace vcd");
    const std::string vcd = (out / "trace.vcd").string(), fst = (out / "trace.fst").string();
    REQUIRE(std::system(("vcd2fst " + vcd + " " + fst + " >/dev/null 2>&1").c_str()) == 0);
    REQUIRE(std::system(("fst2vcd " + fst + " > " + (out / "back.vcd").string() + " 2>/dev/null").c_str()) == 0);
    const Vcd a(read_file(vcd)), b(read_file(out / "back.vcd"));
    const auto ma = a.by(true), mb = b.by(true);
    CHECK(ma.size() == mb.size());
    std::size_t changes = 0;
    for (const auto& [name, s] : ma) {
        CAPTURE(name);
        REQUIRE(mb.count(name) == 1);
        CHECK(mb.at(name)->width == s->width);
        CHECK(mb.at(name)->changes == s->changes);
        changes += s->changes.size();
    }
    CHECK(changes > 1000);
}

TEST_CASE("traces: docs/scenarios.md's trace.vcd table lists exactly the signals of walk.yaml's trace") {
    const fs::path out = run_walk("doc", "--trace vcd");
    std::set<std::pair<std::string, int>> trace;
    for (const auto& [id, s] : Vcd(read_file(out / "trace.vcd")).by_id) trace.emplace(s.path, s.width);
    // The table's rows: | `scope.name` | width | meaning |, between its heading and the next.
    const std::string doc = read_file(std::string(EMU_SOURCE_DIR) + "/docs/scenarios.md");
    const auto from = doc.find("### `trace.vcd`");
    REQUIRE(from != std::string::npos);
    const std::string section = doc.substr(from, doc.find("\n### ", from + 1) - from);
    std::set<std::pair<std::string, int>> table;
    const std::regex row(R"(\n\| `([A-Za-z0-9_#.]+)` \| (\d+) \|)");
    for (std::sregex_iterator it(section.begin(), section.end(), row), end; it != end; ++it)
        table.emplace((*it)[1].str(), std::stoi((*it)[2].str()));
    CHECK(table == trace);
}
