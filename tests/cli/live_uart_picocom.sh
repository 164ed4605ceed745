#!/usr/bin/env bash
# A person at a terminal program, typing at the running logger: `emu run --uart pty:LINK
# --realtime 5` in one tmux window, picocom on LINK in another, keys sent with tmux send-keys,
# the replies read off picocom's screen with capture-pane.
#
# Usage: live_uart_picocom.sh EMU SCENARIO OUT_DIR   (tests/cli/test_live_uart.cpp runs it)
# Needs tmux and picocom (Debian packages; scripts/install-deps.sh installs them). Exit 0 when
# picocom showed the replies and uart.bin holds them; otherwise says what failed, exit 1.
set -euo pipefail
emu=$1 scenario=$2 out=$3
for tool in tmux picocom; do
  command -v "$tool" >/dev/null || { echo "live_uart_picocom: $tool is missing: install it (scripts/install-deps.sh)"; exit 1; }
done
mkdir -p "$out"
link=$out/uart.pty
sock=emu-live-test-$$  # a private tmux server: nothing of the user's is touched
rm -f "$link"
cleanup() { tmux -L "$sock" kill-server 2>/dev/null || true; }
trap cleanup EXIT
fail() { echo "live_uart_picocom: FAIL: $*"; echo "--- picocom's screen ---"; cat "$out/screen.txt" 2>/dev/null || true
         echo "--- emu's output ---"; cat "$out/emu.log" 2>/dev/null || true; exit 1; }

tmux -L "$sock" new-session -d -s live -x 120 -y 30 \
  "'$emu' run '$scenario' -q --out '$out/run' --uart 'pty:$link' --realtime 5 > '$out/emu.log' 2>&1; echo \$? > '$out/emu.rc'"
for _ in $(seq 100); do [[ -e $link ]] && break; sleep 0.05; done
[[ -e $link ]] || fail "emu made no pty link $link"
tmux -L "$sock" new-window -t live "picocom --quiet --baud 9600 '$link'"
sleep 0.5
# The part sleeps between ticks with U1MODE.WAKE set: the first key it gets while asleep wakes
# it and is not received. So each command is typed twice; the second (or both, if the part was
# awake for the first) gets the reply.
tmux -L "$sock" send-keys -t live:1 s s
sleep 1
tmux -L "$sock" send-keys -t live:1 r r
sleep 1
tmux -L "$sock" capture-pane -p -t live:1 > "$out/screen.txt"
grep -q "OK s" "$out/screen.txt" || fail "picocom did not show OK s"
# An OK r after the OK s: ours (the scenario's own r at 0.5 s may show before, from the pty).
awk '/OK s/ { s = 1 } s && /OK r/ { f = 1 } END { exit !f }' "$out/screen.txt" || fail "picocom did not show OK r after OK s"
tmux -L "$sock" send-keys -t live:1 C-a C-x  # picocom's exit
for _ in $(seq 300); do [[ -e $out/emu.rc ]] && break; sleep 0.1; done
[[ -e $out/emu.rc ]] || fail "emu did not finish in 30 s"
[[ $(cat "$out/emu.rc") == 0 ]] || fail "emu exited with $(cat "$out/emu.rc")"
grep -aq "OK s" "$out/run/uart.bin" || fail "uart.bin has no OK s"
[[ $(grep -ao "OK r" "$out/run/uart.bin" | wc -l) -ge 2 ]] || fail "uart.bin has not two OK r (the scenario's and ours)"
echo "live_uart_picocom: ok: picocom showed OK s and OK r"
