// SPI at byte level (DESIGN.md, Models): a target sees select, each byte exchanged (full
// duplex, at the simulated time its last bit is sampled) and deselect. Chip select is an
// explicit net: the target listens to it. The master reaches targets through an SpiBus
// attached to its SCK net; only targets whose CS is low take part in an exchange.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <systemc>

#include "net.hpp"

namespace emu {

class SpiTarget {
public:
    virtual ~SpiTarget() = default;
    virtual std::string spi_name() const = 0;
    virtual void spi_select(const sc_core::sc_time& /*t*/) {}
    // One byte, MSB first: the master's byte in, the target's byte out.
    virtual std::uint8_t spi_exchange(std::uint8_t mosi, const sc_core::sc_time& t) = 0;
    virtual void spi_deselect(const sc_core::sc_time& /*t*/) {}
    // SPI mode (CPOL, CPHA) the part samples in, for the master's mode check.
    virtual bool spi_supports_mode(int mode) const { return mode == 0 || mode == 3; }
    // Fastest clock the part accepts for the current command.
    virtual double spi_max_clock_hz() const { return 1e9; }

    // Repeated exchanges in one step (docs/performance.md, issue #12): the master has just
    // exchanged `mosi` (the target answered `miso`) and the firmware repeats that byte every
    // `period`, the next at `first`. How many of the next exchanges (at most max_n) would
    // answer `miso` again and leave the target in the state that n single exchanges leave it
    // in, so that spi_repeat can apply them at once? 0 (the default): none, exchange each.
    virtual std::uint64_t spi_repeatable(std::uint8_t /*mosi*/, std::uint8_t /*miso*/,
                                         const sc_core::sc_time& /*first*/, const sc_core::sc_time& /*period*/,
                                         std::uint64_t /*max_n*/) const {
        return 0;
    }
    // Applies n exchanges of mosi that spi_repeatable allowed.
    virtual void spi_repeat(std::uint8_t /*mosi*/, std::uint64_t /*n*/) {}
};

// A protocol error on the bus: the master's clocking does not suit a selected target, or
// two targets are selected at once.
struct SpiViolation {
    sc_core::sc_time t;
    std::string code;  // "mode", "clock-too-fast", "contention"
    std::string what;
};

class SpiBus : public NetAttachment {
public:
    SpiBus(std::string name, Net* sck, Net* mosi, Net* miso)
        : name_(std::move(name)), sck_(sck), mosi_(mosi), miso_(miso) {}

    // The target listens to cs for select/deselect (active low).
    void add_target(SpiTarget* target, Net* cs);

    const std::string& name() const { return name_; }
    Net* sck() const { return sck_; }
    Net* mosi() const { return mosi_; }
    Net* miso() const { return miso_; }

    // Called by a master whose SCK reaches sck(). mosi_connected: the master's SDO reaches
    // mosi(); miso_connected: its SDI listens to miso(). Returns the byte on MISO (0xFF when no
    // target drives it: the line floats; emu reports it).
    std::uint8_t exchange(std::uint8_t mosi, bool mosi_connected, bool miso_connected,
                          const sc_core::sc_time& t, int& selected_count);

    std::uint64_t bytes() const { return bytes_; }  // bytes clocked on this bus

    // The single selected target, if exactly one is selected and the master's clocking suits
    // it (no violation would be counted): what a repeated exchange needs (SpiTarget::
    // spi_repeatable). nullptr otherwise.
    SpiTarget* sole_clean_target() const;
    // n exchanges that the target applied with spi_repeat: counted as exchange() counts them.
    void count_repeated(std::uint64_t n) { bytes_ += n; }

    // The master's clocking for the bytes that follow: SPI mode 0..3 (CPOL*2 + CPHA) and SCK
    // in Hz, checked against every selected target at each byte (-1 / 0: not checked).
    void set_clocking(int mode, double sck_hz) {
        mode_ = mode;
        sck_hz_ = sck_hz;
    }
    // Every violation is counted; the first 100 are kept.
    const std::vector<SpiViolation>& violations() const { return violations_; }
    std::uint64_t violation_count() const { return violation_count_; }

private:
    void violation(const sc_core::sc_time& t, const char* code, const std::function<std::string()>& what);
    std::uint64_t bytes_ = 0;
    int mode_ = -1;
    double sck_hz_ = 0;
    std::vector<SpiViolation> violations_;
    std::uint64_t violation_count_ = 0;
    struct Slot {
        SpiTarget* target;
        Net* cs;
    };
    std::string name_;
    Net* sck_;
    Net* mosi_;
    Net* miso_;
    std::vector<Slot> slots_;
};

}  // namespace emu
