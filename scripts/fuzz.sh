#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz, the `fuzz` preset: clang, ASan, UBSan) and runs each
# for SECONDS (default 20): first on every committed regression input (tests/fuzz/regressions/
# TARGET/, each must pass), then fuzzing from the seed corpus (tests/fuzz/corpus/TARGET/).
# Exit 1 if any target crashes, leaks, hangs (-timeout) or runs out of memory; the input that
# did it is in build/fuzz/artifacts/TARGET/ (docs/testing.md, "Fuzzing", says what to do then).
# tests/fuzz/TARGET.dict, when there is one, is its libFuzzer dictionary.
#   scripts/fuzz.sh            # the CI smoke: 20 s per target
#   scripts/fuzz.sh 600        # a longer search, 10 min per target
#   scripts/fuzz.sh 60 csv     # one target
# New inputs found are kept in build/fuzz/corpus/TARGET/ (not committed) and reused next run.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-20}
shift || true
targets=("$@")
if ((${#targets[@]} == 0)); then targets=(log_decode csv replay calibration scenario); fi

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz

failed=()
for t in "${targets[@]}"; do
  bin=build/fuzz/bin/fuzz_$t
  work=build/fuzz/corpus/$t
  artifacts=build/fuzz/artifacts/$t
  mkdir -p "$work" "$artifacts"
  # -timeout: one input taking 10 s is a hang; -rss_limit_mb: CI's machine has a few GB.
  opts=(-timeout=10 -rss_limit_mb=2048 -artifact_prefix="$artifacts/" -print_final_stats=1)
  dict=tests/fuzz/$t.dict
  fuzz_opts=()
  if [[ -f $dict ]]; then fuzz_opts+=(-dict="$dict"); fi
  regressions=(tests/fuzz/regressions/$t/*)
  if [[ -e ${regressions[0]} ]]; then
    echo "fuzz: $t: ${#regressions[@]} regression input(s)"
    if ! "$bin" "${opts[@]}" "${regressions[@]}" >"$artifacts/regressions.log" 2>&1; then
      tail -n 40 "$artifacts/regressions.log"
      failed+=("$t (regression)")
      continue
    fi
  fi
  echo "fuzz: $t: ${seconds} s from tests/fuzz/corpus/$t/"
  if ! "$bin" "${opts[@]}" "${fuzz_opts[@]}" -max_total_time="$seconds" "$work" "tests/fuzz/corpus/$t" >"$artifacts/fuzz.log" 2>&1; then
    tail -n 60 "$artifacts/fuzz.log"
    echo "fuzz: $t FAILED; the input is in $artifacts/ (log: $artifacts/fuzz.log)" >&2
    failed+=("$t")
    continue
  fi
  grep -E '^stat::number_of_executed_units|^Done' "$artifacts/fuzz.log" | tail -n 1
done
if ((${#failed[@]})); then
  echo "fuzz: failed: ${failed[*]}" >&2
  exit 1
fi
echo "fuzz: ${#targets[@]} target(s), ${seconds} s each: no crash"
