#!/usr/bin/env python3
"""A PC program talking to the running logger over `emu run --uart pty:LINK` with pyserial.

Usage: live_uart_pyserial.py EMU SCENARIO OUT_DIR

Starts emu on SCENARIO (tests/cli/live_uart.yaml: 30 s of walking, paced at 5x real time), opens the pty as a serial
port at 9600 baud, and holds the dialogue docs/formats.md describes: the logger's banner and
the scenario's own `r` reply go out before (uart.bin has them); then `s` (stop), `e` (erase) and `r`
(record again), each preceded by a NUL that wakes the sleeping part (U1MODE.WAKE: that first
character is not received). Checks each reply, then the run's outputs: the bytes the PC model
received, the live endpoint's counts, and the flash the PC side decoded (only the ticks
recorded after the erase). Exit 0 when all hold; otherwise prints what failed and exits 1.
"""
import json
import os
import subprocess
import sys
import time

try:
    import serial  # Debian: python3-serial
except ImportError:
    print("live_uart_pyserial: pyserial is missing: install python3-serial (scripts/install-deps.sh)")
    sys.exit(1)

REALTIME = 5.0
DURATION_S = 30  # tests/cli/live_uart.yaml


def fail(msg, log=None):
    print("live_uart_pyserial: FAIL: " + msg)
    if log:
        print("--- emu's output ---\n" + log)
    sys.exit(1)


def read_until(port, want, timeout_s):
    """Bytes from the port until `want` has arrived (returns all of them) or the time is up."""
    got = b""
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        got += port.read(64)
        if want in got:
            return got
    return got


def main():
    emu, scenario, out = sys.argv[1], sys.argv[2], sys.argv[3]
    os.makedirs(out, exist_ok=True)
    link = os.path.join(out, "uart.pty")
    if os.path.lexists(link):
        os.remove(link)
    log_path = os.path.join(out, "emu.log")
    log = open(log_path, "w")
    proc = subprocess.Popen([emu, "run", scenario, "-q",
                             "--out", os.path.join(out, "run"), "--uart", "pty:" + link,
                             "--realtime", str(REALTIME)], stdout=log, stderr=subprocess.STDOUT)
    try:
        for _ in range(200):
            if os.path.exists(link) or proc.poll() is not None:
                break
            time.sleep(0.05)
        if not os.path.exists(link):
            fail("emu made no pty link " + link, open(log_path).read())
        # Opening flushes what is waiting (pyserial empties the input buffer, as for any port):
        # the banner and the scenario's own r reply show in uart.bin below.
        port = serial.Serial(link, 9600, timeout=0.1)
        time.sleep(1.0 / REALTIME)  # past the scenario's r at 0.5 s and its reply
        t_sent = {}
        for cmd, reply in ((b"s", b"OK s\r\n"), (b"e", b"OK e\r\n"), (b"r", b"OK r\r\n")):
            t_sent[cmd] = time.monotonic()
            port.write(b"\0" + cmd)
            got = read_until(port, reply, 5)
            if reply not in got:
                fail(f"sent {cmd!r}: expected {reply!r}, got {got!r}")
        port.close()
        if proc.wait(timeout=60) != 0:
            fail(f"emu exited with {proc.returncode}", open(log_path).read())
    finally:
        if proc.poll() is None:
            proc.kill()
    with open(os.path.join(out, "run", "uart.bin"), "rb") as f:
        uart = f.read()
    if uart != b"logger\r\nOK r\r\nOK s\r\nOK e\r\nOK r\r\n":
        fail(f"uart.bin holds {uart!r}")
    s = json.load(open(os.path.join(out, "run", "summary.json")))
    live = s["uart"]["live"]
    if live["endpoint"] != "pty" or live["bytes_from_pc"] != 6 or live["bytes_to_pc"] != len(uart):
        fail(f"uart.live is {live}")
    if live["bytes_to_pc_dropped"] != 0:
        fail(f"{live['bytes_to_pc_dropped']} bytes to the PC were dropped")
    # The flash holds only what was recorded after the erase: the ticks from the last r to the
    # end. The r went out about (its wall time since start) x REALTIME simulated seconds in.
    ticks = s["pc"]["ticks"]
    if not 0 < ticks < DURATION_S * 10 - 10:
        fail(f"the decoded flash has {ticks} ticks: expected fewer than {DURATION_S * 10 - 10} (erased after "
             "the start) and more than 0 (recording again after r)")
    print(f"live_uart_pyserial: ok: replies s, e, r; {ticks} ticks recorded after the erase")


if __name__ == "__main__":
    main()
