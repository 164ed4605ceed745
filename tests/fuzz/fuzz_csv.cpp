// libFuzzer target: the PC side's CSV readers (tools/host/csv.hpp read_csv, imu_series.hpp
// read_imu_csv, metrics.hpp read_truth_csv) on one file. Each may throw only CsvError (a bad
// file, line, column or number, named); anything else escaping is a finding.
// tests/fuzz/corpus/csv/ holds heads of a run's imu.csv, truth.csv and ticks.csv.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "tools/host/csv.hpp"
#include "tools/host/imu_series.hpp"
#include "tools/host/metrics.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace emu::host;
    const std::string path = emu::fuzz::write_scratch("input.csv", data, size);
    try {
        const CsvTable t = read_csv(path);
        for (const auto& c : t.columns) (void)t.values(c);
    } catch (const CsvError&) {
    }
    try {
        (void)read_imu_csv(path);
    } catch (const CsvError&) {
    }
    try {
        (void)read_truth_csv(path);
    } catch (const CsvError&) {
    }
    return 0;
}
