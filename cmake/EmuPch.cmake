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

# ccache caches a compile that uses a PCH only with this sloppiness (ccache manual, "Precompiled
# headers"); without it every C++ compile of a ccache build would miss. Safe here: no source
# uses __DATE__ or __TIME__, and the PCHs hold only third-party headers. Left alone when the
# environment already sets both (export CCACHE_SLOPPINESS=pch_defines,time_macros).
if(EMU_PRECOMPILED_HEADERS AND CMAKE_CXX_COMPILER_LAUNCHER MATCHES "ccache" AND
   NOT CMAKE_CXX_COMPILER_LAUNCHER MATCHES "CCACHE_SLOPPINESS" AND
   NOT ("$ENV{CCACHE_SLOPPINESS}" MATCHES "pch_defines" AND "$ENV{CCACHE_SLOPPINESS}" MATCHES "time_macros"))
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_SLOPPINESS=pch_defines,time_macros
      ${CMAKE_CXX_COMPILER_LAUNCHER})
endif()
