#pragma once
// Helpers shared by the tests: data locations, scratch folders, running the CLI.

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "odibr/lightfield.h"
#include "odibr/render.h"
#include "odibr/synth.h"

namespace odibr::test {

// ../shared/data/<name> beside the checkout, or an empty path when absent.
std::filesystem::path sharedDataset(const std::string& name);

// A fresh, empty folder under the build's scratch space, removed when the object dies.
class ScratchDir {
  public:
    explicit ScratchDir(const std::string& label);
    ~ScratchDir();
    ScratchDir(const ScratchDir&) = delete;
    ScratchDir& operator=(const ScratchDir&) = delete;
    [[nodiscard]] const std::filesystem::path& path() const { return m_path; }
    [[nodiscard]] std::filesystem::path operator/(const std::string& name) const {
        return m_path / name;
    }

  private:
    std::filesystem::path m_path;
};

struct CliResult {
    int exit_code;
    std::string out;  // stdout
    std::string err;  // stderr
};
// Runs the odibr binary with the given argument string (shell syntax).
CliResult runOdibr(const std::string& arguments);

// The peak resident memory, in bytes, of one run of the odibr binary with these arguments (shell
// syntax, output discarded); 0 when it failed.
std::size_t peakMemoryOfOdibr(const std::string& arguments);

// The folder that `odibr ARGUMENTS(folder)` wrote, run once per test process and label (the
// reference a test suite compares its other runs with); removed when the process ends. A
// failing run fails the calling test.
const std::filesystem::path& outputOnce(
    const std::string& label,
    const std::function<std::string(const std::filesystem::path&)>& arguments);

// Starts the odibr binary with these arguments (no shell, output discarded) and kills it hard
// (SIGKILL) as soon as `ready()` holds, or after `seconds`. Returns true when it was killed
// while still running, false when it had ended by itself first.
bool killOdibrWhen(const std::vector<std::string>& arguments, const std::function<bool()>& ready,
                   double seconds = 60);

// A light field rendered in memory by the exact synthetic tracer (linear float colour, exact
// depth).
LightField synthLightField(const SynthScene& scene, const std::vector<Camera>& cameras,
                           int samples = 2);

// A renderer of `method` ("ray" | "warp"), through the pipeline, with these blend settings
// (a radius of 0 is chosen for `views`) and the other options at their defaults; without the
// depth-edge pass (centre rays only) when `edge_pass` is false.
std::unique_ptr<Renderer> rendererFor(const std::string& method, const LightField& lf,
                                      const BlendSettings& blend,
                                      const std::vector<Camera>& views = {}, bool edge_pass = true);

// Every file of a folder (not its subfolders) and its bytes, but those `skip` names.
std::map<std::string, std::string> filesIn(
    const std::filesystem::path& dir, const std::function<bool(const std::string&)>& skip = {});
// Both folders' files (filesIn) are the same, byte for byte.
void expectSameFiles(const std::map<std::string, std::string>& a,
                     const std::map<std::string, std::string>& b);

// Runs Blender in the background on a Python script with `arguments` after its "--", Blender's
// output into `log`; whether the script succeeded.
bool runBlenderScript(const std::filesystem::path& script, const std::string& arguments,
                      const std::filesystem::path& log);
// python/blender/example_scene.py: builds its scene into `blend` with `arguments` (--animate,
// --unit M); whether it succeeded (Blender's output beside it, in <blend>.log).
bool buildExampleScene(const std::filesystem::path& blend, const std::string& arguments = "");

void writeText(const std::filesystem::path& file, const std::string& text);
std::string readText(const std::filesystem::path& file);

}  // namespace odibr::test

#define ODIBR_REQUIRE_SHARED(var, name)                                   \
    const std::filesystem::path var = ::odibr::test::sharedDataset(name); \
    if (var.empty()) GTEST_SKIP() << "../shared/data/" << name << " is absent"
