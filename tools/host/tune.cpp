#include "tools/host/tune.hpp"

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

namespace emu::host {

GridAxis parse_grid_axis(const std::string& text) {
    const std::size_t eq = text.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
        throw std::invalid_argument(
            fmt::format("--grid '{}': expected name=value,value,..., e.g. --grid beta=0.02,0.041", text));
    GridAxis a;
    a.name = text.substr(0, eq);
    const std::string list = text.substr(eq + 1);
    std::size_t from = 0;
    while (true) {
        const std::size_t comma = list.find(',', from);
        const std::string value = list.substr(from, comma == std::string::npos ? std::string::npos : comma - from);
        char* end = nullptr;
        errno = 0;
        const double v = std::strtod(value.c_str(), &end);
        if (value.empty() || *end != '\0' || errno != 0 || !std::isfinite(v))
            throw std::invalid_argument(fmt::format("--grid '{}': '{}' is not a finite number", text, value));
        a.values.push_back(v);
        if (comma == std::string::npos) break;
        from = comma + 1;
    }
    return a;
}

std::vector<FilterParams> grid_points(const FilterInfo& info, const std::vector<GridAxis>& axes) {
    if (axes.empty())
        throw std::invalid_argument(fmt::format("no --grid: give at least one parameter of '{}' and its values, "
                                                "e.g. --grid {}=...", info.name,
                                                info.params.empty() ? "name" : info.params.front().name));
    std::set<std::string> names;
    for (const auto& a : axes) {
        FilterParams one;
        one.values[a.name] = a.values.front();
        (void)resolve_params(info, one);  // an unknown name: its message lists the filter's parameters
        if (!names.insert(a.name).second)
            throw std::invalid_argument(fmt::format("--grid {}: given twice; give all its values in one --grid", a.name));
        std::set<double> seen;
        for (const double v : a.values)
            if (!seen.insert(v).second)
                throw std::invalid_argument(fmt::format("--grid {}: the value {} is given twice", a.name, v));
    }
    std::vector<FilterParams> points(1);
    for (const auto& a : axes) {
        std::vector<FilterParams> next;
        for (const auto& p : points)
            for (const double v : a.values) {
                FilterParams q = p;
                q.values[a.name] = v;
                next.push_back(q);
            }
        points = next;
    }
    return points;
}

double tune_loss(const TuneTable& t, std::size_t point, std::optional<std::size_t> held_out) {
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t f = 0; f < t.reference.size(); ++f) {
        if (held_out && *held_out == f) continue;
        for (std::size_t c = 0; c < t.reference[f].size(); ++c) {
            const double r = t.rmse.at(point).at(f).at(c);
            if (!std::isfinite(r) || !(r > 0)) return std::numeric_limits<double>::infinity();
            sum += std::log(r / t.reference[f][c]);
            ++n;
        }
    }
    return n ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
}

std::size_t best_point(const TuneTable& t, std::optional<std::size_t> held_out) {
    if (t.rmse.empty()) throw std::invalid_argument("tune: no grid point");
    std::size_t best = 0;
    double best_loss = tune_loss(t, 0, held_out);
    for (std::size_t p = 1; p < t.rmse.size(); ++p) {
        const double l = tune_loss(t, p, held_out);
        if (l < best_loss) {
            best = p;
            best_loss = l;
        }
    }
    return best;
}

std::vector<FoldChoice> leave_one_out(const TuneTable& t) {
    if (t.reference.size() < 2)
        throw std::invalid_argument(fmt::format("leave-one-out needs at least two folds (trials or runs); got {}",
                                                t.reference.size()));
    std::vector<FoldChoice> out;
    for (std::size_t k = 0; k < t.reference.size(); ++k) {
        FoldChoice c;
        c.chosen = best_point(t, k);
        c.loss_others = tune_loss(t, c.chosen, k);
        out.push_back(c);
    }
    return out;
}

std::string point_label(const std::vector<GridAxis>& axes, const FilterParams& point) {
    std::string s;
    for (const auto& a : axes) s += fmt::format("{}{}={}", s.empty() ? "" : " ", a.name, point.values.at(a.name));
    return s;
}

TuneResult run_tune(const std::string& filter, const std::vector<GridAxis>& axes, const std::vector<TuneFold>& folds,
                    int jobs, const std::function<void(std::size_t, std::size_t)>& progress) {
    const FilterInfo& info = find_filter(filter);
    TuneResult r;
    r.filter = filter;
    r.axes = axes;
    r.points = grid_points(info, axes);
    r.defaults = resolve_params(info, FilterParams{}).all;
    r.folds = folds;
    if (folds.size() < 2)
        throw std::invalid_argument(fmt::format("leave-one-out needs at least two folds (trials or runs); got {}",
                                                folds.size()));
    if (jobs < 1) throw std::invalid_argument(fmt::format("--jobs {}: expected 1 or more", jobs));
    std::set<std::string> names;
    for (const auto& f : folds)
        if (!names.insert(f.name).second)
            throw std::invalid_argument(fmt::format("fold '{}' is given twice: each trial or run is one fold", f.name));
    for (const auto& f : folds) r.table.reference.push_back(f.reference_deg);

    // Task i: point i / folds.size() (the last point: the defaults) on fold i % folds.size().
    const std::size_t np = r.points.size() + 1, nf = folds.size(), tasks = np * nf;
    std::vector<std::vector<std::vector<double>>> rmse(np, std::vector<std::vector<double>>(nf));
    std::vector<std::size_t> folds_done(np, 0);
    std::size_t points_done = 0;
    std::atomic<std::size_t> next{0};
    std::mutex mu;
    std::exception_ptr error;
    const auto work = [&] {
        while (true) {
            const std::size_t i = next.fetch_add(1);
            if (i >= tasks) return;
            const std::size_t p = i / nf, f = i % nf;
            try {
                rmse[p][f] = folds[f].evaluate(filter, p < r.points.size() ? r.points[p] : FilterParams{});
            } catch (...) {
                std::lock_guard<std::mutex> lock(mu);
                if (!error) error = std::current_exception();
                next = tasks;
                return;
            }
            std::lock_guard<std::mutex> lock(mu);
            if (++folds_done[p] == nf && progress) progress(++points_done, np);
        }
    };
    std::vector<std::thread> pool;
    for (int j = 1; j < jobs && static_cast<std::size_t>(j) < tasks; ++j) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
    if (error) std::rethrow_exception(error);

    r.defaults_rmse = rmse.back();
    rmse.pop_back();
    r.table.rmse = rmse;
    for (std::size_t p = 0; p < r.points.size(); ++p) r.loss_all.push_back(tune_loss(r.table, p, std::nullopt));
    {
        TuneTable d{r.table.reference, {r.defaults_rmse}};
        r.defaults_loss_all = tune_loss(d, 0, std::nullopt);
    }
    r.best_all = best_point(r.table, std::nullopt);
    r.choices = leave_one_out(r.table);
    std::vector<std::size_t> votes(r.points.size(), 0);
    for (const auto& c : r.choices) ++votes[c.chosen];
    for (std::size_t p = 0; p < votes.size(); ++p)
        if (votes[p] > r.majority_count) {
            r.majority = p;
            r.majority_count = votes[p];
        }
    for (std::size_t p = 0; p < r.points.size() && !r.defaults_point; ++p) {
        bool same = true;
        for (const auto& [name, v] : r.points[p].values) same = same && r.defaults.at(name) == v;
        if (same) r.defaults_point = p;
    }
    return r;
}

}  // namespace emu::host
