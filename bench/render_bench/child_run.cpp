#include "child_run.h"

#include <spawn.h>
#include <sys/wait.h>

#include <fstream>
#include <stdexcept>

extern char** environ;

namespace odibr::bench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Runs this program with `args` and returns the JSON it wrote.
json spawnRun(const std::vector<std::string>& args, const fs::path& json_file) {
    const std::string exe = fs::read_symlink("/proc/self/exe").string();
    std::vector<std::string> all = {exe};
    all.insert(all.end(), args.begin(), args.end());
    all.insert(all.end(), {"--json", json_file.string()});
    std::vector<char*> argv;
    for (std::string& s : all) argv.push_back(s.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
        throw std::runtime_error("cannot start " + exe);
    }
    int status = 0;
    if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::string command;
        for (std::size_t k = 1; k < all.size(); ++k) command += " " + all[k];
        throw std::runtime_error("run failed:" + command);
    }
    std::ifstream in(json_file);
    return json::parse(in);
}

std::vector<std::string> argsOf(const ChildRun& run, int threads) {
    std::vector<std::string> args = {"run",
                                     "--setting",
                                     run.setting,
                                     "--repeats",
                                     std::to_string(run.repeats),
                                     "--threads",
                                     std::to_string(threads)};
    if (!run.max_memory.empty()) args.insert(args.end(), {"--max-memory", run.max_memory});
    const std::vector<std::string> source = run.source.argv();
    args.insert(args.end(), source.begin(), source.end());
    return args;
}

}  // namespace

std::vector<json> runInChildren(const std::vector<ChildRun>& runs, int threads,
                                const fs::path& out) {
    fs::create_directories(out / ".runs");
    std::vector<json> results;
    for (std::size_t k = 0; k < runs.size(); ++k) {
        results.push_back(
            spawnRun(argsOf(runs[k], threads), out / ".runs" / (std::to_string(k) + ".json")));
    }
    fs::remove_all(out / ".runs");
    return results;
}

}  // namespace odibr::bench
