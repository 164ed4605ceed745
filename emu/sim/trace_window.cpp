#include "trace_window.hpp"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include <fmt/format.h>

namespace emu::sim {

namespace {
bool parse_seconds(const std::string& s, double& v) {
    if (s.empty()) return false;
    char* end = nullptr;
    v = std::strtod(s.c_str(), &end);
    return end == s.c_str() + s.size() && std::isfinite(v);
}
}  // namespace

TraceWindow parse_trace_window(const std::string& text) {
    const auto bad = [&](const std::string& why) {
        return std::invalid_argument(fmt::format(
            "--trace-window '{}': {} (expected FROM:TO in seconds with 0 <= FROM < TO, e.g. 10:20)", text, why));
    };
    const auto colon = text.find(':');
    if (colon == std::string::npos) throw bad("no ':'");
    double from = 0, to = 0;
    if (!parse_seconds(text.substr(0, colon), from)) throw bad("FROM is not a number");
    if (!parse_seconds(text.substr(colon + 1), to)) throw bad("TO is not a number");
    if (from < 0) throw bad("FROM is negative");
    if (!(to > from)) throw bad("TO is not after FROM");
    if (to > 1e6) throw bad("TO is past 10^6 s");
    TraceWindow w;
    w.from_ps = static_cast<std::uint64_t>(std::llround(from * 1e12));
    w.to_ps = static_cast<std::uint64_t>(std::llround(to * 1e12));
    return w;
}

}  // namespace emu::sim
