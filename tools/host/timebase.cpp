#include "tools/host/timebase.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "tools/host/units.hpp"

namespace emu::host {

const char* timebase_name(Timebase t) { return t == Timebase::seed ? "seed" : "resample"; }


Eigen::Vector3d sample_units(const std::array<std::int16_t, 3>& w, SensorKind kind, const SensorCal* cal,
                             double counts_per_unit) {
    const bool acc = kind == SensorKind::accel;
    const double c = counts_per_unit > 0 ? counts_per_unit : acc ? units::kAccelCountsPerG : units::kGyroLsbPerDps;
    Eigen::Vector3d v;
    for (int a = 0; a < 3; ++a) v[a] = acc ? units::accel_g(w[a], c) : units::gyro_dps(w[a], c);
    return cal ? cal->apply(v) : v;
}

std::uint8_t sample_clipped(const std::array<std::int16_t, 3>& w, SensorKind kind) {
    std::uint8_t bits = 0;
    for (int a = 0; a < 3; ++a) {
        const std::int16_t x = w[static_cast<std::size_t>(a)];
        if (kind == SensorKind::accel ? units::accel_at_full_scale(x) : units::gyro_at_full_scale(x))
            bits = static_cast<std::uint8_t>(bits | (1u << a));
    }
    return bits;
}

namespace {

bool gap_before(const std::vector<GapData>& gaps, std::uint32_t tick) {
    for (const auto& g : gaps)
        if (g.before_tick == tick) return true;
    return false;
}

// Runs of ticks whose sample chain is unbroken: consecutive tick numbers, no overflow, no gap.
std::vector<std::pair<std::size_t, std::size_t>> tick_segments(const SensorLog& log, const std::vector<GapData>& gaps) {
    std::vector<std::pair<std::size_t, std::size_t>> seg;
    const auto& t = log.ticks;
    std::size_t b = 0;
    for (std::size_t i = 1; i <= t.size(); ++i) {
        if (i == t.size() || t[i].tick != t[i - 1].tick + 1 || t[i].overflow || gap_before(gaps, t[i].tick)) {
            if (i > b) seg.emplace_back(b, i);
            b = i;
        }
    }
    return seg;
}

}  // namespace

SensorTimeline estimate_timeline(const SensorLog& log, SensorKind kind, const SensorCal* cal, double T,
                                 const std::vector<GapData>& gaps) {
    SensorTimeline tl;
    const auto segs = tick_segments(log, gaps);
    const auto tick_t = [&](std::uint32_t k) { return tick_time_s(k, gaps, T); };

    // Pooled least squares of cumulative count N against tick time, one intercept per segment.
    double sxy = 0, sxx = 0;
    std::size_t total = 0, total_ticks = 0;
    for (const auto& [b, e] : segs) {
        const std::size_t m = e - b;
        double xm = 0, ym = 0, n = 0;
        for (std::size_t i = b; i < e; ++i) {
            n += static_cast<double>(log.ticks[i].samples.size());
            xm += tick_t(log.ticks[i].tick);
            ym += n;
        }
        xm /= static_cast<double>(m);
        ym /= static_cast<double>(m);
        n = 0;
        for (std::size_t i = b; i < e; ++i) {
            n += static_cast<double>(log.ticks[i].samples.size());
            const double dx = tick_t(log.ticks[i].tick) - xm;
            sxx += dx * dx;
            sxy += dx * (n - ym);
        }
        total += static_cast<std::size_t>(n);
        total_ticks += m;
    }
    double f = sxx > 0 ? sxy / sxx : 0;
    // Too little to fit (one tick per segment, or no samples): samples over time, else nominal.
    if (!(f > 0)) f = total_ticks ? static_cast<double>(total) / (static_cast<double>(total_ticks) * T) : 0;
    if (!(f > 0)) f = 100.0;

    // The sample period p and each segment's first-sample time t0: every tick k bounds them,
    // since sample N_k - 1 (0-based) was produced at or before the read and sample N_k after:
    // T_k - N_k p < t0 <= T_k - (N_k - 1) p. For a given p the feasible t0 form an interval
    // [max lo, min hi]; its width is concave in p, so a ternary search around the least-squares
    // p finds the p that fits all ticks best, and t0 is the interval's middle (the minimax
    // choice). When the count is the same every tick (a rate whose samples per tick are close
    // to a whole number) the interval stays up to one period wide: the phase is then only known
    // to half a sample period.
    //
    // Each tick's time T_k and count N_k (the count so far in its segment) once: the search
    // below evaluates the width some 150 times over every tick.
    std::vector<double> tick_T(log.ticks.size()), tick_N(log.ticks.size());
    for (const auto& [b, e] : segs) {
        double n = 0;
        for (std::size_t i = b; i < e; ++i) {
            n += static_cast<double>(log.ticks[i].samples.size());
            tick_N[i] = n;
            tick_T[i] = tick_t(log.ticks[i].tick);
        }
    }
    const auto width = [&](double p, std::vector<double>* t0s) {
        double w = 0;
        for (const auto& [b, e] : segs) {
            double lo = -1e300, hi = 1e300, n = 0;
            for (std::size_t i = b; i < e; ++i) {
                n = tick_N[i];
                if (n == 0) continue;
                const double Tk = tick_T[i];
                lo = std::max(lo, Tk - n * p);
                hi = std::min(hi, Tk - (n - 1) * p);
            }
            if (n == 0) {
                if (t0s) t0s->push_back(0);
                continue;
            }
            w += hi - lo;
            if (t0s) t0s->push_back(0.5 * (lo + hi));
        }
        return w;
    };
    double p = 1.0 / f;
    if (total > 0) {
        double a = p * (1 - 2e-3), c = p * (1 + 2e-3);
        for (int it = 0; it < 200 && c - a > 1e-15 * p; ++it) {
            const double m1 = a + (c - a) / 3, m2 = c - (c - a) / 3;
            if (width(m1, nullptr) < width(m2, nullptr))
                a = m1;
            else
                c = m2;
        }
        p = 0.5 * (a + c);
    }
    tl.rate_hz = total > 0 ? 1.0 / p : std::nan("");  // no sample: nothing measured
    std::vector<double> t0s;
    width(p, &t0s);
    tl.t_s.reserve(total);  // one allocation each, not a doubling's copies
    tl.value.reserve(total);
    tl.clipped.reserve(total);
    for (std::size_t si = 0; si < segs.size(); ++si) {
        const auto [b, e] = segs[si];
        std::size_t n = 0;
        for (std::size_t i = b; i < e; ++i) n += log.ticks[i].samples.size();
        if (n == 0) continue;
        tl.segment_start.push_back(tl.t_s.size());
        std::size_t j = 0;
        for (std::size_t i = b; i < e; ++i)
            for (const auto& w : log.ticks[i].samples) {
                tl.t_s.push_back(t0s[si] + static_cast<double>(j++) * p);
                tl.value.push_back(sample_units(w, kind, cal, log.counts_per_unit));
                tl.clipped.push_back(sample_clipped(w, kind));
            }
    }
    return tl;
}

namespace {

// A cursor over a timeline that interpolates at increasing times.
class Interp {
public:
    explicit Interp(const SensorTimeline& tl) : tl_(tl) {
        seg_end_.resize(tl.segment_start.size());
        for (std::size_t s = 0; s < tl.segment_start.size(); ++s)
            seg_end_[s] = s + 1 < tl.segment_start.size() ? tl.segment_start[s + 1] : tl.t_s.size();
    }
    // Value at t (non-decreasing between calls) and the OR of the clipped bits of the samples
    // with a non-zero weight in it; false if t is not between two samples of one segment.
    bool at(double t, Eigen::Vector3d& v, std::uint8_t& clipped) {
        while (s_ < seg_end_.size() && (seg_end_[s_] == 0 || tl_.t_s[seg_end_[s_] - 1] < t)) ++s_;
        if (s_ >= seg_end_.size()) return false;
        const std::size_t b = tl_.segment_start[s_], e = seg_end_[s_];
        if (t < tl_.t_s[b] || e - b < 2) return false;
        if (i_ < b) i_ = b;
        while (i_ + 2 < e && tl_.t_s[i_ + 1] <= t) ++i_;
        const double t0 = tl_.t_s[i_], t1 = tl_.t_s[i_ + 1];
        const double w = t1 > t0 ? (t - t0) / (t1 - t0) : 0.0;
        v = (1 - w) * tl_.value[i_] + w * tl_.value[i_ + 1];
        clipped = static_cast<std::uint8_t>((w < 1 ? tl_.clipped[i_] : 0) | (w > 0 ? tl_.clipped[i_ + 1] : 0));
        return true;
    }

private:
    const SensorTimeline& tl_;
    std::vector<std::size_t> seg_end_;
    std::size_t s_ = 0, i_ = 0;
};

}  // namespace

ImuSeries resample_linear(const SensorTimeline& accel, const SensorTimeline& gyro, double rate_hz) {
    ImuSeries out;
    // A sensor without any sample: the other alone, nan in its columns.
    const bool no_a = accel.t_s.empty(), no_g = gyro.t_s.empty();
    if (no_a && no_g) return out;
    if ((!no_a && accel.t_s.size() < 2) || (!no_g && gyro.t_s.size() < 2)) return out;
    const double lo = no_a ? gyro.t_s.front() : no_g ? accel.t_s.front() : std::max(accel.t_s.front(), gyro.t_s.front());
    const double hi = no_a ? gyro.t_s.back() : no_g ? accel.t_s.back() : std::min(accel.t_s.back(), gyro.t_s.back());
    const Eigen::Vector3d nan3 = Eigen::Vector3d::Constant(std::nan(""));
    if (hi < lo) return out;
    Interp ia(accel), ig(gyro);
    // Grid points n / rate_hz; n computed, not accumulated, so times stay exact.
    const long long n0 = static_cast<long long>(std::ceil(lo * rate_hz - 1e-9));
    const long long n1 = static_cast<long long>(std::floor(hi * rate_hz + 1e-9));
    out.samples.reserve(static_cast<std::size_t>(std::max(0LL, n1 - n0 + 1)));
    for (long long n = n0; n <= n1; ++n) {
        const double t = static_cast<double>(n) / rate_hz;
        ImuSample s;
        s.t_s = t;
        const bool a = no_a ? (s.accel_g = nan3, true) : ia.at(t, s.accel_g, s.accel_clipped);
        const bool g = no_g ? (s.gyro_dps = nan3, true) : ig.at(t, s.gyro_dps, s.gyro_clipped);
        if (a && g) out.samples.push_back(s);
    }
    return out;
}

namespace {

// The seed's time base: 10 samples per tick per sensor, padded with the last or cut.
ImuSeries seed_series(const DecodedLog& log, const Calibration* cal, TimebaseReport& rep) {
    constexpr int kPerTick = 10;
    std::map<std::uint32_t, const TickData*> acc;
    for (const auto& t : log.accel.ticks) acc[t.tick] = &t;
    ImuSeries out;
    const SensorCal* ca = cal && cal->accel ? &*cal->accel : nullptr;
    const SensorCal* cg = cal && cal->gyro ? &*cal->gyro : nullptr;
    bool have_a = false, have_g = false;
    Eigen::Vector3d last_a = Eigen::Vector3d::Zero(), last_g = Eigen::Vector3d::Zero();
    std::uint8_t last_ca = 0, last_cg = 0;  // the clipped bits of the last sample (a pad holds them)
    // A sensor that gave no sample at all does not hold the other back: nan in its columns.
    const bool no_a = log.accel.sample_count() == 0, no_g = log.gyro.sample_count() == 0;
    const Eigen::Vector3d nan3 = Eigen::Vector3d::Constant(std::nan(""));
    if (no_a && no_g) return out;
    if (no_a) last_a = nan3, have_a = true;
    if (no_g) last_g = nan3, have_g = true;
    const TickData empty{};
    std::map<std::uint32_t, const TickData*> gyr;
    for (const auto& t : log.gyro.ticks) gyr[t.tick] = &t;
    std::vector<std::uint32_t> ticks;  // the ticks with rows: both sensors', or the one that has samples
    for (const auto& t : (no_g ? log.accel.ticks : log.gyro.ticks))
        if (no_a || no_g || acc.count(t.tick)) ticks.push_back(t.tick);  // lost in the other region: no rows
    for (const std::uint32_t k : ticks) {
        const TickData& a = no_a ? empty : *acc.at(k);
        const TickData& g = no_g ? empty : *gyr.at(k);
        Eigen::Vector3d va[kPerTick], vg[kPerTick];
        std::uint8_t ca_bits[kPerTick] = {}, cg_bits[kPerTick] = {};
        const auto fill = [&](const TickData& t, SensorKind kind, const SensorCal* c, Eigen::Vector3d* v,
                              std::uint8_t* bits, Eigen::Vector3d& last, std::uint8_t& last_bits, bool& have) {
            for (int i = 0; i < kPerTick; ++i) {
                if (i < static_cast<int>(t.samples.size())) {
                    const auto& w = t.samples[static_cast<std::size_t>(i)];
                    last = sample_units(w, kind, c, (kind == SensorKind::accel ? log.accel : log.gyro).counts_per_unit);
                    last_bits = sample_clipped(w, kind);
                    have = true;
                } else if (have) {
                    ++rep.padded;
                }
                v[i] = last;
                bits[i] = last_bits;
            }
            if (t.samples.size() > kPerTick) rep.dropped += t.samples.size() - kPerTick;
        };
        if (!no_a) fill(a, SensorKind::accel, ca, va, ca_bits, last_a, last_ca, have_a);
        else std::fill(va, va + kPerTick, nan3);
        if (!no_g) fill(g, SensorKind::gyro, cg, vg, cg_bits, last_g, last_cg, have_g);
        else std::fill(vg, vg + kPerTick, nan3);
        if (!have_a || !have_g) continue;  // nothing yet to pad with
        for (int i = 0; i < kPerTick; ++i) {
            ImuSample s;
            s.t_s = log.tick_time_s(k) - log.tick_period_s + i * log.tick_period_s / kPerTick;
            s.accel_g = va[i];
            s.gyro_dps = vg[i];
            s.accel_clipped = ca_bits[i];
            s.gyro_clipped = cg_bits[i];
            out.samples.push_back(s);
        }
    }
    rep.accel_rate_hz = no_a ? std::nan("") : kPerTick / log.tick_period_s;
    rep.gyro_rate_hz = no_g ? std::nan("") : kPerTick / log.tick_period_s;
    return out;
}

}  // namespace

bool accel_via_aux(const DecodedLog& log) {
    const auto& a = log.accel.ticks;
    const auto& g = log.gyro.ticks;
    if (a.size() < 10 || a.size() != g.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (a[i].tick != g[i].tick || a[i].samples.size() != g[i].samples.size()) return false;
    for (const auto& t : a)
        if (!t.samples.empty()) return t.samples.front() == std::array<std::int16_t, 3>{0, 0, 0};
    return false;
}

ImuSeries to_imu(const DecodedLog& log, Timebase tb, const Calibration* cal, TimebaseReport* report) {
    TimebaseReport rep;
    rep.timebase = tb;
    ImuSeries out;
    if (tb == Timebase::seed) {
        out = seed_series(log, cal, rep);
    } else {
        SensorTimeline a = estimate_timeline(log.accel, SensorKind::accel, cal && cal->accel ? &*cal->accel : nullptr,
                                             log.tick_period_s, log.gaps);
        const SensorTimeline g = estimate_timeline(log.gyro, SensorKind::gyro, cal && cal->gyro ? &*cal->gyro : nullptr,
                                                   log.tick_period_s, log.gaps);
        if (accel_via_aux(log) && !a.t_s.empty()) {
            // The zero record, and any more zeros before the MMA8451Q's first conversion (its
            // turn-on time, 2/ODR + 1 ms, can exceed one gyro period), are not data.
            rep.accel_aux = true;
            const std::size_t first_end = a.segment_start.size() > 1 ? a.segment_start[1] : a.t_s.size();
            std::size_t z = 0;  // leading all-zero register words (before any calibration)
            for (const auto& t : log.accel.ticks) {
                std::size_t k = 0;
                while (k < t.samples.size() && t.samples[k] == std::array<std::int16_t, 3>{0, 0, 0}) ++k;
                z += k;
                if (k < t.samples.size()) break;
            }
            z = std::min(z, first_end);
            for (auto& t : a.t_s) t -= 1.0 / a.rate_hz;
            a.t_s.erase(a.t_s.begin(), a.t_s.begin() + static_cast<long>(z));
            a.value.erase(a.value.begin(), a.value.begin() + static_cast<long>(z));
            a.clipped.erase(a.clipped.begin(), a.clipped.begin() + static_cast<long>(z));
            for (std::size_t k = 1; k < a.segment_start.size(); ++k) a.segment_start[k] -= z;
        }
        rep.accel_rate_hz = a.rate_hz;
        rep.gyro_rate_hz = g.rate_hz;
        rep.accel_segments = a.segment_start.size();
        rep.gyro_segments = g.segment_start.size();
        out = resample_linear(a, g, 100.0);
    }
    rep.rows = out.samples.size();
    if (report) *report = rep;
    return out;
}

}  // namespace emu::host
