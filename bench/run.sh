#!/usr/bin/env bash
# Runs the benchmarks and prints simulated seconds per wall second against the targets
# (docs/performance.md), then `emu fuse` throughput and the filters' own throughput.
# Usage: bench/run.sh [build dir, default build/release]
# or: cmake --build --preset release --target bench
# Each benchmark runs BENCH_RUNS times (default 5); the best run counts.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build/release}
emu=$build/bin/emu
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail=0
runs=${BENCH_RUNS:-5}
printf '%-12s %12s %10s %14s %10s  %s\n' benchmark simulated_s wall_s sim_s/wall_s target result
for spec in "sleep_1h 20000" "busy_uart 2000" "walk_imu 0"; do
  read -r name target <<< "$spec"
  # Best of $runs: this machine is a shared VM whose speed varies between runs by up to 2x;
  # the fastest run is the one least disturbed by others.
  wall= speed=0
  for ((i = 0; i < runs; ++i)); do
    "$emu" run "$here/$name.yaml" --out "$out/$name" -q > /dev/null
    # timing.json: {"wall_time_s": W, "speed_x": X, ...}; summary.json: "sim_time_s": S
    w=$(grep -o '"wall_time_s": *[0-9.e+-]*' "$out/$name/timing.json" | grep -o '[0-9.e+-]*$')
    x=$(grep -o '"speed_x": *[0-9.e+-]*' "$out/$name/timing.json" | grep -o '[0-9.e+-]*$')
    if awk -v a="$x" -v b="$speed" 'BEGIN { exit !(a > b) }'; then wall=$w speed=$x; fi
  done
  sim=$(grep -o '"sim_time_s": *[0-9.e+-]*' "$out/$name/summary.json" | grep -o '[0-9.e+-]*$')
  result=ok
  if ! awk -v s="$speed" -v t="$target" 'BEGIN { exit !(s >= t) }'; then result=BELOW; fail=1; fi
  shown=">=$target"
  if [[ $target == 0 ]]; then shown="(tracked)"; fi
  printf '%-12s %12.1f %10.3f %14.0f %10s  %s\n' "$name" "$sim" "$wall" "$speed" "$shown" "$result"
done

# The PC side: `emu fuse` throughput per filter, samples per second on one core (filter only,
# not the CSV text), on 10 minutes of walk_imu's decoded data repeated ten times (360 000
# rows at 100 Hz). Target: 200 000 samples/s, 2000x real time for 100 Hz data, so the EKF is
# never the slow part of a run (the emulator runs the logger at a few hundred x).
imu=$out/long_imu.csv
awk -F, 'NR == 1 { print; next } { rows[++n] = $0 } END {
  for (r = 0; r < 60; ++r) for (i = 1; i <= n; ++i) { split(rows[i], c, ","); c[1] += r * 60.0;
    printf "%.6f", c[1]; for (k = 2; k <= 7; ++k) printf ",%s", c[k]; printf "\n" } }' \
  "$out/walk_imu/imu.csv" > "$imu"
printf '\n%-14s %12s %14s %10s  %s\n' filter samples samples/s target result
for filter in $("$emu" fuse --list | awk '/^[a-z]/ { print $1 }'); do
  best=0 n=0
  for ((i = 0; i < runs; ++i)); do
    line=$("$emu" fuse "$imu" --filter "$filter" --out "$out/o.csv" --timing 2>&1 >/dev/null | grep 'samples/s')
    s=$(grep -o '[0-9]* samples/s' <<< "$line" | grep -o '^[0-9]*')
    n=$(grep -o 'for [0-9]* samples' <<< "$line" | grep -o '[0-9]*')
    if (( s > best )); then best=$s; fi
  done
  result=ok
  if (( best < 200000 )); then result=BELOW; fail=1; fi
  printf '%-14s %12d %14d %10s  %s\n' "$filter" "$n" "$best" ">=200000" "$result"
done

# The filters alone (issue #11: >= 2 M samples/s for the default filter, one core): every
# filter over BROAD trial 10 as recorded and as the device records it, each repeated for at
# least 1 s (bench/filter_throughput.cpp). Exit 1 if the default filter is below the target.
echo
"$build/bin/emu_bench_filters" "$here/../data/broad/10_undisturbed_slow_translation_A.cols.gz" || fail=1
exit $fail
