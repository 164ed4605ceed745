#!/usr/bin/env bash
# Runs the benchmarks against the targets of issue #12 (docs/performance.md): emulation speed
# from timing.json, whole-command wall time and peak RSS of `emu run`, each the best of
# BENCH_RUNS runs (default 5); then `emu fuse` throughput and the filters' own throughput.
#
# Usage: bench/run.sh [--long] [--emu-only] [build dir, default build/release]
#   --long      also full_flash and night_sleep (minutes each today)
#   --emu-only  skip the filter throughput sections
# or: cmake --build --preset release --target bench   (bench_long: with --long)
#
# A speed target on this shared machine is a ratio: around each run the reference workload
# (bench/reference.cpp, ~0.09 s) is timed, one pass before and one after, and the run's figures
# are scaled by their mean / BENCH_REF_CAL_S, the reference's time on the machine the targets
# are calibrated on (docs/performance.md). A loaded machine slows both alike and fails nothing.
# Peak RSS is not scaled. Exit 1 if a target is missed, 2 on bad usage or a run that failed.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
long=0 emu_only=0
while [[ $# -gt 0 && $1 == --* ]]; do
  case $1 in
    --long) long=1 ;;
    --emu-only) emu_only=1 ;;
    *) echo "bench/run.sh: unknown option '$1' (options: --long, --emu-only)" >&2; exit 2 ;;
  esac
  shift
done
build=${1:-$here/../build/release}
emu=$build/bin/emu
reference=$build/bin/emu_bench_reference
measure=$build/bin/emu_bench_measure
for b in "$emu" "$reference" "$measure"; do
  [[ -x $b ]] || { echo "bench/run.sh: $b not built (cmake --build --preset release --target bench)" >&2; exit 2; }
done
runs=${BENCH_RUNS:-5}
# The reference's time on the 2-core Debian 12 VM with the machine to itself (its CPU time per
# pass, 0.086 s, measured 2026-12-23: docs/performance.md).
ref_cal_s=${BENCH_REF_CAL_S:-0.086}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail=0

json_number() {  # json_number FILE KEY: the first "KEY": number in FILE
  grep -o "\"$2\": *[0-9.e+-]*" "$1" | head -1 | grep -o '[0-9.e+-]*$'
}
ge() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a >= b) }'; }
median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2) }'; }

echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg) ($(nproc) cores); reference calibrated at ${ref_cal_s} s"
printf '%-11s %9s %4s %6s %9s %9s %9s %7s %7s %7s %8s  %s\n' benchmark simulated runs scale emu_s speed_x whole_s pc_s \
  cpu_s cpu_x rss_MB "median of the runs scaled to calibration: target -> result"

# bench NAME SPEED_X WHOLE_S RSS_MB [emu run options]: 0 = not a target (tracked).
# Each run is paired with the reference: one pass just before it and one just after, whose mean
# gives that run's scale (the load on this machine changes within seconds). The judged figure is
# the median of the runs' scaled figures: the best of them picks the luckiest pairing (a quiet
# run between two disturbed reference passes), which on this VM overstated speeds by up to 2x.
# speed_x and whole_s are the best raw figures, as before issue #12.
bench() {
  local name=$1 speed_target=$2 whole_target=$3 rss_target=$4
  shift 4
  local whole user sys rss rc r1 r2 scale x w
  local best_speed=0 best_emu=0 best_whole=1e300 best_cpu=1e300 max_rss=0 pc_s=0 sim n=0
  local scaled_speeds=() scaled_wholes=() scales=()
  for ((i = 0; i < runs; ++i)); do
    rm -rf "${out:?}/$name"
    r1=$("$reference" 1 | cut -d' ' -f1)
    "$measure" "$out/m.txt" "$emu" run "$here/$name.yaml" --out "$out/$name" -q "$@" > /dev/null
    r2=$("$reference" 1 | cut -d' ' -f1)
    read -r whole user sys rss rc < "$out/m.txt"
    if ((rc >= 2)); then echo "bench/run.sh: emu run $name.yaml exited $rc" >&2; exit 2; fi
    n=$((n + 1))
    scale=$(awk -v a="$r1" -v b="$r2" -v c="$ref_cal_s" 'BEGIN { printf "%.4f", (a + b) / 2 / c }')
    x=$(json_number "$out/$name/timing.json" speed_x)
    w=$(json_number "$out/$name/timing.json" wall_time_s)
    scales+=("$scale")
    scaled_speeds+=("$(awk -v a="$x" -v s="$scale" 'BEGIN { printf "%.0f", a * s }')")
    scaled_wholes+=("$(awk -v a="$whole" -v s="$scale" 'BEGIN { printf "%.3f", a / s }')")
    if awk -v a="$x" -v b="$best_speed" 'BEGIN { exit !(a > b) }'; then best_speed=$x best_emu=$w; fi
    if awk -v a="$whole" -v b="$best_whole" 'BEGIN { exit !(a < b) }'; then
      best_whole=$whole pc_s=$(json_number "$out/$name/timing.json" pc_wall_time_s)
    fi
    if awk -v a="$rss" -v b="$max_rss" 'BEGIN { exit !(a > b) }'; then max_rss=$rss; fi
    best_cpu=$(awk -v u="$user" -v s="$sys" -v b="$best_cpu" 'BEGIN { c = u + s; print (c < b ? c : b) }')
    # A run of over 10 s that is 3x over its whole-command target (scaled) cannot become a pass
    # by repeating it: stop there rather than spend minutes on four more.
    if [[ $whole_target != 0 ]] && awk -v w="$whole" -v s="$scale" -v t="$whole_target" 'BEGIN { exit !(w > 10 && w / s > 3 * t) }'; then
      break
    fi
  done
  sim=$(json_number "$out/$name/summary.json" sim_time_s)
  local med_scale med_speed med_whole cpu_x
  med_scale=$(median "${scales[@]}")
  med_speed=$(median "${scaled_speeds[@]}")
  med_whole=$(median "${scaled_wholes[@]}")
  cpu_x=$(awk -v s="$sim" -v c="$best_cpu" 'BEGIN { printf "%.0f", s / c }')
  local verdict="" result=ok
  if [[ $speed_target != 0 ]]; then
    if ge "$med_speed" "$speed_target"; then verdict+="speed ${med_speed}x >= ${speed_target}x ok; "
    else verdict+="speed ${med_speed}x < ${speed_target}x BELOW; "; result=BELOW; fi
  fi
  if [[ $whole_target != 0 ]]; then
    if ge "$whole_target" "$med_whole"; then verdict+="whole ${med_whole} s <= ${whole_target} s ok; "
    else verdict+="whole ${med_whole} s > ${whole_target} s OVER; "; result=BELOW; fi
  fi
  if [[ $rss_target != 0 ]]; then
    if ge "$rss_target" "$max_rss"; then verdict+="RSS ${max_rss} MB <= ${rss_target} MB ok"
    else verdict+="RSS ${max_rss} MB > ${rss_target} MB OVER"; result=BELOW; fi
  fi
  verdict=${verdict%; }
  [[ -n $verdict ]] || verdict="(tracked)"
  [[ $result == ok ]] || fail=1
  # emu_s, speed_x: the fastest run's emulation (timing.json); whole_s, pc_s: the fastest whole
  # command; cpu_s: the least user + sys CPU of a whole command and cpu_x simulated s per CPU s
  # (hardly moved by the load); scale: the median of the runs' reference scales.
  printf '%-11s %8.0fs %4d %6.2f %9.3f %9.0f %9.3f %7.3f %7.3f %7.0f %8.1f  %s\n' "$name" "$sim" "$n" "$med_scale" \
    "$best_emu" "$best_speed" "$best_whole" "$pc_s" "$best_cpu" "$cpu_x" "$max_rss" "$verdict"
}

bench sleep_1h 20000 0 0
bench busy_uart 20000 0 0
bench walk_imu 3000 0.1 0
# The fixed cost of a run (issue #12): walk cut to 1 s, so that what is left is start-up,
# firmware load, elaboration, writing the files and the PC side's set-up.
bench walk_imu 0 0 0 --set duration_s=1 --set 'expect.inclination_beats=[]' > "$out/startup.txt"
sed 's/^walk_imu   /walk_1s    /' "$out/startup.txt"
if ((long)); then
  bench full_flash 0 5 200
  bench night_sleep 0 10 200
fi
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
((emu_only)) && exit $fail

# The PC side: `emu fuse` throughput per filter, samples per second on one core (filter only,
# not the CSV text), on 10 minutes of walk_imu's decoded data repeated ten times (360 000
# rows at 100 Hz). Target: 200 000 samples/s, 2000x real time for 100 Hz data, so the EKF is
# never the slow part of a run.
"$emu" run "$here/walk_imu.yaml" --out "$out/walk_imu" -q > /dev/null || true
imu=$out/long_imu.csv
awk -F, 'NR == 1 { print; next } { rows[++n] = $0 } END {
  for (r = 0; r < 60; ++r) for (i = 1; i <= n; ++i) { split(rows[i], c, ","); c[1] += r * 60.0;
    printf "%.6f", c[1]; for (k = 2; k in c; ++k) printf ",%s", c[k]; printf "\n" } }' \
  "$out/walk_imu/imu.csv" > "$imu"
printf '\n%-14s %12s %14s %10s  %s\n' filter samples samples/s target result
for filter in $("$emu" fuse --list | awk '/^[a-z]/ { print $1 }'); do
  best=0 n=0
  for ((i = 0; i < runs; ++i)); do
    # Every column of imu.csv (the clip flags too): emu fuse refuses a row shorter than its header.
    line=$("$emu" fuse "$imu" --filter "$filter" --out "$out/o.csv" --timing 2>&1 >/dev/null | grep 'samples/s') ||
      { echo "bench/run.sh: emu fuse --filter $filter failed on $imu" >&2; exit 1; }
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
