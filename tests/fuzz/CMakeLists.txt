# libFuzzer targets (issue #13 §4; docs/testing.md, "Fuzzing"): configured only with
# -DEMU_FUZZ=ON by the `fuzz` preset (clang++, -fsanitize=fuzzer-no-link,address,undefined on
# every object so the libraries are coverage-instrumented). They link only the PC side
# (emu_host), the motion models and the scenario loader: no SystemC library is linked.
# scripts/fuzz.sh builds and runs them on tests/fuzz/corpus/<target>/.
add_library(emu_fuzz_input STATIC fuzz_input.cpp)

function(emu_add_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE emu_fuzz_input ${ARGN})
  list(APPEND EMU_FUZZERS fuzz_${name})
  set(EMU_FUZZERS ${EMU_FUZZERS} PARENT_SCOPE)
endfunction()

emu_add_fuzzer(log_decode emu_host)
emu_add_fuzzer(csv emu_host)
emu_add_fuzzer(calibration emu_host)
emu_add_fuzzer(replay emu_models_motion)

# The scenario loader's own files (tools/emu/scenario*.cpp, yaml_tree.cpp), without main.cpp
# and the commands, which need the simulator.
add_executable(fuzz_scenario fuzz_scenario.cpp
  ${PROJECT_SOURCE_DIR}/tools/emu/scenario.cpp
  ${PROJECT_SOURCE_DIR}/tools/emu/scenario_device.cpp
  ${PROJECT_SOURCE_DIR}/tools/emu/scenario_keys.cpp
  ${PROJECT_SOURCE_DIR}/tools/emu/scenario_motion.cpp
  ${PROJECT_SOURCE_DIR}/tools/emu/scenario_faults.cpp
  ${PROJECT_SOURCE_DIR}/tools/emu/scenario_firmware.cpp
  ${PROJECT_SOURCE_DIR}/emu/mcu/firmware_module.cpp
  ${PROJECT_SOURCE_DIR}/emu/mcu/fw_params.cpp
  ${PROJECT_SOURCE_DIR}/tools/emu/fault_kinds.cpp
  ${PROJECT_SOURCE_DIR}/tools/emu/did_you_mean.cpp
  ${PROJECT_SOURCE_DIR}/tools/emu/yaml_tree.cpp
  ${PROJECT_SOURCE_DIR}/emu/sim/checks.cpp)
# The simulator's headers (RunSpec is in emu/sim/run.hpp) but not its libraries: the loader calls
# only the check list (emu/sim/checks.cpp, compiled here). The SystemC headers run.hpp includes
# would define a static version check that needs libsystemc.so (g++-built); the loader runs no
# SystemC code, so the check is switched off and no SystemC library is linked.
target_include_directories(fuzz_scenario PRIVATE ${PROJECT_SOURCE_DIR} $<TARGET_PROPERTY:emu_sim,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(fuzz_scenario PRIVATE EMU_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SC_DISABLE_API_VERSION_CHECK)
target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer)
target_include_directories(fuzz_scenario PRIVATE ${PROJECT_SOURCE_DIR}/emu/mcu ${PROJECT_SOURCE_DIR}/firmware/mcu)
target_link_libraries(fuzz_scenario PRIVATE emu_fuzz_input emu_host emu_models_motion yaml-cpp ${CMAKE_DL_LIBS})
list(APPEND EMU_FUZZERS fuzz_scenario)

add_custom_target(fuzzers DEPENDS ${EMU_FUZZERS})
