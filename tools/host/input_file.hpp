// Every file the tools read is first checked to be one: a regular file of a size that can be
// what is expected (issue #13: a folder, /dev/zero, a pipe or a name too long for the file
// system each got an exception, an endless read or a crash).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace emu::host {

struct InputFileError : std::runtime_error {
    InputFileError(const std::string& shown_path, const std::string& reason)
        : std::runtime_error(shown_path + ": " + reason), shown_path(shown_path), reason(reason) {}
    std::string shown_path;  // the path, shortened if it is absurdly long
    std::string reason;      // "is a folder; expected ..."
};

// Throws InputFileError "PATH: reason" unless path is a regular file of at most max_bytes;
// `what` names what was expected there ("a calibration file (JSON)").
void check_input_file(const std::string& path, std::uintmax_t max_bytes, const std::string& what);

}  // namespace emu::host
