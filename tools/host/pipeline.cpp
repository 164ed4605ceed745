#include "tools/host/pipeline.hpp"
#include "tools/host/units.hpp"

#include <cmath>
#include <algorithm>
#include <limits>
#include <stdexcept>
#include <optional>
#include <exception>
#include <utility>
#include <filesystem>

#include <fmt/format.h>

#include "tools/host/align.hpp"
#include "tools/host/json_number.hpp"
#include "tools/host/calibration.hpp"
#include "tools/host/log_decode.hpp"
#include "tools/host/metrics.hpp"
#include "tools/host/motion_params.hpp"
#include "tools/host/orientation.hpp"
#include "tools/host/truth_table.hpp"

namespace emu::host {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

DecodedLog decode_run_source(const std::string& dir, const std::string& source, std::string& used,
                             const std::vector<std::uint8_t>* uart_bytes, const std::vector<std::uint8_t>* flash_bytes) {
    const fs::path uart = fs::path(dir) / "uart.bin", flash = fs::path(dir) / "flash.bin";
    if (source == "uart" || source == "auto") {
        if (uart_bytes || fs::exists(uart)) {
            std::vector<std::uint8_t> read;
            if (!uart_bytes) read = read_file_bytes(uart.string());
            const auto& bytes = uart_bytes ? *uart_bytes : read;
            try {
                DecodedLog log = decode_uart(bytes);
                const bool complete = !log.transfers.empty() && log.transfers.back().complete;
                if (complete || source == "uart") {
                    used = "uart.bin";
                    return log;
                }
            } catch (const DecodeError&) {
                if (source == "uart") throw;  // asked for the UART and there is no transfer
            }
        } else if (source == "uart") {
            throw DecodeError(fmt::format("{}: no such file (analysis.source: uart)", uart.string()));
        }
    }
    used = "flash.bin";
    if (flash_bytes) return decode_flash(*flash_bytes);
    return decode_flash(read_file_bytes(flash.string()));
}

namespace {

// The longest restart gap searched for when aligning a segment after an unknown gap with the
// truth, and how much of the segment the correlation uses.
constexpr double kMaxRestartGap_s = 30.0, kSegmentAnalysis_s = 30.0;

}  // namespace

double offset_from_interrupt(double interrupt_truth_s, const DecodedLog& log, std::uint32_t tick) {
    return interrupt_truth_s - log.tick_time_s(tick);
}

std::vector<ImuSeries> split_segments(const ImuSeries& imu, const DecodedLog& log) {
    std::vector<ImuSeries> parts(std::max<std::size_t>(1, log.segments.size()));
    if (parts.size() == 1) parts.front().samples.reserve(imu.samples.size());
    std::size_t k = 0;
    for (const auto& s : imu.samples) {
        while (k + 1 < log.segments.size() && s.t_s >= log.tick_time_s(log.segments[k + 1].first_tick) - log.tick_period_s) ++k;
        parts[k].samples.push_back(s);
    }
    return parts;
}

std::vector<ImuSeries> place_segments(const std::vector<ImuSeries>& parts, const std::vector<double>& offsets_s) {
    if (offsets_s.size() != parts.size())
        throw std::invalid_argument(fmt::format("place_segments: {} segments but {} time offsets", parts.size(),
                                                offsets_s.size()));
    std::vector<ImuSeries> placed;
    double last_t = -std::numeric_limits<double>::infinity();
    placed.reserve(parts.size());
    for (std::size_t i = 0; i < parts.size(); ++i) {
        // Shifted (shift_time's sum) and, after the first, only the rows later than those kept
        // so far, so that the rows stay in time order: one copy of the rows, not three.
        ImuSeries sh;
        sh.samples.reserve(parts[i].samples.size());
        for (const auto& x : parts[i].samples) {
            ImuSample y = x;
            y.t_s += offsets_s[i];
            if (i == 0 || y.t_s > last_t) sh.samples.push_back(y);
        }
        if (!sh.samples.empty()) last_t = sh.samples.back().t_s;
        placed.push_back(std::move(sh));
    }
    return placed;
}

namespace {

// One segment's estimates appended to `all` (a segment of fewer than two rows gives none).
// `p` has had without_gyro_delay applied (fuse_segments says why).
void append_fused(const ImuSeries& part, const std::string& filter, const FilterParams& p, const Mount& mount,
                  std::vector<OrientationSample>& all) {
    if (part.samples.size() < 2) return;
    auto e = fuse(part, filter, p, mount);
    if (all.empty())
        all = std::move(e);  // the first (often the only) segment: no second copy
    else
        all.insert(all.end(), e.begin(), e.end());
}

// fuse_segments on the segments as they lie one after the other in `rows` (segment i ends
// before ends[i]): one segment is fused as it lies, several are copied one at a time (the
// pipeline holds the rows once, not once more as segments).
std::vector<OrientationSample> fuse_placed(const ImuSeries& rows, const std::vector<std::size_t>& ends,
                                           const std::string& filter, const FilterParams& params, const Mount& mount) {
    const FilterParams p = without_gyro_delay(filter, params);
    std::vector<OrientationSample> all;
    if (ends.size() == 1) {
        append_fused(rows, filter, p, mount, all);
        return all;
    }
    std::size_t begin = 0;
    for (const std::size_t end : ends) {
        ImuSeries part;
        part.samples.assign(rows.samples.begin() + static_cast<std::ptrdiff_t>(begin),
                            rows.samples.begin() + static_cast<std::ptrdiff_t>(end));
        append_fused(part, filter, p, mount, all);
        begin = end;
    }
    return all;
}

// fuse_placed one estimate at a time (fuse_each): the estimates are not held.
void fuse_placed_each(const ImuSeries& rows, const std::vector<std::size_t>& ends, const std::string& filter,
                      const FilterParams& params, const Mount& mount,
                      const std::function<void(const OrientationSample&)>& each) {
    const FilterParams p = without_gyro_delay(filter, params);
    if (ends.size() == 1) {
        if (rows.samples.size() >= 2) fuse_each(rows, filter, p, mount, each);
        return;
    }
    std::size_t begin = 0;
    for (const std::size_t end : ends) {
        ImuSeries part;
        part.samples.assign(rows.samples.begin() + static_cast<std::ptrdiff_t>(begin),
                            rows.samples.begin() + static_cast<std::ptrdiff_t>(end));
        if (part.samples.size() >= 2) fuse_each(part, filter, p, mount, each);
        begin = end;
    }
}

}  // namespace

std::vector<OrientationSample> fuse_segments(const std::vector<ImuSeries>& segments, const std::string& filter,
                                             const FilterParams& params, const Mount& mount) {
    // The segments were put on the truth's clock by matching the decoded gyro with the true rate
    // (align.hpp), which takes the gyro's DLPF delay out of the time base: a filter that would
    // compensate a gyro delay (robust's gyro_delay_s) is told 0 unless the scenario says otherwise.
    const FilterParams p = without_gyro_delay(filter, params);
    std::vector<OrientationSample> all;
    for (const auto& part : segments) append_fused(part, filter, p, mount, all);
    return all;
}

namespace {

// Raw samples with an axis at full scale (units::accel_at_full_scale, gyro_at_full_scale: the
// converter's end counts): the sensor clipped, and no filter can recover the motion.
std::uint64_t saturated(const SensorLog& s, SensorKind kind) {
    std::uint64_t n = 0;
    for (const auto& t : s.ticks)
        for (const auto& w : t.samples) n += sample_clipped(w, kind) ? 1 : 0;
    return n;
}

// Grid rows with any axis of that sensor flagged (ImuSample's clipped bits: a raw sample at full
// scale among those the row is made from).
std::uint64_t rows_clipped(const ImuSeries& imu, SensorKind kind) {
    std::uint64_t n = 0;
    for (const auto& x : imu.samples) n += (kind == SensorKind::accel ? x.accel_clipped : x.gyro_clipped) ? 1 : 0;
    return n;
}

}  // namespace

const std::vector<std::string>& baseline_filters() {
    static const std::vector<std::string> names = {"gyro", "madgwick"};  // gyro first: orientation_gyro.csv
    return names;
}

namespace {

// Where each segment of the log (split_segments) ends in `imu`'s rows: the rows of a segment
// lie one after the other, so the pipeline keeps them in place instead of copying them out.
std::vector<std::size_t> segment_ends(const ImuSeries& imu, const DecodedLog& log) {
    std::vector<std::size_t> ends(std::max<std::size_t>(1, log.segments.size()), 0);
    std::size_t k = 0;
    for (std::size_t i = 0; i < imu.samples.size(); ++i) {
        const double t = imu.samples[i].t_s;
        while (k + 1 < log.segments.size() && t >= log.tick_time_s(log.segments[k + 1].first_tick) - log.tick_period_s) {
            ends[k + 1] = ends[k];
            ++k;
        }
        ends[k] = i + 1;
    }
    for (std::size_t i = k + 1; i < ends.size(); ++i) ends[i] = ends[k];
    return ends;
}

// The rows estimate_time_offset looks at of segment [begin, end) (its first analysis_s seconds
// and the row after them, where its loop stops): a copy of those, not of the segment.
ImuSeries analysis_head(const ImuSeries& imu, std::size_t begin, std::size_t end, double analysis_s) {
    ImuSeries h;
    if (begin >= end) return h;
    const double t0 = imu.samples[begin].t_s;
    std::size_t stop = begin;
    while (stop < end && !(imu.samples[stop].t_s - t0 > analysis_s)) ++stop;
    if (stop < end) ++stop;
    h.samples.assign(imu.samples.begin() + static_cast<std::ptrdiff_t>(begin),
                     imu.samples.begin() + static_cast<std::ptrdiff_t>(stop));
    return h;
}

// place_segments on the rows in place: each segment [ends[i-1], ends[i]) shifted by its offset,
// a later one keeping only the rows later than those kept before it; `ends` becomes where each
// placed segment ends.
void place_in_place(ImuSeries& imu, std::vector<std::size_t>& ends, const std::vector<double>& offsets_s) {
    if (offsets_s.size() != ends.size())
        throw std::invalid_argument(fmt::format("place_segments: {} segments but {} time offsets", ends.size(),
                                                offsets_s.size()));
    double last_t = -std::numeric_limits<double>::infinity();
    std::size_t w = 0, begin = 0;
    for (std::size_t i = 0; i < ends.size(); ++i) {
        const std::size_t first_kept = w;
        for (std::size_t r = begin; r < ends[i]; ++r) {
            ImuSample y = imu.samples[r];
            y.t_s += offsets_s[i];
            if (i == 0 || y.t_s > last_t) imu.samples[w++] = y;
        }
        if (w > first_kept) last_t = imu.samples[w - 1].t_s;
        begin = ends[i];
        ends[i] = w;
    }
    imu.samples.resize(w);
}

// Frees a vector's memory (`v = {}` and clear() keep it).
template <typename T>
void release(std::vector<T>& v) {
    std::vector<T>().swap(v);
}

// The error a step raised, kept to be raised where the steps' order put it: the pipeline runs
// some steps early to free memory sooner, and must fail (and leave files) as it did.
void rethrow_if(std::exception_ptr& e) {
    if (e) std::rethrow_exception(std::exchange(e, nullptr));
}

// run_pipeline with the truth either from `truth_rows` (emu run: in memory, possibly only its
// first rows; the end of the truth any step asked about goes into `asked_to_s`) or, null, from
// DIR/truth.csv.
Json pipeline(const std::string& dir, const PipelineOptions& o, const RunInMemory* mem, const TruthRows* truth_rows,
              double& asked_to_s) {
    Json pc = Json::object();
    std::string used;
    DecodedLog log = decode_run_source(dir, o.source, used, mem ? mem->uart : nullptr, mem ? mem->flash : nullptr);
    log.tick_period_s = o.tick_period_s;
    log.accel.counts_per_unit = units::accel_counts_per_g(o.accel_range_g);
    log.gyro.counts_per_unit = units::gyro_lsb_per_dps(o.gyro_range_dps);
    pc["source"] = used;
    pc["ticks"] = log.tick_count();
    pc["clean"] = log.clean();
    pc["crc"] = crc_state_name(log.crc);
    pc["crc_ok"] = log.crc == CrcState::ok ? Json(true) : log.crc == CrcState::mismatch ? Json(false) : Json(nullptr);
    pc["damaged"] = log.damaged.size();
    pc["warnings"] = log.warnings;
    // Ticks missing in each region (docs/decode.md), not the overflow-flagged ones.
    pc["lost_ticks"] = {{"accel", log.accel.lost_ticks.size()}, {"gyro", log.gyro.lost_ticks.size()}};
    Json gaps = Json::array();
    for (const auto& g : log.gaps)
        gaps.push_back({{"before_tick", g.before_tick},
                        {"length_s", g.length_counts ? Json(g.length_s()) : Json(nullptr)},
                        {"t_s", log.tick_time_s(g.before_tick)}});
    pc["gaps"] = gaps;
    Json events = Json::array();
    for (const auto& e : log.events)
        events.push_back({{"before_tick", e.before_tick},
                          {"t_s", log.tick_time_s(e.before_tick)},
                          {"cause", event_cause_name(e.cause)},
                          {"detail", e.detail}});
    pc["events"] = events;
    // Every tick either sensor's data is missing or empty in, by runs with their cause
    // (docs/decode.md, "Lost ticks"): what the max_lost_ticks check counts.
    const auto runs = lost_runs(log);
    Json lost = Json::array();
    for (const auto& r : runs)
        lost.push_back({{"first_tick", r.first_tick},
                        {"last_tick", r.last_tick},
                        {"t_first_s", log.tick_time_s(r.first_tick)},
                        {"accel", r.accel},
                        {"gyro", r.gyro},
                        {"how", r.missing ? "missing" : "empty"},
                        {"cause", r.cause.empty() ? Json(nullptr) : Json(r.cause)}});
    pc["lost"] = {{"ticks", lost_tick_count(runs)}, {"runs", lost}};
    pc["saturated"] = {{"accel", saturated(log.accel, SensorKind::accel)}, {"gyro", saturated(log.gyro, SensorKind::gyro)}};

    Calibration cal;
    const bool have_cal = !o.calibration_path.empty();
    if (have_cal) cal = read_calibration(o.calibration_path);
    TimebaseReport tb;
    ImuSeries imu = to_imu(log, o.timebase, have_cal ? &cal : nullptr, &tb);
    pc["timebase"] = timebase_name(o.timebase);
    pc["accel_rate_hz"] = number_or_null(tb.accel_rate_hz);  // null: no sample, not measured
    pc["gyro_rate_hz"] = number_or_null(tb.gyro_rate_hz);
    pc["rows"] = imu.samples.size();
    pc["samples_clipped"] = {{"accel", rows_clipped(imu, SensorKind::accel)}, {"gyro", rows_clipped(imu, SensorKind::gyro)}};
    pc["calibration"] = !have_cal ? "" : o.calibration_label.empty() ? o.calibration_path : o.calibration_label;
    // The values themselves: the run folder says what it was decoded with, wherever it is read.
    if (have_cal) pc["calibration_values"] = calibration_json(cal);
    write_ticks_csv((fs::path(dir) / "ticks.csv").string(), log);
    // What the rest asks of the decoded samples, before they go (the rows hold them now).
    const bool any_tick = !log.gyro.ticks.empty() || !log.accel.ticks.empty();
    const std::size_t accel_samples = log.accel.sample_count(), gyro_samples = log.gyro.sample_count();
    release(log.accel.ticks);
    release(log.gyro.ticks);

    Json out = Json::object();
    if (imu.samples.size() < 2) {
        pc["note"] = "fewer than two samples decoded: nothing to fuse";
        write_imu_csv((fs::path(dir) / "imu.csv").string(), imu);
        out["pc"] = pc;
        return out;
    }

    // On the truth's clock (align.hpp), so that every later file compares row by row.
    const std::string truth_csv = (fs::path(dir) / "truth.csv").string();
    // Until 2026-12-23 this subtracted one tick period less: every still run (night_sleep) was
    // scored 0.1 s late, which cost it 0.1 s × the rate of each turn in the bed.
    const double fallback = any_tick ? offset_from_interrupt(o.fallback_offset_s, log, log.first_tick) : o.fallback_offset_s;
    // The segments (split_segments) as ranges of imu's rows: segment i is [ends[i-1], ends[i]).
    std::vector<std::size_t> ends = segment_ends(imu, log);
    const auto seg_begin = [&ends](std::size_t i) { return i == 0 ? std::size_t{0} : ends[i - 1]; };
    const auto seg_empty = [&](std::size_t i) { return seg_begin(i) == ends[i]; };
    const auto seg_front_t = [&](std::size_t i) { return imu.samples[seg_begin(i)].t_s; };
    const auto seg_back_t = [&](std::size_t i) { return imu.samples[ends[i] - 1].t_s; };
    // The truth, read once: the clock alignment, the orientation score and the motion score all
    // use it. In memory (emu run), only up to well past the decoded data's end: its times plus
    // the largest shift the alignment may give them (each restart's search adds at most
    // kMaxRestartGap_s), with a margin; `asked_to_s` then records how far each step looked.
    TruthTable* truth = nullptr;
    TruthTable read;   // from the file: the attitude and motion columns converted where used, as always
    CsvTable table;
    if (truth_rows) {
        double shift = std::abs(fallback) + 1.0;
        for (const double t : o.restart_first_tick_s) shift = std::max(shift, std::abs(t) + 1.0);
        shift += kMaxRestartGap_s * static_cast<double>(ends.size());
        truth = &(*truth_rows)(imu.samples.back().t_s + shift + 60.0);
    } else if (fs::exists(truth_csv)) {
        table = read_csv(truth_csv);
        read.path = truth_csv;
        read.rate = rate_truth(table);
        read.rows_in_file = read.rows_kept = table.rows.size();
        truth = &read;
    }
    const bool have_truth = truth != nullptr;
    // How far after the data the steps below look into the truth: the correlation's window
    // (the segment's rows, shifted by at most guess + lag) and a restart's gap search.
    const auto asked = [&asked_to_s](double t_s) { asked_to_s = std::max(asked_to_s, t_s); };
    const RateTruth empty_rate;
    const RateTruth& rt = have_truth ? truth->rate : empty_rate;
    TimeOffset off{fallback, std::nan(""), false};
    if (have_truth) {
        if (!seg_empty(0)) asked(seg_back_t(0) + fallback + 0.5);
        off = estimate_time_offset(analysis_head(imu, 0, ends[0], 120.0), rt, fallback);
    }
    pc["time_offset_s"] = off.offset_s;
    pc["time_offset_from"] = off.from_correlation ? "gyro correlation" : "first Timer1 interrupt";
    pc["time_offset_corr"] = number_or_null(off.corr);
    // After an unknown gap (a restart) the decoded times are a lower bound: each later segment is
    // aligned with the truth on its own, searching from the previous segment's offset up to
    // kMaxRestartGap_s later (the gap is not negative); with too little rotation to tell, it keeps
    // the previous offset (the gap taken as zero).
    std::vector<double> offsets{off.offset_s};  // each segment's, onto the truth's clock
    Json segs = Json::array();
    double prev = off.offset_s;
    for (std::size_t i = 0; i < log.segments.size(); ++i) {
        const LogSegment& sg = log.segments[i];
        TimeOffset so = off;
        if (i > 0) {
            so = TimeOffset{prev, std::nan(""), false};
            // The first Timer1 interrupt of the restart that began this segment, when the
            // emulator says: the first later than the previous segment's end on the truth's clock.
            std::optional<double> restart;
            if (!seg_empty(i - 1))
                for (const double t : o.restart_first_tick_s)
                    if (t > seg_back_t(i - 1) + prev) {
                        restart = t;
                        break;
                    }
            if (restart) {
                // As the first segment's fallback (PipelineOptions::fallback_offset_s).
                const double guess = offset_from_interrupt(*restart, log, sg.first_tick);
                so = TimeOffset{guess, std::nan(""), false};
                if (have_truth && !seg_empty(i) && !rt.t_s.empty()) {
                    // Within 0.15 s of it (the ISR's phase, the sensors' start): no stride to confuse.
                    asked(seg_back_t(i) + guess + 0.15);
                    const TimeOffset c = estimate_time_offset(analysis_head(imu, seg_begin(i), ends[i], kSegmentAnalysis_s),
                                                              rt, guess, 0.15, kSegmentAnalysis_s);
                    if (c.from_correlation) so = c;
                }
            } else if (have_truth && !seg_empty(i) && !rt.t_s.empty()) {
                // The gap is at least 0 and at most what is left of the truth after the segment's start.
                asked(seg_front_t(i) + prev + kMaxRestartGap_s);
                asked(seg_back_t(i) + prev + kMaxRestartGap_s + 0.5);
                const double g = std::min(kMaxRestartGap_s, rt.t_s.back() - (seg_front_t(i) + prev));
                if (g > 0) {
                    so = estimate_time_offset(analysis_head(imu, seg_begin(i), ends[i], kSegmentAnalysis_s), rt,
                                              prev + 0.5 * (g - 0.5), 0.5 * (g + 0.5), kSegmentAnalysis_s);
                    if (!so.from_correlation) so = TimeOffset{prev, std::nan(""), false};
                }
            }
            offsets.push_back(so.offset_s);
            prev = so.offset_s;
        }
        segs.push_back({{"first_tick", sg.first_tick},
                        {"last_tick", sg.last_tick},
                        {"rows", ends[i] - seg_begin(i)},
                        {"time_offset_s", so.offset_s},
                        {"time_offset_from", so.from_correlation ? "gyro correlation"
                                             : i == 0            ? "first Timer1 interrupt"
                                             : so.offset_s != prev ? "first Timer1 interrupt after the restart"
                                                                   : "previous segment (gap taken as zero)"},
                        {"time_offset_corr", number_or_null(so.corr)}});
    }
    pc["segments"] = segs;
    if (have_truth) truth->release_rate();  // the alignment was its only user
    // Each segment on the truth's clock, in place, for fusing apart; imu.csv is all of them in one.
    place_in_place(imu, ends, offsets);
    // The scores below look at the truth where the estimates are: within the rows' times.
    if (!imu.samples.empty()) asked(imu.samples.back().t_s);
    write_imu_csv((fs::path(dir) / "imu.csv").string(), imu);
    // A sensor without a sample (its imu.csv columns are nan): nothing to fuse.
    if (accel_samples == 0 || gyro_samples == 0) {
        pc["note"] = fmt::format("no {} samples decoded: nothing to fuse", accel_samples == 0 ? "accelerometer" : "gyro");
        out["pc"] = pc;
        return out;
    }

    // The steps below run in the order that holds the fewest rows at once: the baselines are
    // fused, written and scored as they come out of their filters (never held), then the main
    // filter's estimate, which the motion needs; the errors are raised where the files and the
    // summary expect them, in the order orientation.csv, orientation_gyro.csv, the main score,
    // the baselines' scores, the motion. Every filter checks the same rows the same way before
    // it starts (fuse), so a baseline fails on its rows only where the main filter would have
    // failed first; the main filter's own name and parameters are checked here first.
    resolve_params(find_filter(o.filter), without_gyro_delay(o.filter, o.params));
    const auto& names = baseline_filters();
    const bool p_trace = find_filter(o.filter).has_p_trace;
    // truth.csv's attitude (from the file), or the error reading it raised.
    std::exception_ptr truth_error;
    if (have_truth && !truth_rows) {
        try {
            read.attitude = truth_series(table);
        } catch (...) {
            truth_error = std::current_exception();
        }
    }
    const bool score = have_truth && !truth_error;
    // Each baseline's score (or the error its score raised), in the order of `names`.
    std::vector<OrientationScore> baseline_scores(names.size());
    std::vector<std::exception_ptr> baseline_errors(names.size());
    for (std::size_t i = 0; i < names.size(); ++i) {
        // The gyro alone (names.front()) is also a file (for the plots); the others are only
        // scored, and only when there is a truth to score them against.
        const bool file = i == 0;
        if (!file && !score) break;
        // Written under a temporary name and renamed when complete: a filter that fails leaves
        // no orientation_gyro.csv, as when the main filter, fused first, failed on the same rows.
        const std::string gyro_csv = (fs::path(dir) / "orientation_gyro.csv").string(), part = gyro_csv + ".part";
        std::optional<OrientationCsvWriter> w;
        if (file) w.emplace(part, false);
        std::optional<OrientationScorer> scorer;
        if (score) scorer.emplace(truth->attitude, o.score_from_s, imu.samples.size());
        try {
            fuse_placed_each(imu, ends, names[i], FilterParams{}, o.mount, [&](const OrientationSample& e) {
                if (w) w->add(e);
                if (scorer) scorer->add(e);
            });
            if (w) w->close();
        } catch (...) {
            w.reset();
            if (file) fs::remove(part);
            throw;
        }
        if (file) fs::rename(part, gyro_csv);
        if (scorer) {
            try {
                baseline_scores[i] = scorer->finish();
            } catch (...) {
                baseline_errors[i] = std::current_exception();
            }
        }
    }
    // Each segment is fused on its own: across a restart nothing is known of the motion, so a
    // filter starts again from the accelerometer's tilt rather than integrate over the hole.
    auto est = fuse_placed(imu, ends, o.filter, o.params, o.mount);
    write_orientation_csv((fs::path(dir) / "orientation.csv").string(), est, p_trace);
    pc["filter"] = o.filter;
    out["pc"] = pc;
    Json sc, bj = Json::object();
    if (have_truth) {
        rethrow_if(truth_error);
        sc = score_json(score_orientation(est, truth->attitude, o.score_from_s));
        for (std::size_t i = 0; i < names.size(); ++i) {
            rethrow_if(baseline_errors[i]);
            const Json b = score_json(baseline_scores[i]);
            bj[names[i]] = {{"inclination_rmse_deg", b["orientation"]["inclination_rmse_deg"]},
                            {"roll_rmse_deg", b["orientation"]["roll"]["rmse_deg"]},
                            {"pitch_rmse_deg", b["orientation"]["pitch"]["rmse_deg"]}};
        }
        truth->release_attitude();
        Json orientation = sc["orientation"];
        orientation["filter"] = o.filter;
        orientation["samples"] = sc["samples"];
        orientation["baselines"] = bj;
        out["orientation"] = orientation;
    }

    if (o.motion) {
        MotionOptions mo;
        mo.body_from_sensor = o.mount.body_from_sensor();
        MotionInput motion_in = motion_input(imu, est, mo);
        release(est);  // the motion's input has what it needs of the rows and the attitude
        imu = ImuSeries{};
        const auto motion = motion_from_input(std::move(motion_in), mo);
        write_motion_csv((fs::path(dir) / "motion.csv").string(), motion);
        if (have_truth) {
            if (!truth_rows) read.motion = truth_motion(table);
            const Json m = score_motion(motion, truth->motion, mo);
            out["motion"] = m.contains("motion") ? m["motion"] : m;
        }
    }
    return out;
}

}  // namespace

Json run_pipeline(const std::string& dir, const PipelineOptions& o, const RunInMemory* mem) {
    const TruthRows* truth_rows = mem && mem->truth ? &mem->truth : nullptr;
    double asked_to_s = -std::numeric_limits<double>::infinity();
    Json out = pipeline(dir, o, mem, truth_rows, asked_to_s);
    if (!truth_rows) return out;
    // Rows left out of the memory can have changed nothing only if every step looked well
    // before the last row kept (a second to spare for the interpolation's neighbours); else the
    // whole file, as without the memory (never seen: the margin above is generous).
    if (asked_to_s == -std::numeric_limits<double>::infinity()) return out;  // it needed no truth
    const TruthTable& t = (*truth_rows)(-std::numeric_limits<double>::infinity());
    if (t.complete() || asked_to_s + 1.0 < t.kept_to_s()) return out;
    return pipeline(dir, o, mem, nullptr, asked_to_s);
}

}  // namespace emu::host
