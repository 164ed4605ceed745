#!/usr/bin/env bash
# The Slurm test of `emu sweep` (docs/sweeps.md, Slurm): starts a single-node Slurm on this
# machine (munged, slurmctld and slurmd, on loopback ports, as root; Debian 12's Slurm 22.05),
# submits the job array `emu sweep --emit slurm --tasks 4` writes plus its merge job, waits,
# and checks that the merged sweep.csv is byte for byte the one a serial run on this machine
# writes. It stops every daemon it started and removes its files, even when a step fails.
#
#   scripts/slurm-test.sh [build/release/bin/emu]
#
# Needs root (the daemons run as root). Installs slurm-wlm and munge with apt-get if they are
# missing, without letting the packages start their own services (policy-rc.d).
set -euo pipefail
cd "$(dirname "$0")/.."
EMU=$(realpath "${1:-build/release/bin/emu}")
[ "$(id -u)" = 0 ] || { echo "slurm-test: run as root (the Slurm daemons it starts run as root)" >&2; exit 2; }
[ -x "$EMU" ] || { echo "slurm-test: $EMU: not built (cmake --build --preset release --target emu)" >&2; exit 2; }
start_s=$(date +%s)

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null; then
  echo "slurm-test: installing slurm-wlm and munge (apt-get)"
  made_policy=0
  if [ ! -e /usr/sbin/policy-rc.d ]; then
    # Debian's invoke-rc.d asks this before starting a service: 101 = do not start it. The
    # packages' own munge, slurmctld and slurmd services stay stopped; this test starts its own.
    printf '#!/bin/sh\nexit 101\n' > /usr/sbin/policy-rc.d && chmod +x /usr/sbin/policy-rc.d
    made_policy=1
  fi
  apt-get update -qq || true  # a fresh machine may have no package lists yet
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null || {
    [ "$made_policy" = 1 ] && rm -f /usr/sbin/policy-rc.d; echo "slurm-test: apt-get install failed" >&2; exit 2; }
  [ "$made_policy" = 1 ] && rm -f /usr/sbin/policy-rc.d
fi

D=$(mktemp -d /tmp/emu-slurm-test.XXXXXX)
chmod 755 "$D"
pids=()
cleanup() {
  local rc=$?
  # Jobs first (their tasks are children of slurmd), then the daemons, newest first.
  [ -f "$D/slurm.conf" ] && SLURM_CONF="$D/slurm.conf" timeout 5 scancel --quiet --user=root >/dev/null 2>&1 || true
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill "${pids[$i]}" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null || true
  done
  if [ "$rc" != 0 ]; then
    echo "slurm-test: FAILED (exit $rc); the daemons' logs:" >&2
    for f in "$D"/*.log "$D"/out/slurm/*.out; do [ -f "$f" ] && { echo "== $f" >&2; tail -n 30 "$f" >&2; }; done
  fi
  rm -rf "$D"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM HUP

# munge with a key of our own, its socket in $D (--force: root, and a socket folder that is
# not munge's own).
mkdir -p "$D/munge"
chmod 700 "$D/munge"
dd if=/dev/urandom of="$D/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$D/munge/munge.key"
munged --force --key-file="$D/munge/munge.key" --socket="$D/munge/munge.sock" --pid-file="$D/munge/munged.pid" \
  --log-file="$D/munged.log" --seed-file="$D/munge/munge.seed"
for _ in $(seq 50); do [ -s "$D/munge/munged.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$D/munge/munged.pid")")

# Loopback ports off Slurm's defaults (6817/6818), so that a real Slurm on this machine is left alone.
port=$((20000 + RANDOM % 20000))
host=$(hostname -s)
cpus=$(nproc)
mkdir -p "$D/state" "$D/spool"
cat > "$D/slurm.conf" <<CONF
ClusterName=emutest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$D/munge/munge.sock
CredType=cred/munge
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldPidFile=$D/slurmctld.pid
SlurmdPidFile=$D/slurmd.pid
SlurmctldLogFile=$D/slurmctld.log
SlurmdLogFile=$D/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
SlurmdParameters=config_overrides
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=emu Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$D/slurm.conf"
slurmctld -i
for _ in $(seq 50); do [ -s "$D/slurmctld.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$D/slurmctld.pid")")
slurmd
for _ in $(seq 50); do [ -s "$D/slurmd.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$D/slurmd.pid")")
for _ in $(seq 100); do
  state=$(sinfo -h -N -o %t 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.2
done
[ "$state" = idle ] || { echo "slurm-test: the node did not come up (state '$state')" >&2; exit 1; }
echo "slurm-test: Slurm $(sinfo -V | cut -d' ' -f2) up on $host, ports $port/$((port + 1)), after $(($(date +%s) - start_s)) s"

# A 12-point sweep of 1 s walks, with one point the loader refuses (an error row).
mkdir -p "$D/sweeps"
cat > "$D/sweeps/slurm.yaml" <<YAML
scenario: $PWD/scenarios/walk.yaml
set: {duration_s: 1}
axes:
  - {key: device.accel.clock_ppm, values: [0, 100000, 200000, 999999]}
  - {key: seed, values: [1, 2, 3]}
out: ../out
YAML
cd "$D"
"$EMU" sweep sweeps/slurm.yaml --out serial -j 1 --no-plots >/dev/null || [ $? = 1 ]  # 1: the error rows
"$EMU" sweep sweeps/slurm.yaml --emit slurm --tasks 4 --cpus 1 > sweep.sbatch
# The merge job's exit code: 1 for the error rows. A job that never runs would wait forever:
# 240 s is far past the seconds this takes.
EMU_SWEEP_WAIT=1 timeout 240 bash sweep.sbatch || [ $? = 1 ]
squeue -h | grep . && { echo "slurm-test: jobs still queued" >&2; exit 1; }
for k in 1 2 3 4; do
  grep -q "shard $k/4 done" out/slurm/shard-$k.out || { echo "slurm-test: array task $k did not run its shard" >&2; exit 1; }
done
grep -q "sweep.csv: 12 rows" out/slurm/merge.out || { echo "slurm-test: the merge job did not write sweep.csv" >&2; exit 1; }
cmp serial/sweep.csv out/sweep.csv || { echo "slurm-test: merged sweep.csv differs from the serial one" >&2; diff serial/sweep.csv out/sweep.csv >&2; exit 1; }
cmp serial/sweep.json out/sweep.json
echo "slurm-test: ok: 4 array tasks + merge == serial ($(wc -l < out/sweep.csv) lines), $(($(date +%s) - start_s)) s in all"
