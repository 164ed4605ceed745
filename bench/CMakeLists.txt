# Benchmarks (not tests, never run by ctest): cmake --build --preset release --target bench
# (bench_long adds full_flash and night_sleep). Figures and what they mean: docs/performance.md.

# Filter throughput on a BROAD trial (filter only, one thread; bench/filter_throughput.cpp).
add_executable(emu_bench_filters filter_throughput.cpp)
target_include_directories(emu_bench_filters PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(emu_bench_filters PRIVATE emu_host)
target_compile_definitions(emu_bench_filters PRIVATE EMU_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The reference workload every speed target is a ratio to (bench/reference.cpp), and the
# wall time / CPU time / peak RSS of one command (bench/measure.cpp).
add_executable(emu_bench_reference reference.cpp)
add_executable(emu_bench_measure measure.cpp)

set(EMU_BENCH_DEPENDS emu emu_firmware_all emu_bench_filters emu_bench_reference emu_bench_measure)
add_custom_target(bench
  COMMAND ${PROJECT_SOURCE_DIR}/bench/run.sh ${CMAKE_BINARY_DIR}
  DEPENDS ${EMU_BENCH_DEPENDS}
  USES_TERMINAL
  COMMENT "Running benchmarks (emulation speed, whole-command time, memory; filter throughput)")
add_custom_target(bench_long
  COMMAND ${PROJECT_SOURCE_DIR}/bench/run.sh --long ${CMAKE_BINARY_DIR}
  DEPENDS ${EMU_BENCH_DEPENDS}
  USES_TERMINAL
  COMMENT "Running benchmarks, with full_flash and night_sleep (minutes)")
