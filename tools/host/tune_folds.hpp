// The folds `emu tune` cross-validates over (tune.hpp): a BROAD trial, scored as `emu score
// --broad` scores it in its two conditions, and an `emu run` folder, fused again as `emu run`
// fused it (tools/host/pipeline.hpp) with other parameters.
#pragma once

#include <string>

#include "tools/host/filters/mount.hpp"
#include "tools/host/tune.hpp"

namespace emu::host {

// A BROAD trial file (read_broad): conditions "recorded" (at its own rate) and "device"
// (device_like at 100 Hz), the same figures as run_broad; the reference is VQF's
// (broad_reference.hpp), so the file must be one of the eight shipped trials (by its name, less
// .cols.gz or .csv). The fold's name is the trial's number. Throws std::invalid_argument for a
// trial with no reference figure, CsvError for a bad file.
TuneFold broad_fold(const std::string& path);

// A folder written by `emu run` with its PC side: the log is decoded again from the file and
// with the time base and calibration its summary.json names (pc.source, pc.timebase,
// pc.calibration: a relative path is taken from the current folder, as `emu run` took it), its
// segments are put on the truth's clock by the offsets summary.json holds, fused with `mount`
// and scored from score_from_s on, as run_pipeline does. Condition "run"; the reference is the
// gyro alone on the same run, which must give summary.json's orientation.gyro_only figure (else
// the mount, score_from_s or the files differ from the run's, and it throws saying so).
// Throws std::invalid_argument naming DIR and the key for anything missing.
TuneFold run_fold(const std::string& dir, const Mount& mount, double score_from_s);

}  // namespace emu::host
