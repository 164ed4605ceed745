#include "tools/host/input_file.hpp"

#include <filesystem>

#include <fmt/format.h>

namespace emu::host {

void check_input_file(const std::string& path, std::uintmax_t max_bytes, const std::string& what) {
    namespace fs = std::filesystem;
    const std::string shown = path.size() > 120 ? fmt::format("{}... ({} characters)", path.substr(0, 60), path.size()) : path;
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (ec && ec != std::errc::no_such_file_or_directory)
        throw InputFileError(shown, fmt::format("cannot read it: {}", ec.message()));
    if (!fs::exists(st)) throw InputFileError(shown, "no such file");
    if (fs::is_directory(st)) throw InputFileError(shown, fmt::format("is a folder; expected {}", what));
    if (!fs::is_regular_file(st))
        throw InputFileError(shown, fmt::format("is not a regular file (a device or a pipe?); expected {}", what));
    const std::uintmax_t size = fs::file_size(path, ec);
    if (ec) throw InputFileError(shown, fmt::format("cannot read it: {}", ec.message()));
    if (size > max_bytes)
        throw InputFileError(shown, fmt::format("{} bytes, more than the {} expected of {}", size, max_bytes, what));
}

}  // namespace emu::host
