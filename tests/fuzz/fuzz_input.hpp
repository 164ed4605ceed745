// Shared by the libFuzzer targets (tests/fuzz, docs/testing.md "Fuzzing"): most readers take a
// path, so each input is written to a file in a private temporary folder first.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace emu::fuzz {

// The folder, made once per process (mkdtemp under $TMPDIR or /tmp) and removed at exit.
const std::string& scratch_dir();
// Writes bytes to scratch_dir()/name and returns its path; aborts if it cannot (a fuzzing
// set-up error, not a finding).
std::string write_scratch(const std::string& name, const std::uint8_t* data, std::size_t size);
std::string write_scratch(const std::string& name, const std::string& text);

}  // namespace emu::fuzz
