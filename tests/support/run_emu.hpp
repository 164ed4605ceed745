// Runs the emu binary (EMU_BINARY) through the shell with stdout and stderr into DIR/log.txt:
// the exit code and what it printed, for the command-line tests.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

namespace emu::test {

struct EmuResult {
    int exit_code;
    std::string output;  // stdout and stderr
};

inline EmuResult run_emu_in(const std::string& args, const std::filesystem::path& dir) {
    const std::filesystem::path log = dir / "log.txt";
    const std::string cmd = std::string(EMU_BINARY) + " " + args + " > " + log.string() + " 2>&1";
    const int status = std::system(cmd.c_str());
    std::ifstream f(log);
    std::stringstream ss;
    ss << f.rdbuf();
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ss.str()};
}

// A file's bytes ("" if it cannot be read), for comparing outputs.
inline std::string read_file(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

}  // namespace emu::test
