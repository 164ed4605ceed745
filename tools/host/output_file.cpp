#include "tools/host/output_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

namespace emu::host {

namespace fs = std::filesystem;

void write_text_file(const std::string& path, const std::string& text) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) throw std::runtime_error(fmt::format("{}: cannot write: {}", path, std::strerror(errno)));
    const bool wrote = std::fwrite(text.data(), 1, text.size(), f) == text.size() && std::fflush(f) == 0;
    const int err = errno;
    const bool closed = std::fclose(f) == 0;
    if (!wrote || !closed)
        throw std::runtime_error(fmt::format("{}: cannot write: {}", path, std::strerror(wrote ? errno : err)));
}

std::string OutputSet::stage(const std::string& path) {
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (fs::exists(st) && !fs::is_regular_file(st)) {
        if (fs::is_directory(st)) throw std::runtime_error(fmt::format("{}: is a folder; expected a file name to write", path));
        return path;  // a device or a pipe: written directly
    }
    const std::string tmp = fmt::format("{}.partial-{}", path, getpid());
    staged_.emplace_back(tmp, path);
    return tmp;
}

void OutputSet::commit() {
    for (const auto& [tmp, path] : staged_) {
        std::error_code ec;
        if (!fs::exists(tmp, ec)) continue;  // staged but not written (an optional output)
        fs::rename(tmp, path, ec);
        if (ec) throw std::runtime_error(fmt::format("{}: cannot write: {}", path, ec.message()));
    }
    staged_.clear();
}

OutputSet::~OutputSet() {
    for (const auto& [tmp, path] : staged_) {
        std::error_code ec;
        fs::remove(tmp, ec);
    }
}

}  // namespace emu::host
