# Issue #14 §4, flash writes: 20 s of walk.yaml with the seed's one page program per 6-byte record
# (page_per_sample) or a tick's records in page-sized programs and a commit (buffered); with and
# without the seed's chip erase at every start; with no fault, and with the supply cut 1 ms into
# the 40th page program after 5 s (off 0.3 s, then the logger starts again).
# Run by emu design-space (docs/design-space.md).
scenario: ../../scenarios/walk.yaml
set: {duration_s: 20}
axes:
  - {key: firmware.params.flash_write, values: [page_per_sample, buffered]}
  - {key: firmware.params.erase_at_start, values: [true, false]}
  - key: faults
    values:
      - []
      - [{kind: power_cut, during: page_program, nth: 40, after_us: 1000, from_s: 5}]
figures: [flash_page_programs, flash_hazards, lost_ticks, max_isr_us, mean_current_ma, battery_life_h]
