// What the decode tests read back from a decoded log: the tick numbers of a region, tick number
// ranges to compare them with, and every damage report as text for INFO/CHECK.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "tools/host/log_decode.hpp"

namespace test_decode {

using Ticks = std::vector<std::uint32_t>;

// The tick numbers decoded in one region, in order.
inline Ticks numbers(const emu::host::SensorLog& s) {
    Ticks v;
    for (const auto& t : s.ticks) v.push_back(t.tick);
    return v;
}

// a, a + 1, ..., b.
inline Ticks range(std::uint32_t a, std::uint32_t b) {
    Ticks v;
    for (std::uint32_t k = a; k <= b; ++k) v.push_back(k);
    return v;
}

// `all` without the numbers in `drop`, order kept.
inline Ticks without(const Ticks& all, const Ticks& drop) {
    Ticks v;
    for (auto k : all)
        if (std::find(drop.begin(), drop.end(), k) == drop.end()) v.push_back(k);
    return v;
}

// Every damage report, one a line: "region@offset: what".
inline std::string all_damage(const emu::host::DecodedLog& log) {
    std::string s;
    for (const auto& d : log.damaged) s += d.region + "@" + std::to_string(d.offset) + ": " + d.what + "\n";
    return s;
}

}  // namespace test_decode
