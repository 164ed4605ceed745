// libFuzzer target: the calibration file (tools/host/calibration.hpp read_calibration, which
// parses the JSON and checks its schema through calibration_from_json). The only error allowed
// out is CalibrationError naming the file and key. A calibration read is also applied to one
// sample and written back as JSON (calibration_json), as emu decode and emu tune do.
// tests/fuzz/corpus/calibration/ holds scenarios/calibration/*.json and variants.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "tools/host/calibration.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace emu::host;
    const std::string path = emu::fuzz::write_scratch("cal.json", data, size);
    try {
        const Calibration cal = read_calibration(path);
        ImuSeries s;
        s.samples.resize(1);
        (void)apply_calibration(s, cal);
        (void)calibration_json(cal).dump();
    } catch (const CalibrationError&) {
    }
    return 0;
}
