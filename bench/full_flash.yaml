# Benchmark (issue #12, --long): record until the flash is full, then the 9600-baud dump of
# 7.7 MB, decode, fuse and score. Target: whole command <= 5 s, peak RSS <= 200 MB.
name: bench_full_flash
include: ../scenarios/full_flash.yaml
