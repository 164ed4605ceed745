// The PC side of the RS-232 link, on bare nets (no MCU registers involved).
#include <doctest/doctest.h>

#include <vector>

#include "emu/board/serial_peer.hpp"
#include "support/mcu_harness.hpp"

using namespace sc_core;
using emu::board::SerialPeer;

namespace {
struct Listener : emu::UartReceiver {
    std::vector<emu::UartFrame> starts, frames;
    std::vector<sc_time> kernel_times;
    void uart_frame_start(const emu::UartFrame& f) override { starts.push_back(f); }
    void uart_frame(const emu::UartFrame& f) override {
        frames.push_back(f);
        kernel_times.push_back(sc_time_stamp());
    }
};

emu::UartFrame frame(double baud, sc_time start, std::uint16_t data) {
    emu::UartFrame f{};
    f.start = start;
    f.bit_time_s = 1.0 / baud;
    f.data = data;
    f.data_bits = 8;
    f.parity = 'N';
    f.stop_bits = 1;
    return f;
}
}  // namespace

TEST_CASE("serial_peer: send_at sends back to back at the peer's baud, each frame delivered at its end") {
    emu::test::McuHarness h;
    emu::Net tx{"mcu_tx", true}, rx{"mcu_rx", true};
    emu::UartFormat fmt;
    fmt.baud = 19200;
    SerialPeer pc("pc", tx, rx, fmt, &h.diag);
    Listener l;
    emu::UartLine::on(rx).add_receiver(&l);
    h.run([&] {
        const sc_time t = sc_time(3, SC_MS);
        pc.send_at(t, std::vector<std::uint8_t>{0x12, 0x34, 0x56});
        const sc_time fr = sc_time(10.0 / 19200, SC_SEC);
        CHECK(pc.idle_at() == t + fr * 3);
        h.wait_for(10, SC_MS);
        REQUIRE(l.frames.size() == 3);
        REQUIRE(l.starts.size() == 3);
        CHECK(l.frames[0].data == 0x12);
        CHECK(l.frames[2].data == 0x56);
        CHECK(l.starts[0].start == t);
        for (int i = 0; i < 3; ++i) {
            CHECK(l.frames[i].start == t + fr * i);
            CHECK(l.kernel_times[i] == l.frames[i].end());
            CHECK(l.frames[i].bit_time_s == doctest::Approx(1.0 / 19200));
        }
        CHECK(pc.bytes_sent() == 3);
    });
}

TEST_CASE("serial_peer: a send_at inside earlier output waits for it") {
    emu::test::McuHarness h;
    emu::Net tx{"mcu_tx", true}, rx{"mcu_rx", true};
    SerialPeer pc("pc", tx, rx);
    Listener l;
    emu::UartLine::on(rx).add_receiver(&l);
    h.run([&] {
        pc.send_at(SC_ZERO_TIME, "ab");
        pc.send_at(sc_time(100, SC_US), "c");
        h.wait_for(10, SC_MS);
        REQUIRE(l.frames.size() == 3);
        CHECK(l.frames[2].data == 'c');
        CHECK(l.frames[2].start == l.frames[1].end());
    });
}

TEST_CASE("serial_peer: records bytes with their time, and counts framing errors from a mismatched sender") {
    emu::test::McuHarness h;
    emu::Net tx{"mcu_tx", true}, rx{"mcu_rx", true};
    SerialPeer pc("pc", tx, rx, {}, &h.diag);  // 9600 8N1
    std::vector<std::uint16_t> seen;
    pc.on_byte = [&](const SerialPeer::Byte& b) { seen.push_back(b.data); };
    h.run([&] {
        auto& line = emu::UartLine::on(tx);
        const auto good = frame(9600, sc_time(1, SC_MS), 'r');
        line.deliver(good);
        // 2400 baud: the PC samples its stop bit in the sender's data bit 1, which is 0 for 0x00.
        const auto slow = frame(2400, sc_time(3, SC_MS), 0x00);
        line.deliver(slow);
        REQUIRE(pc.received().size() == 2);
        CHECK(pc.received()[0].data == 'r');
        CHECK(pc.received()[0].t == good.end());
        CHECK_FALSE(pc.received()[0].framing_error);
        CHECK(pc.received()[1].framing_error);
        CHECK(pc.framing_errors() == 1);
        CHECK(h.diag.count("pc", "pc-framing-error") == 1);
        CHECK(seen.size() == 2);
        CHECK(pc.received_bytes() == std::vector<std::uint8_t>{'r', 0x00});
    });
}

TEST_CASE("serial_peer: the received log gives back every byte's time, data and flags exactly, however spaced") {
    // Runs of equal spacing are stored as one (a back-to-back transfer); the times below break
    // runs after one, two and many bytes, repeat a time and go back to an earlier spacing.
    SerialPeer::ReceivedLog log;
    std::vector<SerialPeer::Byte> in;
    const std::vector<double> t_us = {10, 114.2, 218.4, 322.6, 426.8, 500, 501, 502, 502, 700, 804.2, 908.4, 1e6, 2e6};
    for (std::size_t i = 0; i < t_us.size(); ++i) {
        SerialPeer::Byte b;
        b.t = sc_time(t_us[i], SC_US);
        b.data = static_cast<std::uint16_t>((i * 37 + 5) & 0x1FF);  // 9-bit frames too
        b.framing_error = i % 3 == 0;
        b.parity_error = i % 4 == 1;
        b.is_break = i == 7;
        in.push_back(b);
        log.push_back(b);
    }
    REQUIRE(log.size() == in.size());
    for (std::size_t i = 0; i < in.size(); ++i) {
        INFO("byte ", i);
        const SerialPeer::Byte b = log[i];
        CHECK(b.t == in[i].t);
        CHECK(b.data == in[i].data);
        CHECK(b.framing_error == in[i].framing_error);
        CHECK(b.parity_error == in[i].parity_error);
        CHECK(b.is_break == in[i].is_break);
    }
    CHECK(log.back().t == in.back().t);
    const std::vector<std::uint8_t> data = log.data_bytes();
    REQUIRE(data.size() == in.size());
    for (std::size_t i = 0; i < in.size(); ++i) CHECK(data[i] == static_cast<std::uint8_t>(in[i].data));
}
