// Interruption: SIGINT or SIGTERM stops a render between tiles and an extension job between
// views; the process exits with 128 + the signal, leaves only complete files (no temporaries)
// and, for an extension job, a progress file from which a rerun resumes to the same bytes.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "odibr/atomic_file.h"
#include "odibr/camera_json.h"
#include "odibr/image_io.h"
#include "odibr/interrupt.h"
#include "odibr/lightfield.h"
#include "ray/ray_renderer.h"
#include "test_support.h"
#include "warp/forward_warper.h"

extern char** environ;

namespace odibr {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const std::string kInput = std::string(ODIBR_SOURCE_DIR) + "/data/classroom_front";

// Forgets a recorded signal whatever the test's outcome.
struct InterruptReset {
    ~InterruptReset() { requestInterrupt(0); }
};

std::vector<std::string> words(const std::string& text) {
    std::istringstream in(text);
    std::vector<std::string> out;
    for (std::string w; in >> w;) out.push_back(w);
    return out;
}

// The odibr binary started with `arguments` (no shell), its output going to files in `logs`.
class Child {
  public:
    Child(const std::string& arguments, const fs::path& logs) {
        std::vector<std::string> argv_words = words(arguments);
        argv_words.insert(argv_words.begin(), ODIBR_BINARY);
        std::vector<char*> argv;
        for (std::string& w : argv_words) argv.push_back(w.data());
        argv.push_back(nullptr);
        const std::string out = (logs / "stdout").string(), err = (logs / "stderr").string();
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                         0644);
        posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                         0644);
        m_started = posix_spawn(&m_pid, ODIBR_BINARY, &actions, nullptr, argv.data(), environ) == 0;
        posix_spawn_file_actions_destroy(&actions);
        m_err = logs / "stderr";
    }
    ~Child() {
        if (m_started && !m_waited) {
            ::kill(m_pid, SIGKILL);
            (void)wait();
        }
    }
    Child(const Child&) = delete;
    Child& operator=(const Child&) = delete;

    [[nodiscard]] bool started() const { return m_started; }
    [[nodiscard]] bool running() {
        if (m_waited) return false;
        int status = 0;
        if (::waitpid(m_pid, &status, WNOHANG) == m_pid) {
            m_waited = true;
            m_status = status;
        }
        return !m_waited;
    }
    void signal(int number) { ::kill(m_pid, number); }
    // The raw wait status.
    int wait() {
        if (!m_waited) {
            ::waitpid(m_pid, &m_status, 0);
            m_waited = true;
        }
        return m_status;
    }
    [[nodiscard]] std::string err() const { return test::readText(m_err); }

  private:
    pid_t m_pid = 0;
    bool m_started = false, m_waited = false;
    int m_status = 0;
    fs::path m_err;
};

// Waits until `ready` holds or the child ends; false when it ended first or time ran out.
template <typename Ready>
bool waitFor(Child& child, Ready&& ready, std::chrono::seconds limit = std::chrono::seconds(300)) {
    const auto deadline = Clock::now() + limit;
    while (Clock::now() < deadline) {
        if (ready()) return true;
        if (!child.running()) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return false;
}

std::vector<std::string> temporariesIn(const fs::path& dir) {
    std::vector<std::string> found;
    for (const auto& item : fs::directory_iterator(dir)) {
        const std::string name = item.path().filename().string();
        if (name.find(".tmp-") != std::string::npos) found.push_back(name);
    }
    return found;
}

void expectSameFiles(const fs::path& expected, const fs::path& actual) {
    std::map<std::string, std::string> files;
    for (const auto& item : fs::directory_iterator(expected)) {
        files[item.path().filename().string()] = test::readText(item.path());
    }
    for (const auto& item : fs::directory_iterator(actual)) {
        const std::string name = item.path().filename().string();
        const auto it = files.find(name);
        if (it == files.end()) {
            ADD_FAILURE() << name << " is extra";
            continue;
        }
        EXPECT_TRUE(test::readText(item.path()) == it->second) << name << " differs";
        files.erase(it);
    }
    for (const auto& [name, bytes] : files) ADD_FAILURE() << name << " is missing";
}

std::size_t doneCount(const fs::path& manifest) {
    try {
        return nlohmann::json::parse(test::readText(manifest)).at("done").size();
    } catch (const std::exception&) {
        return 0;  // not written yet
    }
}

// Views of the sample at 512 × 512 (each takes a while to render), named r0, r1, ...
void writeLargeViews(const fs::path& file, int count) {
    const CameraList gt = readCameraList(kInput + "/gt/cameras.json");
    CameraList views;
    for (int i = 0; i < count; ++i) {
        CameraEntry entry = gt.cameras[std::size_t(i) % gt.cameras.size()];
        Camera& c = entry.camera;
        const double scale = 2.0;
        c.name = "r" + std::to_string(i);
        c.width = int(c.width * scale);
        c.height = int(c.height * scale);
        c.fx *= scale;
        c.fy *= scale;
        c.cx *= scale;
        c.cy *= scale;
        entry.color_file = entry.depth_file = "";
        views.cameras.push_back(entry);
    }
    writeCameraList(file, views);
}

// The depth pixels of a written view (its EXR carries the time it was written).
std::vector<float> depthPixels(const fs::path& file) {
    return readImageFile(file).image.pixels;
}

TEST(Interrupt, ExitCodesFollowTheShellConvention) {
    EXPECT_EQ(Interrupted(SIGINT).exitCode(), 130);
    EXPECT_EQ(Interrupted(SIGTERM).exitCode(), 143);
    EXPECT_STREQ(Interrupted(SIGTERM).what(), "interrupted by SIGTERM");
}

TEST(Interrupt, TheHandlerOnlyRecordsTheSignal) {
    const InterruptReset reset;
    installInterruptHandlers();
    ASSERT_EQ(::raise(SIGTERM), 0);  // the process goes on
    EXPECT_EQ(interruptSignal(), SIGTERM);
    EXPECT_THROW(throwIfInterrupted(), Interrupted);
    requestInterrupt(0);
    EXPECT_NO_THROW(throwIfInterrupted());
}

TEST(Interrupt, RenderersStopOnceASignalIsRecorded) {
    const InterruptReset reset;
    const LightField lf = loadLightField(kInput, {"v001", "v005"});
    const Camera view = readCameraList(kInput + "/gt/cameras.json").cameras.front().camera;
    BlendSettings blend;
    blend.window.radius = 0.2;
    for (const auto& renderer :
         {test::rendererFor("ray", lf, blend), test::rendererFor("warp", lf, blend)}) {
        requestInterrupt(SIGINT);
        try {
            (void)renderer->render(view);
            ADD_FAILURE() << "rendered in spite of the signal";
        } catch (const Interrupted& e) {
            EXPECT_EQ(e.signal(), SIGINT);
        }
        requestInterrupt(0);
        EXPECT_LT(renderer->render(view).holeFraction(), 1.0);  // it renders again
    }
}

TEST(Interrupt, AStoppedAtomicWriteLeavesNoTemporary) {
    const InterruptReset reset;
    const test::ScratchDir dir("interrupt-write");
    requestInterrupt(SIGTERM);
    EXPECT_THROW(writeAtomically(dir / "out.txt",
                                 [](const fs::path& temporary) {
                                     test::writeText(temporary, "half of it");
                                     throwIfInterrupted();
                                 }),
                 Interrupted);
    EXPECT_TRUE(fs::is_empty(dir.path()));
}

// A render stopped part-way leaves nothing of itself: not the views it finished, nor the folder
// it made; the rerun writes what an uninterrupted run writes.
TEST(Interrupt, SigintStopsARenderMidViewAndLeavesNothing) {
    const test::ScratchDir work("interrupt-render");
    const fs::path views = work / "views.json", out = work / "out", reference = work / "ref";
    constexpr int kViews = 3;
    writeLargeViews(views, kViews);
    const std::string args = "render " + kInput + " --views " + views.string() + " --out ";

    Child child(args + out.string(), work.path());
    ASSERT_TRUE(child.started());
    // The first view's last file: the second view is being rendered.
    ASSERT_TRUE(waitFor(child, [&] { return fs::exists(out / "r0_holes.png"); })) << child.err();
    const auto signalled = Clock::now();
    child.signal(SIGINT);
    const int status = child.wait();
    const double seconds = std::chrono::duration<double>(Clock::now() - signalled).count();
    ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 130) << child.err();
    EXPECT_NE(child.err().find("interrupted by SIGINT"), std::string::npos) << child.err();
    EXPECT_LT(seconds, 10.0) << "took " << seconds << " s to stop";
    std::printf("stopped %.3f s after SIGINT\n", seconds);
    EXPECT_FALSE(fs::exists(out)) << "the render's folder is left";

    const auto full = test::runOdibr(args + reference.string());
    ASSERT_EQ(full.exit_code, 0) << full.err;
    const auto rerun = test::runOdibr(args + out.string());
    ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
    for (int i = 0; i < kViews; ++i) {
        const FilmFiles files = filmFilesOf("r" + std::to_string(i));
        EXPECT_EQ(test::readText(out / files.color), test::readText(reference / files.color))
            << files.color;
        EXPECT_EQ(test::readText(out / files.holes), test::readText(reference / files.holes))
            << files.holes;
        EXPECT_EQ(depthPixels(out / files.depth), depthPixels(reference / files.depth))
            << files.depth;
    }
    EXPECT_EQ(test::readText(out / "cameras.json"), test::readText(reference / "cameras.json"));
}

TEST(Interrupt, SigtermStopsAnExtensionJobThatResumesToTheSameFiles) {
    const test::ScratchDir work("interrupt-extend");
    const fs::path out = work / "out", reference = work / "ref";
    // 54 360° views through a 20 cm cube in front of the sample rig.
    const std::string args = "extend " + kInput +
                             " --volume box:0.2,0.2,0.2 --max-dist 0.05 --res 192x96 --radius 0.2 "
                             "--quiet --out ";
    const auto full = test::runOdibr(args + reference.string());
    ASSERT_EQ(full.exit_code, 0) << full.err;

    Child child(args + out.string(), work.path());
    ASSERT_TRUE(child.started());
    const fs::path manifest = out / "extend-done.json";
    ASSERT_TRUE(waitFor(child, [&] { return doneCount(manifest) >= 3; })) << child.err();
    child.signal(SIGTERM);
    const int status = child.wait();
    ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 143) << child.err();
    EXPECT_TRUE(temporariesIn(out).empty()) << temporariesIn(out).front();
    EXPECT_FALSE(fs::exists(out / "cameras.json"));
    const std::size_t done = doneCount(manifest);
    EXPECT_GE(done, 3u);
    EXPECT_LT(done, 54u);

    const auto rerun = test::runOdibr(args + out.string());
    ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
    EXPECT_NE(rerun.out.find(std::to_string(done) + " already done"), std::string::npos)
        << rerun.out;
    expectSameFiles(reference, out);
}

}  // namespace
}  // namespace odibr
