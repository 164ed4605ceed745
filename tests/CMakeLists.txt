# One test binary; ctest runs each doctest TEST_CASE as its own test (and process), because
# SystemC can elaborate only once per process.
include(${doctest_DIR}/doctest.cmake)

file(GLOB_RECURSE EMU_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# tests/host has its own binary: the PC side links no SystemC and builds in seconds.
list(FILTER EMU_TEST_SOURCES EXCLUDE REGEX "/tests/host/")
# tests/conformance has its own binary (tests/conformance/CMakeLists.txt).
list(FILTER EMU_TEST_SOURCES EXCLUDE REGEX "/tests/conformance/")
# tests/fuzz holds the libFuzzer targets (clang only, the fuzz preset: tests/fuzz/CMakeLists.txt).
list(FILTER EMU_TEST_SOURCES EXCLUDE REGEX "/tests/fuzz/")
# The sweep file's reader and its point expansion are tested directly (tests/cli/test_sweep_spec.cpp).
add_executable(emu_tests ${EMU_TEST_SOURCES}
  ${PROJECT_SOURCE_DIR}/tools/emu/sweep_spec.cpp ${PROJECT_SOURCE_DIR}/tools/emu/yaml_tree.cpp)
target_include_directories(emu_tests PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(emu_tests PRIVATE emu_sim doctest::doctest yaml-cpp)
emu_precompile_headers(emu_tests systemc Eigen/Geometry nlohmann/json.hpp fmt/format.h)
target_compile_definitions(emu_tests PRIVATE
  EMU_FIRMWARE_DIR="${EMU_FIRMWARE_OUTPUT_DIRECTORY}"
  EMU_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  EMU_BINARY="$<TARGET_FILE:emu>")
add_dependencies(emu_tests emu_firmware_all)

doctest_discover_tests(emu_tests
  PROPERTIES ENVIRONMENT "SYSC_DISABLE_COPYRIGHT_MESSAGE=1"
  ADD_LABELS 1)

# The PC side (tools/host): decode, calibrate, fuse, score. Several TEST_CASEs may share a
# process here, but each is still discovered as its own ctest test.
file(GLOB_RECURSE EMU_HOST_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/host/*.cpp)
add_executable(emu_host_tests ${EMU_HOST_TEST_SOURCES})
target_include_directories(emu_host_tests PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
emu_precompile_headers(emu_host_tests Eigen/Dense nlohmann/json.hpp fmt/format.h)
target_link_libraries(emu_host_tests PRIVATE emu_host doctest::doctest ZLIB::ZLIB)  # zlib: test_broad writes .cols.gz
target_compile_definitions(emu_host_tests PRIVATE
  EMU_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  EMU_BINARY="$<TARGET_FILE:emu>")
doctest_discover_tests(emu_host_tests TEST_PREFIX "host/" ADD_LABELS 1)

add_subdirectory(conformance)

# ctest cuts a discovered test's name at ';' and then runs a filter that matches nothing, which
# it reports as passed: refuse such names at configure time.
foreach(src ${EMU_TEST_SOURCES} ${EMU_HOST_TEST_SOURCES})
  file(STRINGS ${src} bad_names REGEX "TEST_CASE\\(\"[^\"]*;")
  if(bad_names)
    message(FATAL_ERROR "${src}: a TEST_CASE name contains ';' (ctest would run nothing for it): ${bad_names}")
  endif()
endforeach()
