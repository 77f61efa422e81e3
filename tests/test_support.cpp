#include "test_support.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

extern char** environ;

namespace odibr::test {

namespace fs = std::filesystem;

fs::path sharedDataset(const std::string& name) {
    const fs::path dir = fs::path(ODIBR_SOURCE_DIR) / ".." / "shared" / "data" / name;
    return fs::exists(dir / "cameras.json") ? fs::canonical(dir) : fs::path();
}

ScratchDir::ScratchDir(const std::string& label) {
    static std::atomic<int> counter{0};  // runOdibr may be called from several threads
    m_path = fs::temp_directory_path() / ("odibr-test-" + std::to_string(::getpid()) + "-" +
                                          std::to_string(counter++) + "-" + label);
    fs::remove_all(m_path);
    fs::create_directories(m_path);
}

ScratchDir::~ScratchDir() {
    std::error_code ignored;
    fs::remove_all(m_path, ignored);
}

CliResult runOdibr(const std::string& arguments) {
    const ScratchDir capture("cli");
    const fs::path out = capture / "stdout", err = capture / "stderr";
    const std::string command =
        std::string(ODIBR_BINARY) + " " + arguments + " >" + out.string() + " 2>" + err.string();
    const int status = std::system(command.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, readText(out), readText(err)};
}

std::size_t peakMemoryOfOdibr(const std::string& arguments) {
    const std::string command = std::string(ODIBR_BINARY) + " " + arguments + " >/dev/null 2>&1";
    const char* argv[] = {"/bin/sh", "-c", command.c_str(), nullptr};
    pid_t pid = 0;
    if (posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ) != 0) {
        return 0;
    }
    // The shell execs the last command itself, so the child's peak is odibr's.
    int status = 0;
    rusage usage{};
    if (::wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status) || WEXITSTATUS(status)) {
        return 0;
    }
    return std::size_t(usage.ru_maxrss) * 1024;
}

const fs::path& outputOnce(const std::string& label,
                           const std::function<std::string(const fs::path&)>& arguments) {
    static std::map<std::string, std::unique_ptr<ScratchDir>> runs;
    auto& dir = runs[label];
    if (!dir) {
        dir = std::make_unique<ScratchDir>(label);
        const CliResult r = runOdibr(arguments(dir->path()));
        EXPECT_EQ(r.exit_code, 0) << r.err;
    }
    return dir->path();
}

bool killOdibrWhen(const std::vector<std::string>& arguments, const std::function<bool()>& ready,
                   double seconds) {
    std::vector<std::string> words = {ODIBR_BINARY};
    words.insert(words.end(), arguments.begin(), arguments.end());
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    pid_t child = 0;
    const int spawned =
        posix_spawn(&child, words[0].c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (spawned != 0) return false;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!ready() && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    return WIFSIGNALED(status);
}

std::map<std::string, std::string> filesIn(const fs::path& dir,
                                           const std::function<bool(const std::string&)>& skip) {
    std::map<std::string, std::string> files;
    for (const auto& item : fs::directory_iterator(dir)) {
        const std::string name = item.path().filename().string();
        if (!item.is_regular_file() || (skip && skip(name))) continue;
        files[name] = readText(item.path());
    }
    return files;
}

void expectSameFiles(const std::map<std::string, std::string>& a,
                     const std::map<std::string, std::string>& b) {
    for (const auto& [name, bytes] : a) {
        const auto it = b.find(name);
        if (it == b.end()) {
            ADD_FAILURE() << name << " is missing";
        } else {
            EXPECT_TRUE(it->second == bytes) << name << " differs";
        }
    }
    for (const auto& [name, bytes] : b) EXPECT_TRUE(a.count(name)) << name << " is extra";
}

bool runBlenderScript(const fs::path& script, const std::string& arguments, const fs::path& log) {
    return std::system(("blender -b --factory-startup --python-exit-code 3 --python " +
                        script.string() + " -- " + arguments + " > " + log.string() + " 2>&1")
                           .c_str()) == 0;
}

bool buildExampleScene(const fs::path& blend, const std::string& arguments) {
    return runBlenderScript(fs::path(ODIBR_SOURCE_DIR) / "python" / "blender" / "example_scene.py",
                            blend.string() + " " + arguments, blend.string() + ".log");
}

void writeText(const fs::path& file, const std::string& text) {
    std::ofstream(file, std::ios::binary) << text;
}

std::string readText(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

LightField synthLightField(const SynthScene& scene, const std::vector<Camera>& cameras,
                           int samples) {
    LightField lf;
    for (const Camera& c : cameras) {
        View v;
        v.entry.camera = c;
        renderView(scene, c, samples, v.color, v.depth);
        for (float z : v.depth.pixels) v.invalid_depth += z == 0;
        lf.views.push_back(std::move(v));
    }
    return lf;
}

std::unique_ptr<Renderer> rendererFor(const std::string& method, const LightField& lf,
                                      const BlendSettings& blend, const std::vector<Camera>& views,
                                      bool edge_pass) {
    RenderOptions options;
    options.method = methodFromName(method).value();
    options.blend = blend;
    if (!edge_pass) options.edge_samples_per_axis = options.edge_subdivision = 1;
    return makeRenderer(std::make_shared<const LightField>(lf), options, views);
}

}  // namespace odibr::test
