// A test process's scratch folder, TMPDIR/emu-NAME-PID, removed when the process ends (each
// ctest case is its own process, and runs of the shipped scenarios leave hundreds of MB: a
// developer's /tmp filled up after a few dozen suite runs). EMU_KEEP_TEST_FILES=1 keeps them,
// to look at what a failing test wrote.
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <set>
#include <string>

namespace emu::test {

class ScratchFolders {
public:
    static ScratchFolders& instance() {
        static ScratchFolders s;
        return s;
    }
    void add(const std::filesystem::path& p) {
        std::lock_guard<std::mutex> lock(m_);
        dirs_.insert(p);
    }
    ~ScratchFolders() {
        const char* keep = std::getenv("EMU_KEEP_TEST_FILES");
        if (keep && *keep && std::string(keep) != "0") return;
        for (const auto& d : dirs_) {
            std::error_code ec;
            std::filesystem::remove_all(d, ec);
        }
    }

private:
    std::mutex m_;
    std::set<std::filesystem::path> dirs_;
};

// The folder (created if missing) for this process and this name: the same path every call.
inline std::filesystem::path scratch_folder(const std::string& name) {
    const std::filesystem::path d = std::filesystem::temp_directory_path() / ("emu-" + name + "-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    ScratchFolders::instance().add(d);
    return d;
}

}  // namespace emu::test
