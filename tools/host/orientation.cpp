#include "tools/host/orientation.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "tools/host/csv.hpp"
#include "tools/host/csv_out.hpp"
#include "tools/host/quat.hpp"

namespace emu::host {

OrientationCsvWriter::OrientationCsvWriter(const std::string& path, bool with_p_trace)
    : f_(std::make_unique<CsvOut>(path)), with_p_trace_(with_p_trace) {
    f_->text(with_p_trace ? "t_s,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg,p_trace\n"
                          : "t_s,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg\n");
}

OrientationCsvWriter::~OrientationCsvWriter() = default;

void OrientationCsvWriter::add(const OrientationSample& s) {
    CsvOut& f = *f_;
    const Eigen::Quaterniond q = s.q_nb.normalized();
    const Eigen::Vector3d e = quat::to_euler(q) * quat::kDegPerRad;
    // "%.6f,%.9f,%.9f,%.9f,%.9f,%.6f,%.6f,%.6f[,%.9f]"; "+ 0.0" turns a -0.0 into 0.0 so
    // equal attitudes print equal text.
    f.fixed(s.t_s, 6);
    for (const double v : {q.w(), q.x(), q.y(), q.z()}) {
        f.put(',');
        f.fixed(v + 0.0, 9);
    }
    for (int i = 0; i < 3; ++i) {
        f.put(',');
        f.fixed(e[i] + 0.0, 6);
    }
    if (with_p_trace_) {
        f.put(',');
        f.fixed(s.p_trace, 9);
    }
    f.put('\n');
}

void OrientationCsvWriter::close() { f_->close(); }

void write_orientation_csv(const std::string& path, const std::vector<OrientationSample>& samples, bool with_p_trace) {
    OrientationCsvWriter w(path, with_p_trace);
    for (const auto& s : samples) w.add(s);
    w.close();
}

std::vector<OrientationSample> read_orientation_csv(const std::string& path) {
    const CsvTable t = read_csv(path);
    const std::size_t it = t.column("t_s"), iw = t.column("qw"), ix = t.column("qx"), iy = t.column("qy"),
                      iz = t.column("qz");
    const bool has_p = t.has("p_trace");
    const std::size_t ip = has_p ? t.column("p_trace") : 0;
    std::vector<OrientationSample> out;
    out.reserve(t.rows.size());
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
        const auto& r = t.rows[k];
        OrientationSample s;
        s.t_s = r[it];
        s.q_nb = Eigen::Quaterniond(r[iw], r[ix], r[iy], r[iz]);
        const double n = s.q_nb.norm();
        if (!std::isfinite(s.t_s) || !(std::abs(n - 1.0) < 1e-3))
            throw CsvError(fmt::format("{}: data row {} (t_s={}): expected a finite time and a unit quaternion, "
                                       "got |q| = {}",
                                       path, k + 1, s.t_s, n));
        if (!out.empty() && !(s.t_s > out.back().t_s))
            throw CsvError(fmt::format("{}: data row {}: t_s={} does not increase (previous {})", path, k + 1, s.t_s,
                                       out.back().t_s));
        s.q_nb.normalize();
        if (has_p) s.p_trace = r[ip];
        out.push_back(s);
    }
    return out;
}

}  // namespace emu::host
