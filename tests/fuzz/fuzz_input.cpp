#include "fuzz_input.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace emu::fuzz {

const std::string& scratch_dir() {
    static const std::string dir = [] {
        const char* tmp = std::getenv("TMPDIR");
        std::string tmpl = std::string(tmp && *tmp ? tmp : "/tmp") + "/emu-fuzz-XXXXXX";
        if (!mkdtemp(tmpl.data())) {
            std::perror("emu fuzz: mkdtemp");
            std::abort();
        }
        static std::string keep;
        keep = tmpl;
        std::atexit([] {
            std::error_code ec;
            std::filesystem::remove_all(keep, ec);
        });
        return tmpl;
    }();
    return dir;
}

std::string write_scratch(const std::string& name, const std::uint8_t* data, std::size_t size) {
    const std::string path = scratch_dir() + "/" + name;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f || (size && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
        std::perror(("emu fuzz: writing " + path).c_str());
        std::abort();
    }
    return path;
}

std::string write_scratch(const std::string& name, const std::string& text) {
    return write_scratch(name, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

}  // namespace emu::fuzz
