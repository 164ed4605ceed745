// I2C at the level of bus events (DESIGN.md, Models): a target sees START, its address with
// R/W, each byte written (and answers ACK or NACK), each byte it must drive for a read (and
// then the master's ACK or NACK), and STOP, each at the simulated time the event completes on
// the wire. Bit-level timing belongs to the master (emu/mcu/i2c_master, the IMU-3000 aux
// master), which knows its own clock.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <systemc>

#include "diagnostics.hpp"
#include "fault.hpp"
#include "net.hpp"
#include "rng.hpp"

namespace emu {

class I2cTarget {
public:
    virtual ~I2cTarget() = default;
    virtual std::string i2c_name() const = 0;
    // Does this target answer 7-bit address addr7?
    virtual bool responds_to(std::uint8_t addr7) const = 0;
    virtual void i2c_start(const sc_core::sc_time& /*t*/) {}
    // Addressed after (repeated) START; return true to ACK.
    virtual bool i2c_address(std::uint8_t addr7, bool read, const sc_core::sc_time& t) = 0;
    // Master wrote a byte; return true to ACK.
    virtual bool i2c_write(std::uint8_t byte, const sc_core::sc_time& t) = 0;
    // Master clocks a byte in: the target drives it.
    virtual std::uint8_t i2c_read(const sc_core::sc_time& t) = 0;
    // The master's answer to the byte just read: true = ACK (wants more), false = NACK.
    virtual void i2c_master_ack(bool /*ack*/, const sc_core::sc_time& /*t*/) {}
    virtual void i2c_stop(const sc_core::sc_time& /*t*/) {}
};

// The two-wire bus between the masters and targets of one SDA/SCL pair. It routes events to
// the addressed target and watches the protocol (bus.i2c.violations in summary.json).
class I2cBus : public NetAttachment {
public:
    I2cBus(std::string name, Diagnostics& diag) : name_(std::move(name)), diag_(diag) {}

    const std::string& name() const { return name_; }
    void add_target(I2cTarget* t) { targets_.push_back(t); }

    // Master side. Each returns what the wire shows: ACK (true) or NACK, or the byte read.
    void start(const sc_core::sc_time& t);
    bool address(std::uint8_t addr7, bool read, const sc_core::sc_time& t);
    bool write(std::uint8_t byte, const sc_core::sc_time& t);
    std::uint8_t read(const sc_core::sc_time& t);
    void master_ack(bool ack, const sc_core::sc_time& t);
    void stop(const sc_core::sc_time& t);

    // Fault i2c_nack (docs/scenarios.md, Faults): inside f's window the target at addr7 answers
    // NACK to its address or to a data byte the master writes (f's `phase`), every `every_nth`
    // time. A target NACKs when it cannot take the byte (UM10204 3.1.6: the receiver "is unable
    // to receive or transmit because it is performing some real-time function"); the byte is not
    // delivered. Not a protocol violation: the wire shows a legal NACK.
    void add_nack_fault(const FaultSpec& f, std::uint8_t addr7, FaultLog& log);

    // Faults on the wires of this bus (docs/scenarios.md, Faults). The master asks about them
    // when it starts each event (emu/mcu/i2c_master.cpp cites what the PIC24 does); targets
    // see nothing of a transfer that cannot happen on the wire.
    // i2c_sda_low: a target holds SDA low from f's start; `release` time: until the window's
    // end; clocks: until it has seen 9 SCL pulses since the start (UM10204 3.1.16, bus clear),
    // or the window's end if that comes first.
    void add_sda_low_fault(const FaultSpec& f, FaultLog& log);
    // i2c_scl_low: a target holds SCL low through f's window (a clock stretch that lasts).
    void add_scl_low_fault(const FaultSpec& f, FaultLog& log);
    // i2c_stretch: in f's window every target stretches each byte's clock by stretch_us.
    void add_stretch_fault(const FaultSpec& f, FaultLog& log);
    // i2c_bit_flip: in f's window a byte on the wire has one bit flipped with probability rate.
    void add_bit_flip_fault(const FaultSpec& f, FaultLog& log);
    bool line_faults() const { return !sda_faults_.empty() || !scl_faults_.empty() || !stretch_faults_.empty(); }
    bool flip_faults() const { return !flip_faults_.empty(); }
    // Whether an i2c_sda_low fault asks for SCL pulses (the board then feeds scl_level).
    bool counts_scl_pulses() const;
    // SCL's level on the net (GPIO: the bus clear with the module off): pulses free a target.
    void scl_level(int level, const sc_core::sc_time& t);
    // A target holds SDA low at t. `what` (not empty) is logged as the fault's act.
    bool sda_held(const sc_core::sc_time& t, const std::string& what);
    // A target holds SCL low at t.
    bool scl_held(const sc_core::sc_time& t) const;
    // The SCL hold that overlaps [t, until), as [from, to) (to may be sc_max_time()); logs it.
    bool scl_hold(const sc_core::sc_time& t, const sc_core::sc_time& until, sc_core::sc_time& from,
                  sc_core::sc_time& to, const std::string& what);
    // How long the targets stretch the clock of a byte that starts at t (zero: none); logs it.
    sc_core::sc_time stretch(const sc_core::sc_time& t, const std::string& what);
    // The byte as the receiver gets it (to_target: the master sent it); logs a flip.
    std::uint8_t flip(std::uint8_t byte, bool to_target, const sc_core::sc_time& t);

    bool busy() const { return in_transaction_; }
    std::uint64_t transactions() const { return transactions_; }
    // Time the bus has been held, each transaction from its START to its STOP (a repeated START
    // stays in the transaction): the bus time a design choice costs (docs/design-space.md).
    double busy_s() const { return busy_s_; }
    struct Violation {
        sc_core::sc_time t;
        std::string code, what;
    };
    // The first kept_violations protocol violations, and how many there were in all.
    static constexpr std::size_t kept_violations = 100;
    const std::vector<Violation>& violations() const { return violations_; }
    std::uint64_t violation_count() const { return violation_count_; }

private:
    void violation(const sc_core::sc_time& t, const std::string& code, const std::string& what);
    // Whether an i2c_nack fault takes this address or data byte now (and logs it).
    bool nack_injected(bool data_phase, const sc_core::sc_time& t);

    struct NackFault {
        const FaultSpec* spec;
        std::uint8_t addr7;
        bool data_phase;
        std::uint64_t every, seen = 0;
    };
    std::vector<NackFault> nack_faults_;
    sc_core::sc_time transaction_start_;
    double busy_s_ = 0;
    struct SdaFault {
        const FaultSpec* spec;
        bool by_clocks;
        int pulses = 0, last_level = 1;
        bool released = false;
        sc_core::sc_time released_at;
    };
    std::vector<SdaFault> sda_faults_;
    std::vector<const FaultSpec*> scl_faults_, stretch_faults_;
    struct FlipFault {
        const FaultSpec* spec;
        double rate;
        Rng rng;
    };
    std::vector<FlipFault> flip_faults_;
    FaultLog* fault_log_ = nullptr;
    std::uint8_t selected_addr_ = 0;

    std::string name_;
    Diagnostics& diag_;
    std::vector<I2cTarget*> targets_;
    I2cTarget* selected_ = nullptr;
    bool in_transaction_ = false;
    bool reading_ = false;
    bool addressed_ = false;
    std::uint64_t transactions_ = 0;
    std::vector<Violation> violations_;
    std::uint64_t violation_count_ = 0;
};

}  // namespace emu
