#include "odibr/atomic_file.h"

#include <unistd.h>

#include <fstream>
#include <system_error>

#include "odibr/error.h"

namespace odibr {

namespace fs = std::filesystem;

void writeAtomically(const fs::path& target,
                     const std::function<void(const fs::path& temporary)>& write) {
    const fs::path temporary =
        target.parent_path() / ("." + target.stem().string() + ".tmp-" +
                                std::to_string(::getpid()) + target.extension().string());
    try {
        write(temporary);
        fs::rename(temporary, target);
    } catch (...) {
        std::error_code ignored;
        fs::remove(temporary, ignored);
        throw;
    }
}

void writeTextAtomically(const fs::path& target, const std::string& text) {
    writeAtomically(target, [&](const fs::path& temporary) {
        std::ofstream out(temporary, std::ios::binary);
        out << text;
        out.close();
        if (!out) throw Error(target.string(), "", "", "cannot write file");
    });
}

}  // namespace odibr
