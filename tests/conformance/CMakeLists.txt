# Conformance suite: the access sequences of widely used public drivers (Linux, InvenSense MPL,
# Arduino libraries, vendor application notes) replayed against the chip models, in our own
# code; each test asserts registers, timing and that correct use raises no finding. Files are
# named test_<chip>_<driver>.cpp; every *.cpp here is part of emu_tests (one process per
# TEST_CASE, as the rest of tests/).
file(GLOB EMU_CONFORMANCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
target_sources(emu_tests PRIVATE ${EMU_CONFORMANCE_SOURCES})

# As in tests/CMakeLists.txt: ctest cuts a test name at ';' and then runs nothing.
foreach(src ${EMU_CONFORMANCE_SOURCES})
  file(STRINGS ${src} bad_names REGEX "TEST_CASE\\(\"[^\"]*;")
  if(bad_names)
    message(FATAL_ERROR "${src}: a TEST_CASE name contains ';' (ctest would run nothing for it): ${bad_names}")
  endif()
endforeach()
