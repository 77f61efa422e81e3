#pragma once
// libFuzzer calls a target for every input in one process: one scratch file, named with the
// extension its reader goes by, serves them all and is removed at exit.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace odibr::fuzz {

// The process's scratch file; the first call's extension names it.
inline const std::filesystem::path& scratchFile(const char* extension) {
    static const std::filesystem::path file = [&] {
        const std::filesystem::path f = std::filesystem::temp_directory_path() /
                                        ("odibr-fuzz-" + std::to_string(::getpid()) + extension);
        std::atexit([] { std::remove(scratchFile("").c_str()); });
        return f;
    }();
    return file;
}

// The input written to `file`, whole; false when it cannot be.
inline bool writeScratch(const std::filesystem::path& file, const std::uint8_t* data,
                         std::size_t size) {
    std::FILE* out = std::fopen(file.c_str(), "wb");
    if (!out) return false;
    const bool written = size == 0 || std::fwrite(data, 1, size, out) == size;
    return std::fclose(out) == 0 && written;
}

}  // namespace odibr::fuzz
