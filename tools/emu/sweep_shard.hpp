// Sweeps past one machine (docs/sweeps.md, Several machines): which shard this process is, from
// the option or the environment a scheduler sets, and the Slurm job-array script --emit writes.
#pragma once

#include <cstddef>
#include <ostream>
#include <string>
#include <utility>

namespace emu::cli {

// --shard K/N, or --shard env: EMU_SHARD=K/N, else SLURM_ARRAY_TASK_ID (from
// SLURM_ARRAY_TASK_MIN) of SLURM_ARRAY_TASK_COUNT, else JOB_COMPLETION_INDEX (0-based, a
// Kubernetes indexed Job) of `count` or EMU_SHARD_COUNT. Throws std::invalid_argument saying
// which variable is missing or wrong.
std::pair<std::size_t, std::size_t> shard_from(const std::string& option, std::size_t count);

// A bash script that, run with bash, submits a Slurm array of `tasks` shards (each
// `emu sweep SWEEP --shard env -j CPUS`) and a merge job that runs after all of them (afterany:
// a failed shard's points become error or missing rows, never a gap). Paths are made absolute.
// Returns 0.
int emit_slurm(std::ostream& out, const std::string& sweep, const std::string& out_dir, unsigned tasks, unsigned cpus);

}  // namespace emu::cli
