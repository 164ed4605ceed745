# Benchmarks (not tests, never run by ctest): cmake --build --preset release --target bench
# Figures and what they mean: docs/performance.md.

# Filter throughput on a BROAD trial (filter only, one thread; bench/filter_throughput.cpp).
add_executable(emu_bench_filters filter_throughput.cpp)
target_include_directories(emu_bench_filters PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(emu_bench_filters PRIVATE emu_host)
target_compile_definitions(emu_bench_filters PRIVATE EMU_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_custom_target(bench
  COMMAND ${PROJECT_SOURCE_DIR}/bench/run.sh ${CMAKE_BINARY_DIR}
  DEPENDS emu emu_firmware_all emu_bench_filters
  USES_TERMINAL
  COMMENT "Running benchmarks (simulated seconds per wall second, filter throughput)")
