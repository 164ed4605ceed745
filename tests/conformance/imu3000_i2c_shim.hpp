// The I2C primitives that public IMU-3000 / MPU-3050 drivers are written against, implemented
// on an emu::I2cBus at simulated time (docs/chip-models.md "running someone else's driver").
// Each call plays the bytes on the bus with 9 bit times per byte (8 data + ACK) at the bus
// clock and then waits in SystemC until the transaction's end, so the model sees the same
// sequence of START / address / data / ACK / repeated START / STOP, at the same instants, as
// on the wire. The conformance tests replay the drivers' access sequences with these, in our
// own code (no driver source is copied).
//
//   Linux (include/linux/i2c.h, drivers/base/regmap/regmap-i2c.c): i2c_transfer() of several
//     messages joins them with repeated STARTs and ends with one STOP; regmap_write() is one
//     write message [reg, val]; regmap_read()/regmap_bulk_read() are [reg] then a read of n
//     bytes in one i2c_transfer; regmap_bulk_write() is one write message [reg, data...];
//     regmap_update_bits() reads, and writes only if the value changes (no cache here).
//   Arduino Wire (Wire.endTransmission() sends STOP by default, Wire.requestFrom() is a read
//     with its own START and STOP): a register read is pointer write, STOP, START, read, STOP.
#pragma once

#include <cstdint>
#include <vector>

#include <systemc>

#include "models/core/i2c.hpp"

namespace emu::conformance {

struct I2cMsg {
    bool read = false;
    std::vector<std::uint8_t> data;  // bytes to write, or (after transfer) the bytes read
    int len = 0;                     // bytes to read
    static I2cMsg w(std::vector<std::uint8_t> d) { return I2cMsg{false, std::move(d), 0}; }
    static I2cMsg r(int n) { return I2cMsg{true, {}, n}; }
};

class I2cShim {
public:
    I2cShim(I2cBus& bus, std::uint8_t addr7, double scl_hz = 400e3)
        : bus_(bus), addr_(addr7), bit_(sc_core::sc_time(1.0 / scl_hz, sc_core::SC_SEC)) {}

    // Linux i2c_transfer(): messages joined by repeated STARTs, one STOP. Returns the number
    // of messages completed (the Linux convention); reads fill msg.data.
    int transfer(std::vector<I2cMsg>& msgs) {
        sc_core::sc_time t = sc_core::sc_time_stamp();
        int done = 0;
        bool ok = true;
        for (auto& m : msgs) {
            bus_.start(t);  // START for the first message, repeated START for the others
            t += bit_ * 9.0;
            ok = bus_.address(addr_, m.read, t);
            if (!ok) break;
            if (m.read) {
                m.data.clear();
                for (int i = 0; i < m.len; ++i) {
                    t += bit_ * 8.0;
                    m.data.push_back(bus_.read(t));
                    t += bit_;
                    bus_.master_ack(i + 1 < m.len, t);  // NACK after the last byte
                }
            } else {
                for (std::uint8_t b : m.data) {
                    t += bit_ * 9.0;
                    ok = bus_.write(b, t) && ok;
                }
                if (!ok) break;
            }
            ++done;
        }
        t += bit_;
        bus_.stop(t);
        wait_until(t);
        return done;
    }

    // regmap-i2c on top of transfer().
    bool reg_write(std::uint8_t reg, std::uint8_t v) {
        std::vector<I2cMsg> m{I2cMsg::w({reg, v})};
        return transfer(m) == 1;
    }
    bool bulk_write(std::uint8_t reg, const std::vector<std::uint8_t>& data) {
        std::vector<std::uint8_t> d{reg};
        d.insert(d.end(), data.begin(), data.end());
        std::vector<I2cMsg> m{I2cMsg::w(d)};
        return transfer(m) == 1;
    }
    std::vector<std::uint8_t> bulk_read(std::uint8_t reg, int n) {
        std::vector<I2cMsg> m{I2cMsg::w({reg}), I2cMsg::r(n)};
        transfer(m);
        return m[1].data;
    }
    std::uint8_t reg_read(std::uint8_t reg) {
        const auto v = bulk_read(reg, 1);
        return v.empty() ? 0xFF : v[0];
    }
    void update_bits(std::uint8_t reg, std::uint8_t mask, std::uint8_t val) {
        const std::uint8_t old = reg_read(reg);
        const std::uint8_t nv = static_cast<std::uint8_t>((old & ~mask) | (val & mask));
        if (nv != old) reg_write(reg, nv);
    }

    // Arduino Wire: beginTransmission/write(reg)/endTransmission() (STOP), then
    // requestFrom(addr, n) (START, address+R, n bytes, STOP).
    std::vector<std::uint8_t> wire_read(std::uint8_t reg, int n) {
        std::vector<I2cMsg> p{I2cMsg::w({reg})};
        transfer(p);
        std::vector<I2cMsg> r{I2cMsg::r(n)};
        transfer(r);
        return r[0].data;
    }
    void wire_write(std::uint8_t reg, std::uint8_t v) { reg_write(reg, v); }

    // msleep()/delay(): simulated time passes, the bus idles.
    static void sleep_ms(double ms) { sc_core::wait(sc_core::sc_time(ms, sc_core::SC_MS)); }
    static void wait_until(const sc_core::sc_time& t) {
        if (t > sc_core::sc_time_stamp()) sc_core::wait(t - sc_core::sc_time_stamp());
    }

private:
    I2cBus& bus_;
    std::uint8_t addr_;
    sc_core::sc_time bit_;
};

}  // namespace emu::conformance
