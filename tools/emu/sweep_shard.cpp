#include "sweep_shard.hpp"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "sweep_spec.hpp"
#include "tools/host/spawn.hpp"

namespace emu::cli {

namespace fs = std::filesystem;

namespace {

std::string env(const char* name) {
    const char* v = std::getenv(name);
    return v ? v : "";
}

std::size_t whole(const std::string& text, const char* name) {
    if (text.empty() || text.size() > 9 || text.find_first_not_of("0123456789") != std::string::npos)
        throw std::invalid_argument(fmt::format("--shard env: {}='{}' is not a whole number", name, text));
    return std::stoul(text);
}

// For bash: single quotes, a quote inside as '\''.
std::string sh_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

}  // namespace

std::pair<std::size_t, std::size_t> shard_from(const std::string& option, std::size_t count) {
    if (option != "env") {
        if (count) throw std::invalid_argument("--shard-count: only with --shard env (--shard K/N names the count)");
        return parse_shard(option);
    }
    if (const std::string s = env("EMU_SHARD"); !s.empty()) return parse_shard(s);
    if (const std::string id = env("SLURM_ARRAY_TASK_ID"); !id.empty()) {
        const std::string n = env("SLURM_ARRAY_TASK_COUNT"), min = env("SLURM_ARRAY_TASK_MIN");
        if (n.empty()) throw std::invalid_argument("--shard env: SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not");
        const std::size_t k = whole(id, "SLURM_ARRAY_TASK_ID") - (min.empty() ? 1 : whole(min, "SLURM_ARRAY_TASK_MIN")) + 1;
        // An array with a step (--array=0-9:2) would leave shards no task runs.
        return parse_shard(fmt::format("{}/{}", k, whole(n, "SLURM_ARRAY_TASK_COUNT")));
    }
    if (const std::string idx = env("JOB_COMPLETION_INDEX"); !idx.empty()) {
        std::size_t n = count;
        if (!n) {
            const std::string c = env("EMU_SHARD_COUNT");
            if (c.empty())
                throw std::invalid_argument("--shard env: JOB_COMPLETION_INDEX (Kubernetes) gives the index only: give the "
                                            "count with --shard-count N or EMU_SHARD_COUNT (the Job's completions)");
            n = whole(c, "EMU_SHARD_COUNT");
        }
        return parse_shard(fmt::format("{}/{}", whole(idx, "JOB_COMPLETION_INDEX") + 1, n));
    }
    throw std::invalid_argument("--shard env: none of EMU_SHARD, SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX is set "
                                "(give --shard K/N)");
}

int emit_slurm(std::ostream& o, const std::string& sweep, const std::string& out_dir, unsigned tasks, unsigned cpus) {
    const std::string emu = host::self_exe();
    // The sweep and its folder as given, from the same folder (--chdir): the shards' error rows
    // then name paths as a run here would, and the merged sweep.csv is this machine's.
    const std::string& file = sweep;
    const std::string out_abs = fs::absolute(out_dir).lexically_normal().string();
    const std::string& out = out_dir;
    const std::string cwd = fs::current_path().string();
    o << fmt::format(
        R"SH(#!/bin/bash
# A Slurm job array for `emu sweep {sweep}` (written by emu sweep --emit slurm; docs/sweeps.md).
#   bash THIS_FILE       submits the array ({tasks} shards) and a merge job that runs after all of them
#   sbatch THIS_FILE     submits the array only; then: {emu} sweep merge {file} --out {out}
# Every task needs the same emu build, and {cwd} and {out} on a file system all nodes share.
# EMU_SWEEP_WAIT=1 bash THIS_FILE waits for the merge job to end (sbatch --wait) and exits with its code.
#SBATCH --job-name=emu-sweep
#SBATCH --array=1-{tasks}
#SBATCH --cpus-per-task={cpus}
#SBATCH --output={out_abs}/slurm/shard-%a.out
#SBATCH --chdir={cwd}
set -euo pipefail
EMU={emu_q}
SWEEP={file_q}
OUT={out_q}
if [ -n "${{SLURM_ARRAY_TASK_ID:-}}" ]; then
  # One shard: the points whose index % {tasks} == SLURM_ARRAY_TASK_ID - 1.
  exec "$EMU" sweep "$SWEEP" --out "$OUT" --shard env -j "${{SLURM_CPUS_PER_TASK:-{cpus}}}"
fi
mkdir -p {out_abs_q}/slurm
array=$(sbatch --parsable "$0")
array=${{array%%;*}}
echo "emu sweep: submitted array job $array ({tasks} tasks)"
wait_flag=()
if [ "${{EMU_SWEEP_WAIT:-0}}" = 1 ]; then wait_flag=(--wait); fi
rc=0
merge=$(sbatch "${{wait_flag[@]}}" --parsable --job-name=emu-sweep-merge --dependency=afterany:"$array" \
  --output={out_abs_q}/slurm/merge.out --chdir={cwd_q} \
  --wrap="$(printf '%q ' "$EMU" sweep merge "$SWEEP" --out "$OUT")") || rc=$?
echo "emu sweep: merge job ${{merge%%;*}} runs after it: $OUT/sweep.csv, logs in {out_abs}/slurm/"
exit "$rc"
)SH",
        fmt::arg("sweep", sweep), fmt::arg("tasks", tasks), fmt::arg("cpus", cpus), fmt::arg("emu", emu), fmt::arg("file", file),
        fmt::arg("out", out), fmt::arg("out_abs", out_abs), fmt::arg("cwd", cwd), fmt::arg("emu_q", sh_quote(emu)), fmt::arg("file_q", sh_quote(file)),
        fmt::arg("out_q", sh_quote(out)), fmt::arg("out_abs_q", sh_quote(out_abs)), fmt::arg("cwd_q", sh_quote(cwd)));
    return 0;
}

}  // namespace emu::cli
