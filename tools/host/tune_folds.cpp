#include "tools/host/tune_folds.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "tools/host/broad.hpp"
#include "tools/host/broad_reference.hpp"
#include "tools/host/units.hpp"
#include "tools/host/calibration.hpp"
#include "tools/host/csv.hpp"
#include "tools/host/metrics.hpp"
#include "tools/host/pipeline.hpp"
#include "tools/host/timebase.hpp"

namespace emu::host {

namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

// A trial's name: its file's, less .cols.gz or .csv.
std::string trial_name(const std::string& path) {
    std::string name = fs::path(path).filename().string();
    for (const std::string ext : {".cols.gz", ".csv"})
        if (name.size() > ext.size() && name.compare(name.size() - ext.size(), ext.size(), ext) == 0)
            name.resize(name.size() - ext.size());
    return name;
}

// What run_broad runs, with the device-like series and the truth made once for every point.
struct PreparedTrial {
    ImuSeries recorded, device;
    TruthSeries truth;
};

const Json& key(const Json& j, const std::string& dir, const std::string& path) {
    const Json* at = &j;
    std::size_t from = 0;
    while (from <= path.size()) {
        const std::size_t dot = path.find('.', from);
        const std::string k = path.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
        if (!at->is_object() || !at->contains(k))
            throw std::invalid_argument(fmt::format(
                "{}/summary.json: no '{}': emu tune --run takes a folder written by `emu run` with its PC side "
                "(analysis.enabled) and a truth (an IMU-board scenario with motion)", dir, path));
        at = &(*at)[k];
        if (dot == std::string::npos) break;
        from = dot + 1;
    }
    return *at;
}

}  // namespace

TuneFold broad_fold(const std::string& path) {
    const std::string name = trial_name(path);
    const auto ref = broad_reference(name);
    if (!ref) {
        std::string list;
        for (const auto& n : broad_trials()) list += "\n  " + n;
        throw std::invalid_argument(fmt::format(
            "{}: no reference figure for trial '{}' (data/broad/README.md has them for the eight shipped trials, and "
            "tune's loss needs one); give one of:{}", path, name, list));
    }
    const BroadTrial trial = read_broad(path);
    auto p = std::make_shared<PreparedTrial>();
    p->recorded = trial.imu;
    p->device = device_like(trial.imu, 100.0);
    p->truth = broad_truth(trial, Mount{});
    TuneFold f;
    f.name = name.substr(0, name.find('_'));
    f.kind = "broad";
    f.conditions = {"recorded", "device"};
    f.reference_deg = {ref->recorded_deg, ref->device_deg};
    f.reference_name = "VQF";
    // As run_broad: mount zero, dt from t_s, scored on every row the truth counts.
    f.evaluate = [p](const std::string& filter, const FilterParams& params) {
        return std::vector<double>{
            score_orientation(fuse(p->recorded, filter, params, Mount{}), p->truth).inclination_rmse_deg,
            score_orientation(fuse(p->device, filter, params, Mount{}), p->truth).inclination_rmse_deg};
    };
    return f;
}

namespace {

struct PreparedRun {
    std::vector<ImuSeries> segments;  // on the truth's clock
    TruthSeries truth;
    Mount mount;
    double score_from_s = 0;
    double score(const std::string& filter, const FilterParams& params) const {
        return score_orientation(fuse_segments(segments, filter, params, mount), truth, score_from_s).inclination_rmse_deg;
    }
};

}  // namespace

TuneFold run_fold(const std::string& dir, const Mount& mount, double score_from_s) {
    const fs::path summary_path = fs::path(dir) / "summary.json";
    std::ifstream sf(summary_path);
    if (!sf)
        throw std::invalid_argument(fmt::format("{}: cannot read it: --run takes a folder written by `emu run`",
                                                summary_path.string()));
    Json s;
    try {
        s = Json::parse(sf);
    } catch (const Json::exception& e) {
        throw std::invalid_argument(fmt::format("{}: not JSON ({})", summary_path.string(), e.what()));
    }
    const std::string used = key(s, dir, "pc.source").get<std::string>();
    const std::string source = used == "uart.bin" ? "uart" : used == "flash.bin" ? "flash" : "";
    if (source.empty())
        throw std::invalid_argument(fmt::format("{}: pc.source '{}': expected uart.bin or flash.bin",
                                                summary_path.string(), used));
    const std::string tb_name = key(s, dir, "pc.timebase").get<std::string>();
    if (tb_name != "seed" && tb_name != "resample")
        throw std::invalid_argument(fmt::format("{}: pc.timebase '{}': expected resample or seed",
                                                summary_path.string(), tb_name));
    const std::string cal_path = key(s, dir, "pc.calibration").get<std::string>();
    const Json& segs = key(s, dir, "pc.segments");
    const Json& gyro_json = key(s, dir, "orientation.baselines.gyro.inclination_rmse_deg");
    if (!gyro_json.is_number())
        throw std::invalid_argument(fmt::format("{}: orientation.baselines.gyro.inclination_rmse_deg is not a number: the "
                                                "gyro alone gave no figure, so the run has no reference for the loss",
                                                summary_path.string()));
    // The calibration the run used: its values in summary.json (pc.calibration_values), else (a
    // folder from before they were recorded) the file pc.calibration names, from here.
    const Json* cal_values = s.contains("pc") && s["pc"].contains("calibration_values") ? &s["pc"]["calibration_values"] : nullptr;
    if (!cal_path.empty() && !cal_values && !fs::exists(cal_path))
        throw std::invalid_argument(fmt::format(
            "{}: its calibration (pc.calibration) {} is not found from here: run emu tune from the folder emu run "
            "was run from (the repository's root for the shipped scenarios)", summary_path.string(), cal_path));

    std::string decoded_from;
    DecodedLog log = decode_run_source(dir, source, decoded_from);
    // A firmware with the logger's tick_pr1 parameter ticked at (PR1 + 1) / 32768 s, as emu run's
    // PC side assumed (tools/emu/scenario_firmware.cpp).
    if (s.contains("firmware_params") && s["firmware_params"].contains("tick_pr1") && s["firmware_params"]["tick_pr1"].is_number())
        log.tick_period_s = (s["firmware_params"]["tick_pr1"].get<double>() + 1.0) / kTimer1Hz;
    if (s.contains("firmware_params") && s["firmware_params"].contains("accel_range_g") &&
        s["firmware_params"]["accel_range_g"].is_number())
        log.accel.counts_per_unit = units::accel_counts_per_g(s["firmware_params"]["accel_range_g"].get<double>());
    if (s.contains("firmware_params") && s["firmware_params"].contains("gyro_range_dps") &&
        s["firmware_params"]["gyro_range_dps"].is_number())
        log.gyro.counts_per_unit = units::gyro_lsb_per_dps(s["firmware_params"]["gyro_range_dps"].get<double>());
    Calibration cal;
    if (cal_values)
        cal = calibration_from_json(*cal_values, summary_path.string() + ": pc.calibration_values");
    else if (!cal_path.empty())
        cal = read_calibration(cal_path);
    const ImuSeries imu =
        to_imu(log, tb_name == "seed" ? Timebase::seed : Timebase::resample, cal_path.empty() ? nullptr : &cal);
    const std::vector<ImuSeries> parts = split_segments(imu, log);
    std::vector<double> offsets;
    if (segs.empty()) offsets.push_back(key(s, dir, "pc.time_offset_s").get<double>());
    for (const auto& g : segs) offsets.push_back(g.at("time_offset_s").get<double>());
    if (offsets.size() != parts.size())
        throw std::invalid_argument(fmt::format("{}: pc.segments has {} segments, the log in {} {}: the folder's files "
                                                "are not those of one run", summary_path.string(), offsets.size(),
                                                decoded_from, parts.size()));

    auto p = std::make_shared<PreparedRun>();
    p->segments = place_segments(parts, offsets);
    p->truth = truth_series(read_csv((fs::path(dir) / "truth.csv").string()));
    p->mount = mount;
    p->score_from_s = score_from_s;
    const double gyro = p->score("gyro", FilterParams{}), expected = gyro_json.get<double>();
    if (!(std::abs(gyro - expected) <= 1e-9 * std::max(1.0, std::abs(expected))))
        throw std::invalid_argument(fmt::format(
            "{}: the gyro alone gives {:.6f}° here but {:.6f}° in the run (orientation.baselines.gyro): the run was made "
            "with another mount or analysis.score_from_s than --mount {:g},{:g},{:g} --score-from-s {:g}, or its files "
            "changed since", dir, gyro, expected, mount.roll_deg, mount.pitch_deg, mount.yaw_deg, score_from_s));

    TuneFold f;
    f.name = dir;
    f.kind = "run";
    f.conditions = {"run"};
    f.reference_deg = {gyro};
    f.reference_name = "gyro only";
    f.evaluate = [p](const std::string& filter, const FilterParams& params) {
        return std::vector<double>{p->score(filter, params)};
    };
    return f;
}

}  // namespace emu::host
