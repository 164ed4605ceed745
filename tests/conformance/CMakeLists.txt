# tests/conformance: the access sequences widely used public drivers make, replayed against the
# chip models (issue #10). One binary; ctest runs each TEST_CASE as its own test (and process),
# named "conformance/<case>". Every test_*.cpp here is picked up: files for each chip are named
# test_<chip>_*.cpp, so helpers working on different chips add files, not lines.
file(GLOB EMU_CONFORMANCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(emu_conformance_tests ${PROJECT_SOURCE_DIR}/tests/main.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/mcu_harness.cpp ${EMU_CONFORMANCE_SOURCES})
target_include_directories(emu_conformance_tests PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(emu_conformance_tests PRIVATE emu_sim doctest::doctest)
emu_precompile_headers(emu_conformance_tests systemc fmt/format.h)
doctest_discover_tests(emu_conformance_tests TEST_PREFIX "conformance/"
  PROPERTIES ENVIRONMENT "SYSC_DISABLE_COPYRIGHT_MESSAGE=1"
  ADD_LABELS 1)

foreach(src ${EMU_CONFORMANCE_SOURCES})
  file(STRINGS ${src} bad_names REGEX "TEST_CASE\\(\"[^\"]*;")
  if(bad_names)
    message(FATAL_ERROR "${src}: a TEST_CASE name contains ';' (ctest would run nothing for it): ${bad_names}")
  endif()
endforeach()
