// libFuzzer target: the scenario loader (tools/emu/scenario.hpp load_scenario: YAML, include:,
// --set, every key's reader). An input is up to three parts separated by a line "%%":
//   the scenario file (main.yaml) %% a file it may include (inc.yaml) %% --set values, one a line.
// They are written to a private folder that also holds calibration/seed_board.json (so the
// shipped scenarios' analysis.calibration resolves) and fw.so (given as --firmware, so the
// loader needs no built firmware). The only error allowed out is ScenarioError.
// tests/fuzz/corpus/scenario/ holds scenarios/*.yaml and a few include/--set combinations.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "fuzz_input.hpp"
#include "tools/emu/scenario.hpp"

#ifndef EMU_SOURCE_DIR
#error "EMU_SOURCE_DIR: the source tree, for scenarios/calibration/seed_board.json"
#endif

namespace {

std::vector<std::string> split_parts(const std::string& in) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    while (parts.size() < 2) {
        const std::size_t p = in.find("\n%%\n", start);
        if (p == std::string::npos) break;
        parts.push_back(in.substr(start, p + 1 - start));
        start = p + 4;
    }
    parts.push_back(in.substr(start));
    return parts;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    namespace fs = std::filesystem;
    const std::string& dir = emu::fuzz::scratch_dir();
    fs::create_directories(dir + "/calibration");
    fs::copy_file(EMU_SOURCE_DIR "/scenarios/calibration/seed_board.json", dir + "/calibration/seed_board.json",
                  fs::copy_options::overwrite_existing);
    emu::fuzz::write_scratch("fw.so", "");
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::vector<std::string> parts = split_parts(std::string(reinterpret_cast<const char*>(data), size));
    const std::string main_path = emu::fuzz::write_scratch("main.yaml", parts[0]);
    emu::fuzz::write_scratch("inc.yaml", parts.size() > 1 ? parts[1] : std::string());
    std::vector<std::string> sets;
    if (parts.size() > 2) {
        std::size_t start = 0;
        const std::string& s = parts[2];
        while (start < s.size()) {
            std::size_t nl = s.find('\n', start);
            if (nl == std::string::npos) nl = s.size();
            sets.push_back(s.substr(start, nl - start));
            start = nl + 1;
        }
    }
    try {
        (void)emu::cli::load_scenario(main_path, emu::fuzz::scratch_dir() + "/fw.so", sets);
    } catch (const emu::cli::ScenarioError&) {
    }
    return 0;
}
