// SpillSort: records in any order come back in (time, sequence) order with their bytes, through
// more runs than it merges at once (the cascade), and leave no run file behind.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "emu/sim/spill_sort.hpp"
#include "support/scratch.hpp"

namespace fs = std::filesystem;

TEST_CASE("spill sort: 5000 records through 715 runs come back sorted, and the run files are gone") {
    const fs::path dir = emu::test::scratch_folder("spill");
    std::mt19937_64 rng(7);
    std::vector<std::tuple<std::uint64_t, std::uint64_t, std::string>> want;
    emu::sim::SpillSort s((dir / "t").string(), 7);
    for (std::uint64_t seq = 0; seq < 5000; ++seq) {
        const std::uint64_t t = rng() % 300;  // many equal times: the sequence decides
        const std::string data(rng() % 5, static_cast<char>('a' + seq % 26));
        want.emplace_back(t, seq, data);
        s.push(t, seq, data);
    }
    CHECK(s.runs() == 5000 / 7);
    std::sort(want.begin(), want.end());
    std::vector<std::pair<std::uint64_t, std::string>> got;
    s.drain([&](std::uint64_t t, const std::string& d) { got.emplace_back(t, d); });
    REQUIRE(got.size() == want.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
        CAPTURE(i);
        CHECK(got[i].first == std::get<0>(want[i]));
        CHECK(got[i].second == std::get<2>(want[i]));
    }
    CHECK(s.runs() == 0);
    CHECK(fs::is_empty(dir));
}
