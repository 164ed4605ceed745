# tools/host: the PC side (decode, calibrate, fuse, score, plot). No SystemC: it must also work
# on a capture from real hardware. tools/emu: the `emu` command line.
file(GLOB_RECURSE EMU_HOST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/host/*.cpp)
add_library(emu_host STATIC ${EMU_HOST_SOURCES})
target_include_directories(emu_host PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(emu_host PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json PRIVATE ZLIB::ZLIB)
emu_precompile_headers(emu_host Eigen/Dense nlohmann/json.hpp fmt/format.h)

file(GLOB EMU_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/emu/*.cpp)
add_executable(emu ${EMU_CLI_SOURCES})
target_include_directories(emu PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(emu PRIVATE emu_sim emu_host yaml-cpp CLI11::CLI11 nlohmann_json::nlohmann_json)
emu_precompile_headers(emu CLI/CLI.hpp Eigen/Geometry nlohmann/json.hpp fmt/format.h)
# The shipped BROAD trials (data/broad), found from the binary's place or, failing that, here.
target_compile_definitions(emu PRIVATE EMU_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(emu emu_firmware)

# docs/results.md and scenarios/calibration/seed_board.json, measured anew (about a minute):
# cmake --build --preset release --target results
add_custom_target(results
  COMMAND emu results --root ${PROJECT_SOURCE_DIR}
  DEPENDS emu emu_firmware_all
  USES_TERMINAL
  COMMENT "Regenerating docs/results.md (emu results)")

# docs/design-space.md and its plots, measured anew (about 10 s):
# cmake --build --preset release --target design-space
add_custom_target(design-space
  COMMAND emu design-space --root ${PROJECT_SOURCE_DIR} -j 2
  DEPENDS emu emu_firmware_all
  USES_TERMINAL
  COMMENT "Regenerating docs/design-space.md (emu design-space)")
