// `emu plot` (tools/host/plot.hpp) on a small synthetic run folder: every figure is drawn, is a
// PNG of real size, and the same folder gives the same files. Needs gnuplot (gnuplot-nox): a
// missing gnuplot fails here with the message the CLI prints, it is not skipped.
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include <doctest/doctest.h>
#include <fmt/format.h>

#include "tools/host/motion_params.hpp"
#include "tools/host/plot.hpp"
#include "support/scratch.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string slurp(const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
}

void write(const std::string& p, const std::string& text) {
    std::ofstream f(p, std::ios::binary);
    f << text;
}

std::string orientation_rows(double roll_err_deg, double drift_dps, bool p_trace) {
    std::string s = "t_s,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg";
    s += p_trace ? ",p_trace\n" : "\n";
    for (int i = 0; i <= 1000; ++i) {
        const double t = i * 0.01;
        const double roll = 30 * std::sin(2 * kPi * 0.5 * t) + roll_err_deg * std::sin(2 * kPi * 0.1 * t) + drift_dps * t;
        const double pitch = 10 * std::sin(2 * kPi * 0.25 * t) - 0.5 * drift_dps * t;
        const Eigen::Quaterniond q = Eigen::AngleAxisd(pitch * kPi / 180, Eigen::Vector3d::UnitY()) *
                                     Eigen::AngleAxisd(roll * kPi / 180, Eigen::Vector3d::UnitX());
        s += fmt::format("{:.6f},{:.9f},{:.9f},{:.9f},{:.9f},{:.6f},{:.6f},0.000000", t, q.w(), q.x(), q.y(), q.z(),
                         roll, pitch);
        if (p_trace) s += fmt::format(",{:.9f}", 0.1 * std::exp(-t / 0.03) + 1e-4 * (1 + 0.2 * std::sin(t)));
        s += "\n";
    }
    return s;
}

// A run folder with every input of every figure (10 s).
void make_run(const std::string& dir) {
    std::system(fmt::format("rm -rf '{}' && mkdir -p '{}'", dir, dir).c_str());
    // truth.csv: the orientation and a back-and-forth translation along north.
    std::string truth = "t_s,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg,gx_dps,gy_dps,gz_dps,ax_g,ay_g,az_g,vn_mps,ve_mps,"
                        "vd_mps,pn_m,pe_m,pd_m\n";
    std::vector<emu::host::MotionSample> motion;
    for (int i = 0; i <= 1000; ++i) {
        const double t = i * 0.01, w = 2 * kPi * 0.5;
        const double roll = 30 * std::sin(w * t), pitch = 10 * std::sin(2 * kPi * 0.25 * t);
        const double pn = 0.2 * (1 - std::cos(w * t)), vn = 0.2 * w * std::sin(w * t);
        truth += fmt::format("{:.6f},1,0,0,0,{:.6f},{:.6f},0,0,0,0,0,0,1,{:.6f},0,0,{:.6f},0,0\n", t, roll, pitch, vn, pn);
        emu::host::MotionSample m;
        m.t_s = t;
        m.accel_n_mps2 = Eigen::Vector3d(0.2 * w * w * std::cos(w * t), 0, 0);
        m.vel_n_mps = Eigen::Vector3d(vn + 0.01 * t, 0.005, -0.003);
        m.pos_n_m = Eigen::Vector3d(pn + 0.005 * t * t, 0.005 * t, 0);
        motion.push_back(m);
    }
    write(dir + "/truth.csv", truth);
    write(dir + "/orientation.csv", orientation_rows(0.8, 0, true));
    write(dir + "/orientation_gyro.csv", orientation_rows(0, 0.4, false));
    emu::host::write_motion_csv(dir + "/motion.csv", motion);
    // ticks.csv: 11-12 accelerometer and 9-10 gyro samples per tick (the seed's), one overflow.
    std::string ticks = "tick,t_s,accel_samples,gyro_samples,accel_lost,gyro_lost\n";
    for (int k = 0; k < 100; ++k)
        ticks += fmt::format("{},{:.6f},{},{},{},0\n", k, k * 0.100006, 11 + (k % 3 == 0), 9 + (k % 4 == 0), k == 50 ? 1 : 0);
    write(dir + "/ticks.csv", ticks);
    // trace.json in the layout of emu/sim/perfetto_writer.cpp: Timer1 ISRs of ~7 ms reading
    // the FIFOs, I2C transactions and a flash program inside, sleep between.
    std::string tr = "{\"displayTimeUnit\":\"ns\",\"traceEvents\":[\n"
                     "{\"ph\":\"M\",\"pid\":1,\"name\":\"process_name\",\"args\":{\"name\":\"emu\"}},\n";
    const char* tracks[] = {"counters", "I2C2", "power", "CPU", "flash"};
    for (int i = 0; i < 5; ++i)
        tr += fmt::format("{{\"ph\":\"M\",\"pid\":1,\"tid\":{},\"name\":\"thread_name\",\"args\":{{\"name\":\"{}\"}}}},\n",
                          i + 1, tracks[i]);
    auto ev = [&tr](char ph, int tid, double t_us, const std::string& name) {
        tr += fmt::format("{{\"ph\":\"{}\",\"pid\":1,\"tid\":{},\"ts\":{:.3f},\"name\":\"{}\"}},\n", ph, tid, t_us, name);
    };
    auto counter = [&tr](double t_us, const std::string& name, int v) {
        tr += fmt::format("{{\"ph\":\"C\",\"pid\":1,\"tid\":1,\"ts\":{:.3f},\"name\":\"{}\",\"args\":{{\"value\":{}}}}},\n",
                          t_us, name, v);
    };
    counter(0, "battery.mV", 6900);
    for (int k = 0; k < 100; ++k) {
        const double t0 = k * 100006.0 + 50;
        ev('E', 3, t0, "Sleep");
        ev('B', 4, t0, "T1");
        for (int j = 0; j < 11; ++j) {
            ev('B', 2, t0 + 20 + j * 300, "transaction");
            ev('E', 2, t0 + 20 + j * 300 + 250, "transaction");
            counter(t0 + 20 + j * 300 + 250, "mma8451q.fifo", 10 - j);
        }
        counter(t0 + 3500, "gyro.fifo", 0);
        ev('B', 5, t0 + 4000, "busy");
        ev('E', 5, t0 + 5500, "busy");
        ev('E', 4, t0 + 6000 + 500 * (k % 5), "T1");
        ev('B', 3, t0 + 6600 + 500 * (k % 5), "Sleep");
        for (int j = 1; j <= 9; ++j) {
            counter(t0 + j * 9000.0, "mma8451q.fifo", j);
            counter(t0 + j * 11000.0, "gyro.fifo", 8 * j);
        }
    }
    counter(9.0e6, "battery.mV", 6899);
    tr += "{\"ph\":\"E\",\"pid\":1,\"tid\":3,\"ts\":10000700.000,\"name\":\"Sleep\"}\n]}\n";
    write(dir + "/trace.json", tr);
}

bool is_png(const std::string& bytes) { return bytes.size() > 8 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0; }

}  // namespace

TEST_CASE("plot: every figure of a synthetic run folder is a real PNG, and the same folder gives the same files") {
    const std::string dir = (emu::test::scratch_folder("plot") / "run").string();
    make_run(dir);
    const auto r = emu::host::make_plots(dir, dir + "/plots");
    CHECK(r.skipped.empty());
    const char* names[] = {"orientation", "error", "p_trace", "samples_per_tick", "fifo_isr", "motion"};
    REQUIRE(r.written.size() == 6);
    for (std::size_t i = 0; i < 6; ++i) {
        CAPTURE(names[i]);
        CHECK(r.written[i] == dir + "/plots/" + names[i] + ".png");
        const std::string png = slurp(r.written[i]);
        CHECK(is_png(png));
        CHECK(png.size() > 20000);  // a drawn figure with curves, not an empty canvas (~3 KB)
        CHECK(!slurp(dir + "/plots/gnuplot/" + names[i] + ".gp").empty());
    }
    // Deterministic: a second run into another folder gives the same PNG bytes.
    const auto again = emu::host::make_plots(dir, dir + "/plots2");
    REQUIRE(again.written.size() == 6);
    for (std::size_t i = 0; i < 6; ++i) CHECK(slurp(r.written[i]) == slurp(again.written[i]));
}

TEST_CASE("plot: figures whose inputs are missing are skipped with the reason") {
    const std::string dir = (emu::test::scratch_folder("plot") / "partial").string();
    make_run(dir);
    std::remove((dir + "/trace.json").c_str());
    std::remove((dir + "/motion.csv").c_str());
    std::remove((dir + "/ticks.csv").c_str());
    write(dir + "/orientation.csv", orientation_rows(0.8, 0, false));  // no p_trace column
    const auto r = emu::host::make_plots(dir, dir + "/plots");
    CHECK(r.written.size() == 2);  // orientation, error
    REQUIRE(r.skipped.size() == 4);
    CHECK(r.skipped[0].find("no p_trace column") != std::string::npos);
    CHECK(r.skipped[1].find("no ticks.csv") != std::string::npos);
    CHECK(r.skipped[2].find("no trace.json") != std::string::npos);
    CHECK(r.skipped[3].find("no motion.csv") != std::string::npos);
}

TEST_CASE("plot: bad input and a missing gnuplot give messages that say what to do") {
    const std::string dir = (emu::test::scratch_folder("plot") / "bad").string();
    make_run(dir);
    emu::host::PlotOptions o;
    o.gnuplot = "/nonexistent/gnuplot";
    CHECK_THROWS_WITH_AS(emu::host::make_plots(dir, dir + "/plots", o),
                         doctest::Contains("install gnuplot-nox: scripts/install-deps.sh"), emu::host::PlotError);
    CHECK_THROWS_WITH_AS(emu::host::make_plots("/nonexistent/run", "/tmp/x"), doctest::Contains("no such run folder"),
                         emu::host::PlotError);
    write(dir + "/trace.json", "{\"traceEvents\":[{\"ph\":\"B\",");
    CHECK_THROWS_WITH_AS(emu::host::make_plots(dir, dir + "/plots"),
                         doctest::Contains("trace.json: byte 27: not JSON"), emu::host::PlotError);
    write(dir + "/trace.json", "{\"traceEvents\":[{\"ph\":\"B\",\"tid\":4}]}");
    CHECK_THROWS_WITH_AS(emu::host::make_plots(dir, dir + "/plots"), doctest::Contains("traceEvents[0]: expected ph, ts"),
                         emu::host::PlotError);
    write(dir + "/ticks.csv", "tick,t_s,accel_samples\n0,0,11\n");
    CHECK_THROWS_WITH(emu::host::make_plots(dir, dir + "/plots"), doctest::Contains("no column 'gyro_samples'"));
}
