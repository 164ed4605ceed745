# Benchmark: the self-test firmware busy-polling U1STA.UTXBF to send 100 kB at 9600 baud
# (100 000 x 10 bits / 9615 baud = 104.0 s), then sleeping. Target: >= 20 000x real time (issue #12).
name: bench_busy_uart
duration_s: 105
seed: 1
board: selftest
firmware: selftest_busy_uart
