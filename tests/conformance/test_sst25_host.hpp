// An SPI master for the SST25VF064C conformance tests: a CS# net the flash listens to and an
// emu::SpiBus, driven at simulated time. Each byte takes 8 SCK periods; the bus checks the
// clock against the part's limit for the instruction (33 MHz for 03h, 80 MHz otherwise).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <systemc>

#include "models/chips/sst25vf064c.hpp"
#include "models/core/diagnostics.hpp"
#include "models/core/net.hpp"
#include "models/core/spi.hpp"

namespace emu::conformance {

struct Sst25Rig {
    emu::Diagnostics diag;
    emu::Net sck{"SCK", false, &diag}, mosi{"MOSI", false, &diag}, miso{"MISO", false, &diag};
    emu::Net cs{"FLASH_CS", true, &diag};
    emu::SpiBus bus{"flash_spi", &sck, &mosi, &miso};
    emu::chips::Sst25vf064c flash{"sst25vf064c", diag};
    int cs_driver;
    double sck_hz = 20e6;
    sc_core::sc_time t = sc_core::sc_time(1, sc_core::SC_MS);

    Sst25Rig() {
        sck.attach(&bus);
        bus.add_target(&flash, &cs);
        cs_driver = cs.add_driver("host.cs");
        cs.drive(cs_driver, emu::Net::Drive::high, t);
    }
    void clock(double hz) {
        sck_hz = hz;
        bus.set_clocking(0, hz);
    }
    void select() {
        t += sc_core::sc_time(50, sc_core::SC_NS);  // CE# setup
        cs.drive(cs_driver, emu::Net::Drive::low, t);
    }
    void deselect() {
        t += sc_core::sc_time(50, sc_core::SC_NS);
        cs.drive(cs_driver, emu::Net::Drive::high, t);
        t += sc_core::sc_time(100, sc_core::SC_NS);  // CE# high time between instructions
    }
    std::uint8_t x(std::uint8_t out) {
        t += sc_core::sc_time(8.0 / sck_hz, sc_core::SC_SEC);
        int selected = 0;
        return bus.exchange(out, true, true, t, selected);
    }
    void wait_us(double us) { t += sc_core::sc_time(us, sc_core::SC_US); }

    // Findings that say the driver misused the part (everything at warning or error level),
    // plus SPI protocol violations.
    std::vector<std::string> misuse() const {
        std::vector<std::string> out;
        for (const auto& f : diag.findings())
            if (f.severity != emu::Severity::info) out.push_back(f.code + ": " + f.message);
        for (const auto& v : bus.violations()) out.push_back("spi " + v.code + ": " + v.what);
        return out;
    }
};

}  // namespace emu::conformance
