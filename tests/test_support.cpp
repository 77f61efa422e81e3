#include "test_support.h"

#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <sstream>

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
                                      int edge_samples_per_axis) {
    RenderOptions options;
    options.method = methodFromName(method).value();
    options.blend = blend;
    options.edge_samples_per_axis = edge_samples_per_axis;
    return makeRenderer(std::make_shared<const LightField>(lf), options, views);
}

}  // namespace odibr::test
