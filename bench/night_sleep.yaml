# Benchmark (issue #12, --long): a night of sleep, 8 h. Target: whole command <= 10 s, peak
# RSS <= 200 MB.
name: bench_night_sleep
include: ../scenarios/night_sleep.yaml
