// The platform calls public MMA8451Q drivers make, on an emu::I2cBus at simulated time, so the
// conformance tests can replay those drivers' access sequences in our own code. Each helper
// says which platform call it stands for and the bus conditions that call produces:
//   - Linux i2c_smbus_write_byte_data():   S addr+W reg val P
//   - Linux i2c_smbus_read_byte_data():    S addr+W reg Sr addr+R val(NACK) P
//   - Linux i2c_transfer() / i2c-dev I2C_RDWR with {write reg}{read n}: S addr+W reg Sr addr+R ... P
//   - Adafruit_BusIO write(buf, len):      S addr+W buf... P
//   - Adafruit_BusIO write_then_read(w, 1, r, n) (stop = false): S addr+W w Sr addr+R r... P
// Time: each byte with its ACK takes 9 SCL periods, START/Sr/STOP one period each.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <systemc>

#include "models/chips/mma8451q.hpp"
#include "models/core/diagnostics.hpp"
#include "models/core/i2c.hpp"

namespace emu::conformance {

constexpr int kEnxio = -6;  // Linux: no ACK to the address
constexpr int kEio = -5;    // Linux: no ACK to a data byte

struct I2cHost {
    emu::I2cBus& bus;
    double scl_hz = 400e3;
    sc_core::sc_time t = sc_core::SC_ZERO_TIME;
    std::uint64_t transactions = 0;

    sc_core::sc_time period() const { return sc_core::sc_time(1.0 / scl_hz, sc_core::SC_SEC); }
    void start() {
        t += period();
        bus.start(t);
    }
    void stop() {
        t += period();
        bus.stop(t);
        ++transactions;
    }
    bool addr(std::uint8_t a7, bool read) {
        t += 9 * period();
        return bus.address(a7, read, t);
    }
    bool wr(std::uint8_t b) {
        t += 9 * period();
        return bus.write(b, t);
    }
    std::uint8_t rd(bool ack) {
        t += 9 * period();
        const std::uint8_t v = bus.read(t);
        bus.master_ack(ack, t);
        return v;
    }
    void sleep_us(double us) { t += sc_core::sc_time(us, sc_core::SC_US); }

    // ---- Linux SMBus / i2c_transfer -----------------------------------------------------
    int smbus_write_byte_data(std::uint8_t a7, std::uint8_t reg, std::uint8_t val) {
        start();
        int ret = 0;
        if (!addr(a7, false)) ret = kEnxio;
        else if (!wr(reg) || !wr(val)) ret = kEio;
        stop();
        return ret;
    }
    // A write message then a read message in one i2c_transfer(): repeated START between them.
    int write_read(std::uint8_t a7, const std::vector<std::uint8_t>& w, std::uint8_t* r, int n) {
        start();
        int ret = 0;
        if (!addr(a7, false)) ret = kEnxio;
        for (std::size_t i = 0; ret == 0 && i < w.size(); ++i)
            if (!wr(w[i])) ret = kEio;
        if (ret == 0) {
            start();  // repeated START
            if (!addr(a7, true)) ret = kEnxio;
            for (int i = 0; ret == 0 && i < n; ++i) r[i] = rd(i + 1 < n);
        }
        stop();
        return ret;
    }
    int smbus_read_byte_data(std::uint8_t a7, std::uint8_t reg) {
        std::uint8_t v = 0;
        const int ret = write_read(a7, {reg}, &v, 1);
        return ret < 0 ? ret : v;
    }
    // i2c_smbus_read_i2c_block_data(): at most I2C_SMBUS_BLOCK_MAX = 32 bytes.
    int smbus_read_i2c_block_data(std::uint8_t a7, std::uint8_t reg, int n, std::uint8_t* buf) {
        if (n > 32) n = 32;
        const int ret = write_read(a7, {reg}, buf, n);
        return ret < 0 ? ret : n;
    }

    // ---- Adafruit_BusIO (Adafruit_I2CDevice) -----------------------------------------------
    bool busio_write(std::uint8_t a7, const std::vector<std::uint8_t>& w) {
        start();
        bool ok = addr(a7, false);
        for (std::size_t i = 0; ok && i < w.size(); ++i) ok = wr(w[i]);
        stop();
        return ok;
    }
    // Returns false when a byte was NACKed; the read buffer is then left as it was.
    bool busio_write_then_read(std::uint8_t a7, const std::vector<std::uint8_t>& w, std::uint8_t* r, int n) {
        return write_read(a7, w, r, n) == 0;
    }
};

// The chip on its own bus, as the conformance tests use it.
struct Mma8451qRig {
    emu::Diagnostics diag;
    emu::I2cBus bus{"i2c", diag};
    emu::chips::Mma8451q dev;
    I2cHost host{bus};
    explicit Mma8451qRig(const emu::chips::Mma8451qConfig& cfg = emu::chips::Mma8451qConfig())
        : dev("mma8451q", cfg, &diag) {
        bus.add_target(&dev);
    }
    // Findings that say a driver misused the part: everything at warning or error level
    // except "unmodelled-feature" (the model's own limit: an embedded function it does not
    // implement, reported when a driver enables it), listed for the failure message.
    std::vector<std::string> misuse() const {
        std::vector<std::string> out;
        for (const auto& f : diag.findings())
            if (f.severity != emu::Severity::info && f.code != "unmodelled-feature")
                out.push_back(f.code + ": " + f.message);
        return out;
    }
    std::uint64_t count(const char* code) const { return diag.count("mma8451q", code); }
};

inline std::int16_t counts14(std::uint8_t msb, std::uint8_t lsb) {
    return static_cast<std::int16_t>(static_cast<std::int16_t>((msb << 8) | lsb) >> 2);
}

}  // namespace emu::conformance
