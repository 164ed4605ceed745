#include "sweep_results.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "tools/host/plot.hpp"
#include "tools/host/plot_gnuplot.hpp"
#include "tools/host/spawn.hpp"

namespace emu::cli {

namespace fs = std::filesystem;

namespace {

// RFC 4180: a cell with a comma, a quote or a line break is quoted, quotes doubled.
std::string cell(const std::string& s) {
    if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

// A figure as sweep.csv writes it: integers as integers, other numbers in the shortest form
// that reads back as the same double, nothing for null.
std::string number(const nlohmann::ordered_json& v) {
    if (v.is_number_integer()) return std::to_string(v.get<long long>());
    if (v.is_number_unsigned()) return std::to_string(v.get<unsigned long long>());
    if (v.is_number()) return fmt::format("{}", v.get<double>());
    return "";
}

void write_atomically(const fs::path& path, const std::string& text) {
    const fs::path tmp = path.string() + ".tmp";
    {
        std::ofstream f(tmp, std::ios::binary);
        f << text;
        if (!f) throw std::runtime_error(fmt::format("{}: cannot write", tmp.string()));
    }
    fs::rename(tmp, path);
}

bool as_double(const std::string& text, double& v) {
    try {
        v = YAML::Node(text).as<double>();
        return std::isfinite(v);
    } catch (const YAML::Exception&) {
        return false;
    }
}

}  // namespace

std::vector<SweepRow> collect_rows(const SweepSpec& spec, const std::vector<ResolvedPoint>& points, const std::string& out) {
    std::vector<SweepRow> rows;
    for (const auto& p : points) {
        SweepRow r;
        r.point = &p;
        const auto j = p.error.empty() ? read_point(out, p.hash) : nlohmann::ordered_json();
        if (!p.error.empty()) {
            r.status = "error";
            r.error = p.error;
        } else if (!j.is_object()) {
            r.status = "missing";
            r.error = fmt::format("not run: no {}/points/{}/point.json (a shard not run or not merged?)", out, p.hash);
        } else {
            r.status = j.value("status", "error");
            r.error = j.value("error", "");
        }
        for (const auto& name : spec.figures)
            r.figures[name] = j.is_object() && j.contains("figures") && j["figures"].contains(name) ? j["figures"][name]
                                                                                                      : nlohmann::ordered_json();
        rows.push_back(std::move(r));
    }
    return rows;
}

void write_results(const SweepSpec& spec, const std::vector<SweepRow>& rows, const std::string& out) {
    std::string csv = "index,hash";
    for (const auto& a : spec.axes) csv += "," + cell(a.key);
    csv += ",status,error";
    for (const auto& f : spec.figures) csv += "," + f;
    csv += "\n";
    nlohmann::ordered_json json;
    json["sweep"] = spec.path;
    json["scenario"] = spec.scenario;
    json["axes"] = nlohmann::ordered_json::array();
    for (const auto& a : spec.axes) json["axes"].push_back(a.key);
    json["figures"] = spec.figures;
    json["points"] = nlohmann::ordered_json::array();
    for (const auto& r : rows) {
        csv += fmt::format("{},{}", r.point->point.index, r.point->hash);
        nlohmann::ordered_json values;
        for (std::size_t i = 0; i < spec.axes.size(); ++i) {
            csv += "," + cell(r.point->point.values[i]);
            values[spec.axes[i].key] = r.point->point.values[i];
        }
        csv += "," + r.status + "," + cell(r.error);
        for (const auto& f : spec.figures) csv += "," + number(r.figures[f]);
        csv += "\n";
        json["points"].push_back({{"index", r.point->point.index},
                                  {"hash", r.point->hash},
                                  {"values", values},
                                  {"status", r.status},
                                  {"error", r.error},
                                  {"figures", r.figures}});
    }
    fs::create_directories(out);
    write_atomically(fs::path(out) / "sweep.csv", csv);
    write_atomically(fs::path(out) / "sweep.json", json.dump(2) + "\n");
}

std::vector<std::string> write_plots(const SweepSpec& spec, const std::vector<SweepRow>& rows, const std::string& out,
                                     const std::string& gnuplot) {
    using host::plot::gp_string;
    host::require_gnuplot(gnuplot);
    const fs::path dir = fs::path(out) / "plots", gp_dir = dir / "gnuplot";
    fs::create_directories(gp_dir);
    // An axis whose values are all numbers is drawn to scale; any other (a preset's name) as
    // categories, in the order the sweep file lists them.
    std::vector<std::vector<std::string>> categories(spec.axes.size());
    for (std::size_t k = 0; k < spec.axes.size(); ++k) {
        bool numeric = true;
        double v = 0;
        for (const auto& r : rows) numeric = numeric && as_double(r.point->point.values[k], v);
        if (!numeric) categories[k] = spec.axes[k].values;
    }
    // sweep.dat: one line per point that ran: the axes, then the figures (NaN for none).
    std::string dat = "#";
    for (const auto& a : spec.axes) dat += " " + a.key;
    for (const auto& f : spec.figures) dat += " " + f;
    dat += "\n";
    std::vector<bool> drawn(spec.figures.size(), false);
    for (const auto& r : rows) {
        if (r.status != "ok" && r.status != "fail") continue;
        std::string line;
        for (std::size_t k = 0; k < spec.axes.size(); ++k) {
            double v = 0;
            if (categories[k].empty()) {
                as_double(r.point->point.values[k], v);
            } else {
                const auto& c = categories[k];
                v = static_cast<double>(std::find(c.begin(), c.end(), r.point->point.values[k]) - c.begin());
            }
            line += fmt::format("{}{}", line.empty() ? "" : " ", v);
        }
        for (std::size_t f = 0; f < spec.figures.size(); ++f) {
            const auto& v = r.figures[spec.figures[f]];
            drawn[f] = drawn[f] || v.is_number();
            line += " " + (v.is_number() ? fmt::format("{}", v.get<double>()) : std::string("NaN"));
        }
        dat += line + "\n";
    }
    write_atomically(gp_dir / "sweep.dat", dat);
    // One script draws every figure: one gnuplot process, not one per figure.
    std::string gp = "# Names are relative to this script's folder: gnuplot sweep.gp works from any folder.\n"
                     "if (strlen(ARG0) > strlen('sweep.gp')) cd ARG0[1:strlen(ARG0) - strlen('sweep.gp')]\n"
                     "set datafile missing 'NaN'\nset grid lc rgb '#d0d0d0'\n";
    const std::size_t n_axes = spec.axes.size();
    std::vector<std::string> pngs;
    for (std::size_t f = 0; f < spec.figures.size(); ++f) {
        if (!drawn[f]) continue;
        const std::string name = spec.figures[f];
        gp += fmt::format("set terminal pngcairo size {},500 enhanced font 'DejaVu Sans,11'\nset output {}\n",
                          std::max<std::size_t>(600, 520 * n_axes), gp_string("../" + name + ".png"));
        gp += fmt::format("set multiplot layout 1,{} title {} noenhanced\n", n_axes, gp_string(name + " (sweep " + spec.path + ")"));
        for (std::size_t k = 0; k < n_axes; ++k) {
            gp += fmt::format("set xlabel {} noenhanced\nset ylabel {} noenhanced\n", gp_string(spec.axes[k].key), gp_string(name));
            if (categories[k].empty()) {
                // Rotated: a clock error's six-digit tics would run into each other.
                gp += "set xtics autofreq rotate by -30\nset offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n";
            } else {
                std::string tics;
                for (std::size_t c = 0; c < categories[k].size(); ++c)
                    tics += fmt::format("{}{} {}", c ? ", " : "", gp_string(categories[k][c]), c);
                gp += fmt::format("set xtics ({}) rotate by -30\nset offsets 0.5, 0.5, graph 0.05, graph 0.05\n", tics);
            }
            gp += fmt::format("plot 'sweep.dat' using {}:{} with points pt 7 ps 1.2 notitle\n", k + 1, n_axes + f + 1);
        }
        gp += "unset multiplot\nunset output\n";
        pngs.push_back((dir / (name + ".png")).string());
    }
    write_atomically(gp_dir / "sweep.gp", gp);
    if (pngs.empty()) return pngs;
    std::string error;
    const std::string log = (gp_dir / "sweep.log").string();
    const int rc = host::run_process({gnuplot, (gp_dir / "sweep.gp").string()}, "/dev/null", log, error);
    if (rc != 0) {
        std::ifstream l(log);
        std::stringstream ss;
        ss << l.rdbuf();
        throw host::PlotError(fmt::format("gnuplot failed on {} (exit status {}): {}", (gp_dir / "sweep.gp").string(), rc,
                                          error.empty() ? ss.str() : error));
    }
    fs::remove(log);
    return pngs;
}

}  // namespace emu::cli
