#include "tools/host/tune_report.hpp"

#include <cctype>
#include <cmath>

#include <fmt/format.h>

#include "tools/host/json_number.hpp"

namespace emu::host {

using Json = nlohmann::ordered_json;

namespace {

std::string deg(double v) { return std::isfinite(v) ? fmt::format("{:.3f}", v) : "n/a"; }
std::string loss(double v) { return std::isfinite(v) ? fmt::format("{:+.4f}", v) : "inf"; }

// A fold's figure in condition c (0: as recorded or the run, 1: as the device records it).
std::string cell(const TuneFold& f, const std::vector<double>& v, std::size_t c) {
    return c < f.conditions.size() ? deg(v.at(c)) : "—";
}

std::string fold_label(const TuneFold& f) { return f.kind == "run" ? "run " + f.name : f.name; }

Json params_json(const std::vector<GridAxis>& axes, const FilterParams& p) {
    Json j = Json::object();
    for (const auto& a : axes) j[a.name] = p.values.at(a.name);
    return j;
}

Json per_condition(const TuneFold& f, const std::vector<double>& v) {
    Json j = Json::object();
    for (std::size_t c = 0; c < f.conditions.size(); ++c) j[f.conditions[c]] = number_or_null(v.at(c));
    return j;
}

Json per_fold(const TuneResult& r, const std::vector<std::vector<double>>& v) {
    Json j = Json::object();
    for (std::size_t f = 0; f < r.folds.size(); ++f) j[r.folds[f].name] = per_condition(r.folds[f], v[f]);
    return j;
}

std::string defaults_label(const TuneResult& r) {
    std::string s;
    for (const auto& a : r.axes) s += fmt::format("{}{}={}", s.empty() ? "" : " ", a.name, r.defaults.at(a.name));
    return s;
}

std::string verdict(const TuneResult& r) {
    const std::string maj = point_label(r.axes, r.points[r.majority]);
    std::size_t tied = 0;
    for (std::size_t p = 0; p < r.points.size(); ++p) {
        std::size_t n = 0;
        for (const auto& c : r.choices) n += c.chosen == p;
        tied += n == r.majority_count;
    }
    std::string s = fmt::format("chosen by most folds: {} ({} of {}{}); the defaults ({}) ", maj, r.majority_count,
                                r.folds.size(), tied > 1 ? fmt::format(", tied with {} more: the first on the grid", tied - 1) : "",
                                defaults_label(r));
    if (!r.defaults_point) return s + "are not on the grid";
    return s + (*r.defaults_point == r.majority ? "are that point" : "are not that point");
}

}  // namespace

std::string tune_text(const TuneResult& r) {
    std::size_t broad = 0, runs = 0;
    for (const auto& f : r.folds) (f.kind == "run" ? runs : broad) += 1;
    std::string names;
    for (const auto& a : r.axes) names += (names.empty() ? "" : " x ") + a.name;
    std::string s = fmt::format("emu tune: {}, {} grid points ({}) and the defaults, on {} folds ({} BROAD trials x 2 "
                                "conditions, {} runs)\n", r.filter, r.points.size(), names, r.folds.size(), broad, runs);
    s += "loss: mean over folds and conditions of ln(inclination RMSE / reference); reference: VQF (BROAD), the gyro "
         "alone (runs)\n\n";
    s += fmt::format("  {:<4} {:<36} {:>10}\n", "#", "grid point", "loss(all)");
    for (std::size_t p = 0; p < r.points.size(); ++p)
        s += fmt::format("  {:<4} {:<36} {:>10}\n", p, point_label(r.axes, r.points[p]), loss(r.loss_all[p]));
    s += fmt::format("  {:<4} {:<36} {:>10}\n\n", "-", "defaults: " + defaults_label(r), loss(r.defaults_loss_all));
    s += "leave one out: the point of least loss over the other folds, scored on the held-out one (inclination RMSE, "
         "deg; rec = as recorded or the run, dev = as the device records it)\n";
    s += fmt::format("  {:<14} {:<30} {:>12} {:>8} {:>8} {:>9} {:>8} {:>8} {:>8}\n", "held out", "chosen", "loss(others)",
                     "rec", "dev", "def rec", "def dev", "ref rec", "ref dev");
    for (std::size_t k = 0; k < r.folds.size(); ++k) {
        const TuneFold& f = r.folds[k];
        const FoldChoice& c = r.choices[k];
        const auto& held = r.table.rmse[c.chosen][k];
        s += fmt::format("  {:<14} {:<30} {:>12} {:>8} {:>8} {:>9} {:>8} {:>8} {:>8}\n", fold_label(f),
                         point_label(r.axes, r.points[c.chosen]), loss(c.loss_others), cell(f, held, 0), cell(f, held, 1),
                         cell(f, r.defaults_rmse[k], 0), cell(f, r.defaults_rmse[k], 1), cell(f, f.reference_deg, 0),
                         cell(f, f.reference_deg, 1));
    }
    s += fmt::format("\nbest over all folds: {} (loss {})\n", point_label(r.axes, r.points[r.best_all]),
                     loss(r.loss_all[r.best_all]));
    s += verdict(r) + "\n";
    return s;
}

Json tune_json(const TuneResult& r) {
    Json j;
    j["filter"] = r.filter;
    j["loss"] = "mean over folds and conditions of ln(inclination_rmse_deg / reference_deg)";
    Json grid = Json::array();
    for (const auto& a : r.axes) grid.push_back({{"name", a.name}, {"values", a.values}});
    j["grid"] = grid;
    Json defaults = Json::object();
    for (const auto& [k, v] : r.defaults) defaults[k] = v;
    j["defaults"] = defaults;
    Json folds = Json::array();
    for (const auto& f : r.folds)
        folds.push_back({{"name", f.name},
                         {"kind", f.kind},
                         {"reference", f.reference_name},
                         {"reference_deg", per_condition(f, f.reference_deg)}});
    j["folds"] = folds;
    Json points = Json::array();
    for (std::size_t p = 0; p < r.points.size(); ++p)
        points.push_back({{"params", params_json(r.axes, r.points[p])},
                          {"loss_all", number_or_null(r.loss_all[p])},
                          {"inclination_rmse_deg", per_fold(r, r.table.rmse[p])}});
    j["points"] = points;
    j["at_defaults"] = {{"loss_all", number_or_null(r.defaults_loss_all)},
                        {"inclination_rmse_deg", per_fold(r, r.defaults_rmse)}};
    Json loo = Json::array();
    for (std::size_t k = 0; k < r.folds.size(); ++k) {
        const auto& c = r.choices[k];
        const TuneFold& f = r.folds[k];
        loo.push_back({{"held_out", f.name},
                       {"chosen_point", c.chosen},
                       {"chosen_params", params_json(r.axes, r.points[c.chosen])},
                       {"loss_others", number_or_null(c.loss_others)},
                       {"held_out_rmse_deg", per_condition(f, r.table.rmse[c.chosen][k])},
                       {"defaults_rmse_deg", per_condition(f, r.defaults_rmse[k])},
                       {"reference_deg", per_condition(f, f.reference_deg)}});
    }
    j["leave_one_out"] = loo;
    j["best_all"] = {{"point", r.best_all},
                     {"params", params_json(r.axes, r.points[r.best_all])},
                     {"loss_all", number_or_null(r.loss_all[r.best_all])}};
    j["majority"] = {{"point", r.majority},
                     {"params", params_json(r.axes, r.points[r.majority])},
                     {"folds", r.majority_count}};
    j["defaults_point"] = r.defaults_point ? Json(*r.defaults_point) : Json(nullptr);
    j["defaults_equal_majority"] = r.defaults_point && *r.defaults_point == r.majority;
    return j;
}

std::string tune_markdown(const TuneResult& r, const std::string& command) {
    std::string md = fmt::format(
        "Leave-one-out cross-validation of `{}` (`{}`): for each fold, the grid point of least loss over the other "
        "folds, and the held-out fold's inclination RMSE (deg) there; loss = mean over folds and conditions of "
        "ln(RMSE / reference). \"As device\": resampled to 100 Hz, clipped to ±2 g / ±250 °/s, quantised "
        "(`device_like`).\n\n", r.filter, command);
    md += "| held out | chosen parameters | held out, as recorded | held out, as device | defaults, as recorded | "
          "defaults, as device | reference, as recorded / as device |\n";
    md += "|---|---|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < r.folds.size(); ++k) {
        const TuneFold& f = r.folds[k];
        const auto& held = r.table.rmse[r.choices[k].chosen][k];
        const std::string ref = f.kind == "run"
                                    ? fmt::format("gyro only {}", deg(f.reference_deg[0]))
                                    : fmt::format("VQF {} / {}", deg(f.reference_deg[0]), deg(f.reference_deg[1]));
        md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", f.kind == "run" ? "run `" + f.name + "`" : f.name,
                          point_label(r.axes, r.points[r.choices[k].chosen]), cell(f, held, 0), cell(f, held, 1),
                          cell(f, r.defaults_rmse[k], 0), cell(f, r.defaults_rmse[k], 1), ref);
    }
    md += fmt::format("\nBest over all folds: {} (loss {}; the defaults: {}). {}.\n",
                      point_label(r.axes, r.points[r.best_all]), loss(r.loss_all[r.best_all]),
                      loss(r.defaults_loss_all), [&] {
                          std::string v = verdict(r);
                          v[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(v[0])));
                          return v;
                      }());
    return md;
}

}  // namespace emu::host
