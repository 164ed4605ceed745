#include "i2c.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace emu {

void I2cBus::violation(const sc_core::sc_time& t, const std::string& code, const std::string& what) {
    if (violations_.size() < kept_violations) violations_.push_back({t, code, what});
    ++violation_count_;
    diag_.warning(t, name_, code, what);
}

void I2cBus::add_nack_fault(const FaultSpec& f, std::uint8_t addr7, FaultLog& log) {
    nack_faults_.push_back({&f, addr7, f.word("phase") == "data", static_cast<std::uint64_t>(f.number("every_nth"))});
    fault_log_ = &log;
    log.claim(f);
}

bool I2cBus::nack_injected(bool data_phase, const sc_core::sc_time& t) {
    for (auto& nf : nack_faults_) {
        if (nf.addr7 != selected_addr_ || nf.data_phase != data_phase || !nf.spec->covers(t.to_seconds())) continue;
        if (++nf.seen % nf.every != 0) continue;
        fault_log_->injected(*nf.spec, t, fmt::format("NACK of {} 0x{:02X}", data_phase ? "a data byte to" : "address", nf.addr7));
        return true;
    }
    return false;
}

// ---- faults on the wires ----------------------------------------------------------------

void I2cBus::add_sda_low_fault(const FaultSpec& f, FaultLog& log) {
    sda_faults_.push_back({&f, f.word("release") == "clocks", 0, 1, false, sc_core::SC_ZERO_TIME});
    fault_log_ = &log;
    log.claim(f);
}

void I2cBus::add_scl_low_fault(const FaultSpec& f, FaultLog& log) {
    scl_faults_.push_back(&f);
    fault_log_ = &log;
    log.claim(f);
}

void I2cBus::add_stretch_fault(const FaultSpec& f, FaultLog& log) {
    stretch_faults_.push_back(&f);
    fault_log_ = &log;
    log.claim(f);
}

void I2cBus::add_bit_flip_fault(const FaultSpec& f, FaultLog& log) {
    flip_faults_.push_back({&f, f.number("rate"), Rng(f.seed, "fault")});
    fault_log_ = &log;
    log.claim(f);
}

bool I2cBus::counts_scl_pulses() const {
    for (const auto& sf : sda_faults_)
        if (sf.by_clocks) return true;
    return false;
}

void I2cBus::scl_level(int level, const sc_core::sc_time& t) {
    // A target stuck mid-byte shifts one bit per SCL pulse it sees; after at most 9 (the rest of
    // its byte and the ACK clock) it lets SDA go (UM10204 3.1.16, bus clear). A pulse counts at
    // its rising edge, from the fault's start on; SCL held low by another fault gives none.
    const double t_s = t.to_seconds();
    for (auto& sf : sda_faults_) {
        const int was = sf.last_level;
        sf.last_level = level;
        if (!sf.by_clocks || sf.released || !sf.spec->covers(t_s) || scl_held(t)) continue;
        if (was == 0 && level == 1 && ++sf.pulses == 9) {
            sf.released = true;
            sf.released_at = t;
            fault_log_->injected(*sf.spec, t, "SDA released after 9 SCL pulses (bus clear)");
        }
    }
}

bool I2cBus::sda_held(const sc_core::sc_time& t, const std::string& what) {
    const double t_s = t.to_seconds();
    for (auto& sf : sda_faults_) {
        if (!sf.spec->covers(t_s) || (sf.released && t >= sf.released_at)) continue;
        if (!what.empty()) fault_log_->injected(*sf.spec, t, what);
        return true;
    }
    return false;
}

bool I2cBus::scl_held(const sc_core::sc_time& t) const {
    const double t_s = t.to_seconds();
    for (const FaultSpec* f : scl_faults_)
        if (f->covers(t_s)) return true;
    return false;
}

bool I2cBus::scl_hold(const sc_core::sc_time& t, const sc_core::sc_time& until, sc_core::sc_time& from,
                      sc_core::sc_time& to, const std::string& what) {
    for (const FaultSpec* f : scl_faults_) {
        const sc_core::sc_time f_from(f->from_s, sc_core::SC_SEC);
        if (f->to_s <= t.to_seconds() || f_from >= until) continue;
        from = std::max(f_from, t);
        to = f->to_s == FaultSpec::kOpen ? sc_core::sc_max_time() : sc_core::sc_time(f->to_s, sc_core::SC_SEC);
        fault_log_->injected(*f, from, what);
        return true;
    }
    return false;
}

sc_core::sc_time I2cBus::stretch(const sc_core::sc_time& t, const std::string& what) {
    const double t_s = t.to_seconds();
    for (const FaultSpec* f : stretch_faults_) {
        if (!f->covers(t_s)) continue;
        fault_log_->injected(*f, t, what);
        return sc_core::sc_time(f->number("stretch_us"), sc_core::SC_US);
    }
    return sc_core::SC_ZERO_TIME;
}

std::uint8_t I2cBus::flip(std::uint8_t byte, bool to_target, const sc_core::sc_time& t) {
    const double t_s = t.to_seconds();
    for (auto& ff : flip_faults_) {
        if (!ff.spec->covers(t_s)) continue;
        // One draw per byte in the window, another for the bit of a flipped one: the same
        // scenario and seed flip the same bits.
        if (ff.rng.uniform() >= ff.rate) continue;
        const int bit = static_cast<int>(ff.rng.next() % 8);
        const auto out = static_cast<std::uint8_t>(byte ^ (1u << bit));
        fault_log_->injected(*ff.spec, t,
                             fmt::format("bit {} of 0x{:02X} flipped {}: 0x{:02X}", bit, byte,
                                         to_target ? "to the target" : "to the MCU", out));
        return out;
    }
    return byte;
}

void I2cBus::start(const sc_core::sc_time& t) {
    if (!in_transaction_) {
        ++transactions_;
        transaction_start_ = t;
    }
    in_transaction_ = true;
    addressed_ = false;
    selected_ = nullptr;
    for (auto* tg : targets_) tg->i2c_start(t);
}

bool I2cBus::address(std::uint8_t addr7, bool read, const sc_core::sc_time& t) {
    if (!in_transaction_) violation(t, "no-start", fmt::format("address 0x{:02X} sent without a START", addr7));
    addressed_ = true;
    reading_ = read;
    selected_ = nullptr;
    for (auto* tg : targets_)
        if (tg->responds_to(addr7)) {
            selected_ = tg;
            break;
        }
    if (!selected_) {
        violation(t, "nack-address",
                  fmt::format("no device answers address 0x{:02X} ({}): NACK", addr7, read ? "read" : "write"));
        return false;
    }
    selected_addr_ = addr7;
    if (!nack_faults_.empty() && nack_injected(false, t)) {
        selected_ = nullptr;  // the target stays out of this transfer, as after its own NACK
        return false;
    }
    const bool ack = selected_->i2c_address(addr7, read, t);
    if (!ack) selected_ = nullptr;
    return ack;
}

bool I2cBus::write(std::uint8_t byte, const sc_core::sc_time& t) {
    if (!addressed_) {
        violation(t, "no-address", fmt::format("byte 0x{:02X} written before any address", byte));
        return false;
    }
    if (reading_) {
        violation(t, "write-in-read", fmt::format("master wrote 0x{:02X} during a read transfer", byte));
        return false;
    }
    if (selected_ && !nack_faults_.empty() && nack_injected(true, t)) return false;
    return selected_ ? selected_->i2c_write(byte, t) : false;
}

std::uint8_t I2cBus::read(const sc_core::sc_time& t) {
    if (!addressed_ || !reading_) {
        violation(t, "read-without-read-address", "master clocked a byte in without a read address");
        return 0xFF;
    }
    // Nobody drives SDA: the pull-ups make every bit 1.
    return selected_ ? selected_->i2c_read(t) : 0xFF;
}

void I2cBus::master_ack(bool ack, const sc_core::sc_time& t) {
    if (selected_) selected_->i2c_master_ack(ack, t);
}

void I2cBus::stop(const sc_core::sc_time& t) {
    if (!in_transaction_) violation(t, "stop-without-start", "STOP without a transaction");
    for (auto* tg : targets_) tg->i2c_stop(t);
    if (in_transaction_) busy_s_ += (t - transaction_start_).to_seconds();
    in_transaction_ = false;
    addressed_ = false;
    selected_ = nullptr;
}

}  // namespace emu
