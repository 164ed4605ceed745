// The self-test board's part of a run (firmware/selftest).
#include "emu/board/selftest_board.hpp"
#include "emu/sim/board_session.hpp"

namespace emu::sim {

namespace {

class SelftestSession : public BoardSession {
public:
    SelftestSession(const RunSpec& spec, mcu::Pic24fj64gb004& m, Diagnostics& diag, Trace& trace)
        : board_(m, diag, trace, pc_format(spec)) {
        for (const auto& h : spec.host) board_.pc->send_at(sc_core::sc_time(h.at_s, sc_core::SC_SEC), h.bytes);
        board_.led.listen([this](int level, const sc_core::sc_time&) {
            if (led_level_ >= 0 && level >= 0 && level != led_level_) ++led_toggles_;
            if (level >= 0) led_level_ = level;
        });
    }
    static UartFormat pc_format(const RunSpec& spec) {
        UartFormat f;
        f.baud = spec.pc_baud;
        return f;
    }
    board::SerialPeer* pc() override { return board_.pc.get(); }
    std::vector<std::uint8_t> uart_received() const override { return board_.pc->received_bytes(); }
    std::uint64_t uart_framing_errors() const override { return board_.pc->framing_errors(); }
    double last_rx_s() const override { return board_.pc->last_received_s(); }
    void summarize(nlohmann::ordered_json& s, const sc_core::sc_time&) override {
        auto i2c_violations = nlohmann::ordered_json::array();
        for (const auto& v : board_.i2c.violations())
            i2c_violations.push_back({{"t_s", v.t.to_seconds()}, {"code", v.code}, {"what", v.what}});
        s["bus"] = {{"i2c", {{"transactions", board_.i2c.transactions()},
                             {"violation_count", board_.i2c.violation_count()},
                             {"violations", i2c_violations}}},
                    {"spi", {{"bytes", board_.spi.bytes()}}}};
        // What the self-test board's devices saw: the firmware reached each of them.
        s["devices"] = {{"led_toggles", led_toggles_},
                        {"i2c_target", {{"writes", board_.i2c_target.writes}, {"reg0", board_.i2c_target.mem[0]}}},
                        {"spi_target", {{"commands", board_.spi_target.commands}}}};
    }
    void write_files(const std::string&, const sc_core::sc_time&) override {}

private:
    board::SelftestBoard board_;
    std::uint64_t led_toggles_ = 0;
    int led_level_ = -2;
};

}  // namespace

std::unique_ptr<BoardSession> make_selftest_session(const RunSpec& spec, mcu::Pic24fj64gb004& m, Diagnostics& diag,
                                                    Trace& trace) {
    return std::make_unique<SelftestSession>(spec, m, diag, trace);
}

}  // namespace emu::sim
