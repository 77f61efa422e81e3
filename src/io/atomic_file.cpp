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

void removeTemporariesOf(const fs::path& dir, const std::set<std::string>& stems) {
    std::error_code ignored;
    for (const auto& item : fs::directory_iterator(dir, ignored)) {
        // ".<stem>.tmp-<host>-<pid>-<n><extension>", the host without dots.
        const std::string name = item.path().filename().string();
        const auto tmp = name.rfind(".tmp-");
        if (name.empty() || name[0] != '.' || tmp == std::string::npos) continue;
        if (stems.count(name.substr(1, tmp - 1))) fs::remove(item.path(), ignored);
    }
}

}  // namespace odibr
