// The logger's firmware parameters (firmware/app/logger_params.h, issue #14 §1): the table the
// module exports, the values the emulator refuses (unknown, out of range) and those the
// firmware's own check refuses, the parts configured as the parameters say, and a reset that
// reloads the module and sets the parameters again before main().
#include <doctest/doctest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "emu/board/imu_board.hpp"
#include "emu/mcu/firmware_module.hpp"
#include "emu/mcu/fw_params.hpp"
#include "support/fw_harness.hpp"

using emu::board::ImuBoard;
using emu::board::ImuBoardConfig;
using emu::mcu::FirmwareModule;
using emu::mcu::FwParam;
using emu::mcu::FwParamError;
using emu::test::FwHarness;

namespace {

const std::string kLogger = std::string(EMU_FIRMWARE_DIR) + "/logger.so";

const FwParam* find(const std::vector<FwParam>& t, const std::string& name) {
    for (const auto& p : t)
        if (p.name == name) return &p;
    return nullptr;
}

// What set_params throws for these values (FwParamError), with the parameter it names.
FwParamError refusal(const emu::mcu::FwParamValues& v) {
    FirmwareModule fw(kLogger, nullptr);
    fw.load();
    try {
        fw.set_params(v);
    } catch (const FwParamError& e) {
        return e;
    }
    FAIL("set_params accepted the values");
    return FwParamError("", "", "");
}

// Sample counts of the accelerometer region's tick records (docs/formats.md: A5 tick with its
// count in byte 4 b5..0, then the samples; A6 gap, A7 event: one record).
std::vector<int> accel_counts(const std::vector<std::uint8_t>& img) {
    std::vector<int> out;
    for (std::uint32_t a = 0x400001; a + 6 <= 0x800000;) {
        const std::uint8_t m = img[a];
        if (m == 0xA5) {
            const int n = img[a + 4] & 0x3F;
            out.push_back(n);
            a += 6u * (1u + static_cast<std::uint32_t>(n));
        } else if (m == 0xA6 || m == 0xA7) {
            a += 6;
        } else {
            break;
        }
    }
    return out;
}

}  // namespace

TEST_CASE("fw params: the logger's table is read from the module - names, kinds, defaults, limits, units") {
    FirmwareModule fw(kLogger, nullptr);
    fw.load();
    const auto t = emu::mcu::read_fw_params(fw);
    std::vector<std::string> names;
    for (const auto& p : t) names.push_back(p.name);
    CHECK(names == std::vector<std::string>{"accel_bus", "accel_odr_hz", "accel_range_g", "accel_fifo_mode",
                                            "accel_fifo_watermark", "gyro_rate_hz", "gyro_range_dps", "gyro_dlpf_hz",
                                            "tick_pr1", "flash_write", "erase_at_start"});
    const FwParam* odr = find(t, "accel_odr_hz");
    REQUIRE(odr);
    CHECK(odr->kind == FwParam::Kind::real);
    CHECK(odr->default_value == 100);
    CHECK(odr->unit == "Hz");
    CHECK(odr->choices == std::vector<double>{800, 400, 200, 100, 50, 12.5, 6.25, 1.56});
    CHECK(odr->accepts(12.5));
    CHECK_FALSE(odr->accepts(150));
    const FwParam* bus = find(t, "accel_bus");
    REQUIRE(bus);
    CHECK(bus->kind == FwParam::Kind::word);
    CHECK(bus->words == std::vector<std::string>{"mcu", "gyro_aux"});
    CHECK(bus->text(1) == "gyro_aux");
    const FwParam* pr = find(t, "tick_pr1");
    REQUIRE(pr);
    CHECK(pr->kind == FwParam::Kind::integer);
    CHECK(pr->default_value == 3276);
    CHECK(pr->min == 327);
    CHECK(pr->max == 65535);
    CHECK_FALSE(pr->accepts(3276.5));
    CHECK(find(t, "erase_at_start")->kind == FwParam::Kind::boolean);
    // A module that declares none has an empty table.
    FirmwareModule sampler(std::string(EMU_FIRMWARE_DIR) + "/sampler.so", nullptr);
    sampler.load();
    CHECK(emu::mcu::read_fw_params(sampler).empty());
}

TEST_CASE("fw params: an unknown name, a value out of range and a value the firmware refuses are errors naming it") {
    const auto unknown = refusal({{"accel_odr", 200}});
    CHECK(unknown.param == "accel_odr");
    CHECK(std::string(unknown.what()).find("no parameter 'accel_odr'; its parameters: accel_bus, accel_odr_hz") !=
          std::string::npos);

    const auto range = refusal({{"accel_range_g", 3}});
    CHECK(range.param == "accel_range_g");
    CHECK(range.why == "expected one of 2, 4, 8 g");
    const auto pr = refusal({{"tick_pr1", 70000}});
    CHECK(pr.why.find("from 327 to 65535") != std::string::npos);

    // 1 kHz / 300 Hz is no whole SMPLRT_DIV + 1: the firmware's check (logger_params_check).
    const auto rate = refusal({{"gyro_rate_hz", 300}});
    CHECK(rate.param == "gyro_rate_hz");
    CHECK(rate.why.find("1 kHz / (SMPLRT_DIV + 1)") != std::string::npos);
    CHECK(std::string(rate.what()).find("gyro_rate_hz = 300") != std::string::npos);  // the values it saw
    // 2 kHz is 8 kHz / 4, but only with DLPF_CFG 0 (256 Hz); and then too many for the FIFO per tick.
    const auto fast = refusal({{"gyro_dlpf_hz", 256}, {"gyro_rate_hz", 2000}});
    CHECK(fast.why.find("512-byte FIFO") != std::string::npos);
    const auto odr = refusal({{"accel_odr_hz", 400}});
    CHECK(odr.param == "accel_odr_hz");
    CHECK(odr.why.find("32-sample FIFO") != std::string::npos);
    // ... unless the tick is shorter: 400 Hz for 0.05 s is 20 samples.
    FirmwareModule fw(kLogger, nullptr);
    fw.load();
    CHECK_NOTHROW(fw.set_params({{"accel_odr_hz", 400}, {"tick_pr1", 1637}}));
    const auto aux_fifo = refusal({{"accel_bus", 1}, {"accel_fifo_watermark", 8}});
    CHECK(aux_fifo.param == "accel_fifo_watermark");
}

TEST_CASE("fw params: accel 200 Hz, +-8 g, fill mode with a watermark - the parts get those registers, 20 samples a tick") {
    FwHarness h("logger", {{"accel_odr_hz", 200}, {"accel_range_g", 8}, {"accel_fifo_mode", 1}, {"accel_fifo_watermark", 12},
                           {"gyro_range_dps", 2000}, {"gyro_dlpf_hz", 98}, {"gyro_rate_hz", 125}});
    emu::ImuStimulus at_rest;
    ImuBoard board(*h.mcu, h.diag, h.trace, at_rest, ImuBoardConfig{});
    h.run_for(2.05);
    CHECK(board.accel.peek(emu::chips::Mma8451q::CTRL_REG1) == ((2 << 3) | 1));  // DR 2: 200 Hz, ACTIVE
    CHECK(board.accel.peek(emu::chips::Mma8451q::XYZ_DATA_CFG) == 2);          // FS 2: +-8 g
    CHECK(board.accel.peek(emu::chips::Mma8451q::F_SETUP) == (0x80 | 12));     // F_MODE 10 fill, F_WMRK 12
    const sc_core::sc_time now = sc_core::sc_time_stamp();
    CHECK(board.gyro.peek(emu::chips::imu3000_reg::SMPLRT_DIV, now) == 7);         // 1 kHz / 8
    CHECK(board.gyro.peek(emu::chips::imu3000_reg::DLPF_FS, now) == ((3 << 3) | 2));  // FS_SEL 3, DLPF_CFG 2
    CHECK(board.gyro.nominal_sample_rate_hz() == 125);
    const auto n = accel_counts(board.flash.image());
    REQUIRE(n.size() >= 19);
    // The seed board's accelerometer runs 10 % fast: 22 a tick at 200 Hz (11 at 100 Hz).
    for (std::size_t i = 2; i < n.size(); ++i) {
        CHECK(n[i] >= 20);
        CHECK(n[i] <= 23);
    }
    CHECK(h.diag.errors() == 0);
}

TEST_CASE("fw params: a software reset reloads the module and sets the parameters again before main()") {
    // logger_test_reset resets itself at tick 20 of its first boot; 200 Hz must hold after it.
    FwHarness h("logger_test_reset", {{"accel_odr_hz", 200}, {"tick_pr1", 1637}});
    emu::ImuStimulus at_rest;
    ImuBoard board(*h.mcu, h.diag, h.trace, at_rest, ImuBoardConfig{});
    h.run_for(2.55);
    CHECK(h.mcu->cpu.firmware().loads() == 2);
    const auto t = emu::mcu::read_fw_params(h.mcu->cpu.firmware());  // the reloaded module's globals
    const FwParam* odr = find(t, "accel_odr_hz");
    const FwParam* pr = find(t, "tick_pr1");
    REQUIRE(odr);
    REQUIRE(pr);
    CHECK(*static_cast<const double*>(odr->address) == 200);
    CHECK(*static_cast<const std::int32_t*>(pr->address) == 1637);
    CHECK(board.accel.odr_hz() == 200);
    const auto n = accel_counts(board.flash.image());
    REQUIRE(n.size() > 25);  // ticks of both boots (0.05 s each)
    for (std::size_t i = n.size() - 5; i < n.size(); ++i) CHECK(n[i] >= 10);  // 200 Hz x 0.05 s, after the reset
    CHECK(h.mcu->cpu.stats().resets == 1);
}
