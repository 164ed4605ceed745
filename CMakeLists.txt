# emu: deterministic co-simulation of the PIC24FJ64GB004 IMU logger (see README.md, docs/).
cmake_minimum_required(VERSION 3.25)
project(emu VERSION 0.1.0 LANGUAGES C CXX)

# Debian's SystemC 2.3.4 is built as C++17 and does not link from C++20: keep exactly 17.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# Firmware is C11, the same text as for XC16.
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
# Firmware modules land beside the emu binary, where `emu run` looks for them by name.
set(EMU_FIRMWARE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin/firmware)

find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMC REQUIRED IMPORTED_TARGET systemc>=2.3.3)
find_package(fmt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(doctest REQUIRED)
find_package(ZLIB REQUIRED)  # data/broad/*.cols.gz (tools/host/broad_columns.cpp)

add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wall> $<$<COMPILE_LANGUAGE:CXX>:-Wextra>)

include(cmake/EmuFirmware.cmake)
include(cmake/EmuPch.cmake)

add_subdirectory(firmware)
add_subdirectory(models)
add_subdirectory(emu)
add_subdirectory(tools)
add_subdirectory(bench)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

# libFuzzer targets (tests/fuzz): only with clang, through the `fuzz` preset (scripts/fuzz.sh).
option(EMU_FUZZ "Build the libFuzzer targets in tests/fuzz (clang++ only)" OFF)
if(EMU_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
