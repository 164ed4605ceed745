#!/usr/bin/env bash
# Installs every Debian package emu needs to build, test and run. Idempotent: a second run
# installs nothing and takes about a second. Runs apt-get update only when something is missing.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config   # toolchain (CMake >= 3.25 is Debian 12's)
  libsystemc-dev                                 # simulation kernel (SystemC 2.3.4; C++17 only)
  libeigen3-dev libfmt-dev libyaml-cpp-dev        # maths, formatting, scenario files
  libcli11-dev nlohmann-json3-dev doctest-dev    # command line, JSON outputs, unit tests
  gnuplot-nox                                    # emu plot: PNG figures of a run
  zlib1g-dev                                     # the BROAD trials in data/broad (.cols.gz)
  clang libclang-rt-14-dev                       # scripts/fuzz.sh: libFuzzer, ASan, UBSan runtimes
  python3-serial picocom tmux                    # the live-UART tests (emu run --uart): pyserial, a terminal
  sigrok-cli gtkwave                             # trace tests: sigrok reads trace_logic.vcd, vcd2fst/fst2vcd trace.vcd
)                                                # (libclang-rt is only a Recommends of clang)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  exit 0
fi
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
echo "install-deps: installing ${missing[*]}" >&2
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
