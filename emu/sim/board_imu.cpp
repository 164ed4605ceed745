// The seed's IMU board's part of a run: the wearer's motion drives the sensors; the flash
// image, the truth and the board's figures come out.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "emu/board/imu_board.hpp"
#include "emu/sim/board_session.hpp"
#include "emu/sim/flash_layout.hpp"
#include "emu/sim/intent_check.hpp"
#include "emu/sim/truth_writer.hpp"

namespace emu::sim {

namespace {

class ImuSession : public BoardSession {
public:
    ImuSession(const RunSpec& spec, mcu::Pic24fj64gb004& m, Diagnostics& diag, Trace& trace)
        : spec_(spec),
          mcu_(m),
          diag_(diag),
          // No motion: the segment lies still, level; the board face up reads +1 g on Z.
          traj_(motion::make_profile(spec.motion.empty()
                                         ? std::vector<motion::SegmentSpec>{{"static", {{"duration_s", spec.duration_s}}, {}, {}, 0}}
                                         : spec.motion,
                                     spec.mount, spec.seed, spec.base_dir)),
          stimulus_(motion::stimulus_of(*traj_, spec.mount)),
          board_(m, diag, trace, stimulus_, spec.imu),
          intent_("intent_check", {spec.accel_odr_hz, spec.accel_range_g, spec.gyro_rate_hz, spec.gyro_range_dps},
                  board_.accel, board_.gyro, diag) {
        if (!spec.flash_image_in.empty()) board_.flash.load(spec.flash_image_in);
        for (const auto& h : spec.host) {
            board_.pc->send_at(sc_core::sc_time(h.at_s, sc_core::SC_SEC), h.bytes);
            if (std::find(h.bytes.begin(), h.bytes.end(), 't') != h.bytes.end()) last_t_request_s_ = h.at_s;
        }
        if (traj_->duration_s() + 1e-9 < spec.duration_s)
            diag.info(sc_core::SC_ZERO_TIME, "motion", "motion-shorter",
                      fmt::format("the motion lasts {:.3f} s, the run {:.3f} s: the last pose holds to the end",
                                  traj_->duration_s(), spec.duration_s));
    }

    board::SerialPeer* pc() override { return board_.pc.get(); }
    std::vector<std::uint8_t> uart_received() const override { return board_.pc->received_bytes(); }

    // A `t` was sent and the transfer's closing "END\r\n" (docs/formats.md) has not arrived,
    // while bytes keep coming (or the request is under 2 s old).
    bool may_extend() const override { return last_t_request_s_ >= 0; }
    bool transfer_pending(const sc_core::sc_time& now) const override {
        if (last_t_request_s_ < 0 || now.to_seconds() < last_t_request_s_) return false;
        // Bytes are kept in arrival order: the last one's time and the last five bytes since
        // the request say it all (RunControl asks every 0.5 s of a transfer that may send 8 MiB,
        // so this must not walk the bytes: it did, and it was 94 % of full_flash's host time).
        const auto& rx = board_.pc->received();
        std::string tail;
        const double since_s = std::max(last_t_request_s_, board_.pc->last_received_s());
        for (std::size_t i = rx.size(); i-- > 0 && tail.size() < 5;) {
            const auto b = rx[i];
            if (b.t.to_seconds() < last_t_request_s_) break;
            tail.insert(tail.begin(), static_cast<char>(b.data));
        }
        if (tail == "END\r\n") return false;
        return now.to_seconds() - since_s < 2.0;
    }
    const std::vector<std::uint8_t>* flash_image() const override { return &board_.flash.image(); }
    std::uint64_t uart_framing_errors() const override { return board_.pc->framing_errors(); }
    double last_rx_s() const override { return board_.pc->last_received_s(); }

    void summarize(nlohmann::ordered_json& s, const sc_core::sc_time& t) override {
        auto spi_violations = nlohmann::ordered_json::array();
        for (const auto& v : board_.spi.violations())
            spi_violations.push_back({{"t_s", v.t.to_seconds()}, {"code", v.code}, {"what", v.what}});
        auto i2c_violations = nlohmann::ordered_json::array();
        for (const auto& v : board_.i2c_main.violations())
            i2c_violations.push_back({{"t_s", v.t.to_seconds()}, {"code", v.code}, {"what", v.what}});
        s["bus"] = {{"i2c", {{"transactions", board_.i2c_main.transactions()},
                             {"busy_s", board_.i2c_main.busy_s()},
                             {"violation_count", board_.i2c_main.violation_count()},
                             {"violations", i2c_violations}}},
                    {"i2c_aux", {{"transactions", board_.i2c_aux.transactions()},
                                 {"busy_s", board_.i2c_aux.busy_s()},
                                 {"violation_count", board_.i2c_aux.violation_count()}}},
                    {"spi", {{"bytes", board_.spi.bytes()}, {"violation_count", board_.spi.violation_count()},
                             {"violations", spi_violations}}}};
        auto& b = board_;
        // A dropout the run ended before is a scenario key that did nothing: an error, not silence.
        const auto& dropouts = b.config().power.dropouts;
        for (std::size_t i = b.dropouts_started(); i < dropouts.size(); ++i)
            diag_.error(t, "power", "dropout-not-reached",
                           fmt::format("device.battery.dropouts[{}] at {} s: the run ended at {:.3f} s, before it (make "
                                       "duration_s longer, or move the dropout)",
                                       i, dropouts[i].at_s, t.to_seconds()));
        s["faults"] = faults_summary(t);
        intent_.finish(t);  // the last look at what the firmware configured
        s["device"] = {{"preset", spec_.preset},
                       {"accel_bus", spec_.imu.accel_bus == board::AccelBus::mcu ? "mcu" : "gyro_aux"},
                       {"intended", {{"accel_odr_hz", spec_.accel_odr_hz}, {"accel_range_g", spec_.accel_range_g},
                                     {"gyro_rate_hz", spec_.gyro_rate_hz}, {"gyro_range_dps", spec_.gyro_range_dps}}},
                       {"configured", {{"accel_active", b.accel.active()}, {"accel_odr_hz", b.accel.odr_hz()},
                                       {"gyro_rate_hz", b.gyro.nominal_sample_rate_hz()}}},
                       // Device keys the firmware did not set (IntentCheck): the scenario_not_honoured check.
                       {"not_honoured", intent_.to_json()}};
        s["fifo"] = {{"accel", {{"overflows", b.accel.fifo_overflows()}, {"max_fill", b.accel.fifo_high_water()}}},
                     {"gyro", {{"overflows", b.gyro.fifo_overflows()}, {"max_fill_bytes", b.gyro.fifo_high_water_bytes()},
                               {"samples", b.gyro.samples()}}}};
        auto hazards = nlohmann::ordered_json::array();
        for (const auto& h : b.flash.hazards())
            hazards.push_back({{"t_s", h.t.to_seconds()}, {"code", h.code}, {"address", h.address}, {"what", h.what}});
        // The logger's layout read back from the image, within the regions the firmware
        // declares (firmware_regions: its own bounds, else docs/formats.md's defaults).
        const FirmwareRegions fr = firmware_regions(mcu_.cpu.firmware());
        const FlashLayout layout = read_layout(b.flash.image(), fr);
        const RegionLayout &g = layout.gyro, &a = layout.accel;
        auto region = [](const RegionLayout& r, const RegionBounds& rb) {
            const double size = rb.limit > rb.start ? static_cast<double>(rb.limit - rb.start) : 0.0;
            return nlohmann::ordered_json{{"start", r.start}, {"end", r.end}, {"limit", rb.limit},
                                          {"fill", size > 0 ? (r.end - r.start) / size : 0.0},
                                          {"records", r.records}, {"ticks", r.ticks},
                                          {"overflow_ticks", r.overflow_ticks}, {"gap_records", r.gap_records},
                                          {"event_records", r.event_records},
                                          {"straddling_records", r.straddling},
                                          {"damaged", r.damaged}};
        };
        s["flash"] = {{"layout_from", fr.from_firmware ? "firmware" : "default"},
                      {"gyro", region(g, fr.gyro)}, {"accel", region(a, fr.accel)},
                      {"overlap_bytes", overlap_bytes(fr)}, {"hazards", hazards},
                      {"hazard_count", b.flash.hazard_count()}, {"max_erase_count", b.flash.max_erase_count()},
                      {"page_programs", b.flash.page_programs()}};
        auto per_tick = [](const RegionLayout& r) {
            return nlohmann::ordered_json{{"min", r.per_tick_min}, {"mean", r.per_tick_mean}, {"max", r.per_tick_max}};
        };
        s["samples"] = {{"accel", {{"per_tick", per_tick(a)}}}, {"gyro", {{"per_tick", per_tick(g)}}}};
        const double q = b.power.charge_drawn_mAs(t);
        s["power"] = {{"mean_current_ma", t.to_seconds() > 0 ? q / t.to_seconds() : 0.0},
                      {"charge_mAs", q},
                      {"battery_life_h", b.power.battery_life_h(t)},
                      {"battery_v_end", b.power.battery_v(t)},
                      {"rail_v_end", b.power.rail_v(t)}};
    }

    void write_files(const std::string& dir, const sc_core::sc_time& t) override {
        board_.flash.save(dir + "/flash.bin");
        // The truth at the accelerometer's own sample instants (its clock), for exact scoring;
        // the instants made row by row, not held (a long run has millions).
        write_truth_at(dir + "/truth_accel.csv", *traj_, spec_.mount, board_.accel.samples_by(t),
                       [this](std::uint64_t k) { return board_.accel.sample_time(k).to_seconds(); });
        // And at the gyro's (its own clock: internal oscillator or PLL).
        write_truth_at(dir + "/truth_gyro.csv", *traj_, spec_.mount, board_.gyro.samples_by(t),
                       [this](std::uint64_t k) { return board_.gyro.sample_time(k).to_seconds(); });
    }

    bool write_truth(const std::string& dir, const sc_core::sc_time& t, host::TruthTable* kept,
                     double keep_to_s) override {
        write_truth_csv(dir + "/truth.csv", *traj_, spec_.mount, spec_.truth_rate_hz, t.to_seconds(), kept, keep_to_s);
        return true;
    }

private:
    // summary.json `faults`: per fault, its kind, window, parameters and what it did. A fault no
    // model of this board takes is an error (a key that does nothing); one that never acted
    // (its window passed without the traffic it needs) a warning that says so.
    nlohmann::ordered_json faults_summary(const sc_core::sc_time& t) {
        const FaultLog& log = board_.faults;
        for (const FaultSpec* f : log.unclaimed())
            diag_.error(sc_core::SC_ZERO_TIME, "faults", "fault-not-modelled",
                        fmt::format("{} (kind {}): no model of the IMU board injects this kind (a bug in emu: the "
                                    "kind table lists it)",
                                    f->where(), f->kind));
        auto out = nlohmann::ordered_json::array();
        for (const FaultSpec& f : log.specs()) {
            const auto& r = log.record(f.index);
            if (r.injections == 0 && f.from_s < t.to_seconds())
                diag_.warning(t, "faults", "fault-not-injected",
                              fmt::format("{} (kind {}) never acted between {} s and {}: nothing it needs happened "
                                          "then (see docs/scenarios.md, Faults)",
                                          f.where(), f.kind, f.from_s,
                                          f.to_s == FaultSpec::kOpen ? std::string("the end") : fmt::format("{} s", f.to_s)));
            nlohmann::ordered_json params = nlohmann::ordered_json::object();
            for (const auto& kv : f.numbers) params[kv.first] = kv.second;
            for (const auto& kv : f.words) params[kv.first] = kv.second;
            auto notes = nlohmann::ordered_json::array();
            for (const auto& n : r.notes) notes.push_back({{"t_s", n.t.to_seconds()}, {"what", n.what}});
            out.push_back({{"where", f.where()},
                           {"kind", f.kind},
                           {"from_s", f.from_s},
                           {"to_s", f.to_s == FaultSpec::kOpen ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(f.to_s)},
                           {"params", params},
                           {"injections", r.injections},
                           {"first_s", r.injections ? nlohmann::ordered_json(r.first.to_seconds()) : nlohmann::ordered_json(nullptr)},
                           {"last_s", r.injections ? nlohmann::ordered_json(r.last.to_seconds()) : nlohmann::ordered_json(nullptr)},
                           {"notes", notes}});
        }
        return {{"injected", out}};
    }

    RunSpec spec_;
    mcu::Pic24fj64gb004& mcu_;
    Diagnostics& diag_;
    double last_t_request_s_ = -1;  // when the PC last asked for a transfer
    std::unique_ptr<motion::Trajectory> traj_;
    ImuStimulus stimulus_;
    board::ImuBoard board_;
    IntentCheck intent_;
};

}  // namespace

std::unique_ptr<BoardSession> make_imu_session(const RunSpec& spec, mcu::Pic24fj64gb004& m, Diagnostics& diag,
                                               Trace& trace) {
    return std::make_unique<ImuSession>(spec, m, diag, trace);
}

}  // namespace emu::sim
