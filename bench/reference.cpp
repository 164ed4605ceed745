// The bench's reference workload: a fixed amount of single-threaded host work, timed in the same
// bench invocation as the emulator runs, so that a speed target is a ratio that holds on a busy
// machine (docs/performance.md, "Issue #12"). It shares no code with emu, so making emu faster
// never moves it. Its mix is the emulator's: a discrete-event queue (the SystemC kernel's
// job), indirect calls through std::function (SFR callbacks), table lookups and branches (the
// CPU's decode), and a little double arithmetic (the chip models and the PC side's filters).
//
// Usage: emu_bench_reference [PASSES, default 5]
// Prints the best pass's wall time in seconds, the best pass's CPU time (what the wall time would
// be with the machine to itself), then the checksum (the same on every machine and every pass).
#include <time.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <queue>
#include <vector>

namespace {

struct Event {
    std::uint64_t t;
    std::uint32_t id;
    bool operator>(const Event& o) const { return t != o.t ? t > o.t : id > o.id; }
};

// 2 M events over 64 sources, each source a std::function that does a little integer and
// floating-point work and schedules its next event: about 0.1 s on the 2-core VM, idle.
std::uint64_t workload() {
    constexpr std::uint32_t kSources = 64;
    constexpr std::uint64_t kEvents = 2'000'000;
    std::vector<std::uint32_t> table(4096);
    for (std::uint32_t i = 0; i < table.size(); ++i) table[i] = i * 2654435761u;
    std::uint64_t state = 0x9e3779b97f4a7c15ull, sum = 0;
    double x = 1.0;
    std::vector<std::function<std::uint64_t(std::uint64_t)>> sources;
    for (std::uint32_t s = 0; s < kSources; ++s)
        sources.emplace_back([s, &table, &state, &x](std::uint64_t t) {
            state ^= state << 13, state ^= state >> 7, state ^= state << 17;  // xorshift64
            const std::uint32_t v = table[(state + s) & 4095];
            x = x * 0.999999 + static_cast<double>(v & 255) * 1e-6;
            return t + 1 + ((v >> 8) & 1023);
        });
    std::priority_queue<Event, std::vector<Event>, std::greater<Event>> queue;
    for (std::uint32_t s = 0; s < kSources; ++s) queue.push({s, s});
    for (std::uint64_t n = 0; n < kEvents; ++n) {
        const Event e = queue.top();
        queue.pop();
        const std::uint64_t next = sources[e.id](e.t);
        sum += next ^ e.id;
        queue.push({next, e.id});
    }
    return sum + static_cast<std::uint64_t>(x * 1e6);
}

}  // namespace

int main(int argc, char** argv) {
    const int passes = argc > 1 ? std::atoi(argv[1]) : 5;
    if (passes < 1) {
        std::fprintf(stderr, "emu_bench_reference: PASSES must be a positive integer, got '%s'\n", argv[1]);
        return 2;
    }
    const auto cpu_s = [] {
        timespec ts{};
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
        return static_cast<double>(ts.tv_sec) + ts.tv_nsec * 1e-9;
    };
    double best_s = 1e300, best_cpu_s = 1e300;
    std::uint64_t check = 0;
    for (int i = 0; i < passes; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = cpu_s();
        check = workload();
        const double c = cpu_s() - c0;
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (s < best_s) best_s = s;
        if (c < best_cpu_s) best_cpu_s = c;
    }
    std::printf("%.6f %.6f %llu\n", best_s, best_cpu_s, static_cast<unsigned long long>(check));
    return 0;
}
