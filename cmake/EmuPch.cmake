# Precompiled headers for the heavy third-party headers (issue #12: a fresh build of README line 1
# in under 5 minutes on the 2-core VM). Parsing <systemc>, Eigen, nlohmann/json, fmt or CLI11
# costs 0.5-1.7 s of CPU per source file (g++ 12 -fsyntax-only, docs/performance.md); each
# target parses them once into its PCH instead. Only headers outside the project go in, so
# editing a project header never rebuilds a PCH, and a source still includes what it uses
# (a build with -DEMU_PRECOMPILED_HEADERS=OFF checks that).
option(EMU_PRECOMPILED_HEADERS "Precompile SystemC, Eigen, nlohmann/json, fmt and CLI11 per C++ target" ON)

# emu_precompile_headers(<target> <header>...): <header> as in #include <...>, e.g. systemc.
function(emu_precompile_headers target)
  if(NOT EMU_PRECOMPILED_HEADERS)
    return()
  endif()
  set(headers)
  foreach(h ${ARGN})
    list(APPEND headers "$<$<COMPILE_LANGUAGE:CXX>:<${h}$<ANGLE-R>>")
  endforeach()
  target_precompile_headers(${target} PRIVATE ${headers})
endfunction()
