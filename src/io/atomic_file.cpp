#include "odibr/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <system_error>

#include "odibr/error.h"

namespace odibr {

namespace fs = std::filesystem;

fs::path temporaryFor(const fs::path& target) {
    static std::atomic<unsigned> counter{0};
    char host[256] = "host";
    if (::gethostname(host, sizeof host - 1) != 0) std::snprintf(host, sizeof host, "host");
    host[sizeof host - 1] = '\0';
    for (char* c = host; *c; ++c) {
        if (*c == '/' || *c == '.') *c = '_';  // a plain name, whose stem ends at ".tmp-"
    }
    return target.parent_path() /
           ("." + target.stem().string() + ".tmp-" + host + "-" + std::to_string(::getpid()) + "-" +
            std::to_string(counter++) + target.extension().string());
}

void writeAtomically(const fs::path& target,
                     const std::function<void(const fs::path& temporary)>& write) {
    const fs::path temporary = temporaryFor(target);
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
