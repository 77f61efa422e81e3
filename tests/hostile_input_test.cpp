// Hostile input: every loader and parser refuses bad input with exit code 2 and one line on
// stderr that names the file, the field or camera, and the value; nothing is written, nothing
// crashes or hangs. Each case breaks one thing in a small valid light field; the catalogue with
// the expected messages is docs/hostile-input.md.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "odibr/camera_json.h"
#include "odibr/image.h"
#include "odibr/image_io.h"
#include "test_support.h"

namespace odibr {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::runOdibr;
using test::writeText;

constexpr int kSize = 8;

json perspectiveCamera(const std::string& name, double y) {
    return {{"Name", name},
            {"Position", {0.0, y, 0.0}},
            {"Rotation", {0.0, 0.0, 0.0}},
            {"Depth_range", {0.5, 10.0}},
            {"Resolution", {kSize, kSize}},
            {"Projection", "Perspective"},
            {"Focal", {8.0, 8.0}},
            {"Principle_point", {4.0, 4.0}},
            {"BitDepthColor", 8},
            {"BitDepthDepth", 16},
            {"HasInvalidDepth", false}};
}

void writeImage(const fs::path& file, int width, int height, int channels, float value,
                SampleType type) {
    writeImageFile(file, Image(width, height, channels, value), type);
}

std::string bytesOf(const fs::path& file) {
    return test::readText(file);
}

void truncateTo(const fs::path& file, double fraction) {
    const std::string bytes = bytesOf(file);
    writeText(file, bytes.substr(0, std::size_t(double(bytes.size()) * fraction)));
}

std::uint32_t crc32(const std::string& bytes) {
    std::uint32_t crc = 0xffffffffu;
    for (unsigned char b : bytes) {
        crc ^= b;
        for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

std::string bigEndian(std::uint32_t v) {
    return {char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
}

std::string pngChunk(const std::string& type, const std::string& data) {
    return bigEndian(std::uint32_t(data.size())) + type + data + bigEndian(crc32(type + data));
}

// A PNG that is only a (valid) header declaring width × height RGB pixels: decoding it would
// need the memory, reading its header must not.
void writePngHeaderOnly(const fs::path& file, std::uint32_t width, std::uint32_t height) {
    const std::string ihdr =
        bigEndian(width) + bigEndian(height) + "\x08\x02" + std::string(3, '\0');  // 8-bit RGB
    writeText(file, std::string("\x89PNG\r\n\x1a\n", 8) + pngChunk("IHDR", ihdr) +
                        pngChunk("IDAT", "") + pngChunk("IEND", ""));
}

// The files of one scratch tree with their sizes: a failed run must leave it unchanged.
std::map<std::string, std::uintmax_t> treeOf(const fs::path& root) {
    std::map<std::string, std::uintmax_t> files;
    for (const auto& e : fs::recursive_directory_iterator(root)) {
        files[e.path().string()] = e.is_regular_file() ? e.file_size() : 0;
    }
    return files;
}

// A valid light field (two 8×8 cameras a and b, 8-bit colour, 16-bit inverse depth), a views
// file with one virtual view, and an eval pair (a prediction of that view and its ground
// truth). A case breaks one thing, then the commands run on it.
struct Fixture {
    test::ScratchDir scratch{"hostile"};
    fs::path lf = scratch / "lf";
    fs::path views_file = scratch / "views.json";
    fs::path out = scratch / "out";
    fs::path pred = scratch / "pred";
    fs::path gt = scratch / "gt";
    fs::path eval_json = scratch / "eval.json";

    json cameras = {{"Version", "4.0"},
                    {"cameras", {perspectiveCamera("a", 0.0), perspectiveCamera("b", 0.1)}}};
    json views = {{"cameras", {perspectiveCamera("view", 0.05)}}};
    json predicted = views;
    json truth = views;
    std::optional<std::string> cameras_text;  // verbatim lf/cameras.json instead of `cameras`

    Fixture() {
        fs::create_directories(lf);
        fs::create_directories(pred);
        fs::create_directories(gt);
        for (int i = 0; i < 2; ++i) {
            json& c = cameras["cameras"][i];
            const std::string name = c["Name"];
            c["NameColor"] = name + "_color.png";
            c["NameDepth"] = name + "_depth16.png";
            writeImage(lf / (name + "_color.png"), kSize, kSize, 3, 0.5f, SampleType::Uint8);
            writeImage(lf / (name + "_depth16.png"), kSize, kSize, 1, 0.5f, SampleType::Uint16);
        }
        predicted["cameras"][0]["NameColor"] = "view.png";
        truth["cameras"][0]["NameColor"] = "view_color.png";
        writeImage(pred / "view.png", kSize, kSize, 3, 0.5f, SampleType::Uint8);
        writeImage(gt / "view_color.png", kSize, kSize, 3, 0.5f, SampleType::Uint8);
    }

    json& cam(int i) { return cameras["cameras"][i]; }
    fs::path color(int i) { return lf / cam(i)["NameColor"].get<std::string>(); }
    fs::path depth(int i) { return lf / cam(i)["NameDepth"].get<std::string>(); }

    void writeJson() {
        writeText(lf / "cameras.json", cameras_text ? *cameras_text : cameras.dump(1));
        writeText(views_file, views.dump(1));
        writeText(pred / "cameras.json", predicted.dump(1));
        writeText(gt / "cameras.json", truth.dump(1));
    }

    [[nodiscard]] std::string info() const { return "info " + lf.string(); }
    // The forward warper: the cheapest renderer, and bad input fails before any is built.
    [[nodiscard]] std::string render(const std::string& options = "") const {
        return "render " + lf.string() + " --views " + views_file.string() + " --out " +
               out.string() + " --method warp " + options;
    }
    [[nodiscard]] std::string eval() const {
        return "eval " + pred.string() + " " + gt.string() + " --json " + eval_json.string();
    }
};

// Which commands a case runs: a broken light field fails `info` and `render`, a broken views
// file or option fails `render`, a broken prediction or ground truth fails `eval`.
enum class Through { LightField, Render, Eval };

struct HostileCase {
    std::string name;
    Through through;
    std::function<void(Fixture&)> make;
    std::vector<std::string> expect;  // substrings of the error line: file, field or camera, value
    std::string options = "";         // extra render options
};

std::vector<HostileCase> catalogue() {
    using T = Through;
    const auto lfText = [](std::string text) {
        return [text](Fixture& f) { f.cameras_text = text; };
    };
    const auto set = [](int i, const char* key, json value) {
        return [=](Fixture& f) { f.cam(i)[key] = value; };
    };
    const auto drop = [](const char* key) { return [=](Fixture& f) { f.cam(0).erase(key); }; };
    // Replaces the first `from` in the dumped cameras.json (for what JSON values cannot hold).
    const auto edit = [](std::string from, std::string to) {
        return [=](Fixture& f) {
            std::string text = f.cameras.dump();
            text.replace(text.find(from), from.size(), to);
            f.cameras_text = text;
        };
    };
    const auto noOp = [](Fixture&) {};
    return {
        // The camera JSON.
        {"MalformedJson",
         T::LightField,
         lfText(R"({"cameras": [{"Name": "a",}]})"),
         {"cameras.json", "cameras[0].Name", "malformed JSON", "line 1, column 27"}},
        {"EmptyCameraFile",
         T::LightField,
         lfText(""),
         {"cameras.json", "malformed JSON", "unexpected end of input"}},
        {"CamerasNotArray",
         T::LightField,
         lfText(R"({"cameras": {"a": 1}})"),
         {"cameras.json", "cameras = {\"a\":1}", "expected an array"}},
        {"EmptyCameraList",
         T::LightField,
         lfText(R"({"cameras": []})"),
         {"cameras.json", "cameras = []", "no cameras"}},
        {"DeepNesting",
         T::LightField,
         lfText(R"({"cameras": )" + std::string(100000, '[') + std::string(100000, ']') + "}"),
         {"cameras.json", "cameras[0][0]", "nested deeper than 64 levels"}},
        {"DuplicateKey",
         T::LightField,
         edit(R"("Name":"a")", R"("Name":"a","Name":"b")"),
         {"cameras.json", "cameras[0].Name", "duplicate key"}},
        {"MissingName",
         T::LightField,
         drop("Name"),
         {"cameras.json", "cameras[0] Name", "missing key"}},
        {"MissingPosition",
         T::LightField,
         drop("Position"),
         {"cameras.json", "camera 'a' Position", "missing key"}},
        {"MissingRotation",
         T::LightField,
         drop("Rotation"),
         {"cameras.json", "camera 'a' Rotation", "missing key"}},
        {"MissingDepthRange",
         T::LightField,
         drop("Depth_range"),
         {"cameras.json", "camera 'a' Depth_range", "missing key"}},
        {"MissingResolution",
         T::LightField,
         drop("Resolution"),
         {"cameras.json", "camera 'a' Resolution", "missing key"}},
        {"MissingProjection",
         T::LightField,
         drop("Projection"),
         {"cameras.json", "camera 'a' Projection", "missing key"}},
        {"MissingFocal",
         T::LightField,
         drop("Focal"),
         {"cameras.json", "camera 'a' Focal", "missing key"}},
        {"MissingPrinciplePoint",
         T::LightField,
         drop("Principle_point"),
         {"cameras.json", "camera 'a' Principle_point", "missing key"}},
        {"PositionNotArray",
         T::LightField,
         set(0, "Position", "0,0,0"),
         {"cameras.json", "camera 'a' Position = \"0,0,0\"", "expected an array of 3 numbers"}},
        {"PositionHugeNumber",
         T::LightField,
         edit(R"("Position":[0.0,0.0)", R"("Position":[0.0,1e999)"),
         {"cameras.json", "cameras[0].Position[1] = 1e999", "number out of range"}},
        {"PositionNanString",
         T::LightField,
         set(0, "Position", {0, "NaN", 0}),
         {"cameras.json", "camera 'a' Position = [0,\"NaN\",0]", "expected a number"}},
        {"NearAboveFar",
         T::LightField,
         set(0, "Depth_range", {10, 0.5}),
         {"cameras.json", "camera 'a' Depth_range = [10,0.5]", "expected 0 < near < far"}},
        {"NearZero",
         T::LightField,
         set(1, "Depth_range", {0, 10}),
         {"cameras.json", "camera 'b' Depth_range = [0,10]", "expected 0 < near < far"}},
        {"UnknownProjection",
         T::LightField,
         set(0, "Projection", "Fisheye"),
         {"cameras.json", "camera 'a' Projection = \"Fisheye\"", "expected Perspective or"}},
        {"DuplicateCameraName",
         T::LightField,
         set(1, "Name", "a"),
         {"cameras.json", "cameras[1] Name = \"a\"", "duplicate camera name"}},
        {"FocalZero",
         T::LightField,
         set(0, "Focal", {8, 0}),
         {"cameras.json", "camera 'a' Focal = [8,0]", "expected positive focal lengths"}},
        {"ResolutionNotInteger",
         T::LightField,
         set(0, "Resolution", {8.5, 8}),
         {"cameras.json", "camera 'a' Resolution = [8.5,8]", "expected two integers"}},
        {"ResolutionGigantic",
         T::LightField,
         set(0, "Resolution", {65536, 65536}),
         {"cameras.json", "camera 'a' Resolution = [65536,65536]", "more than 268435456 pixels"}},
        {"BitDepthColorZero",
         T::LightField,
         set(0, "BitDepthColor", 0),
         {"cameras.json", "camera 'a' BitDepthColor = 0", "out of range [1, 16]"}},
        {"BitDepthDepth17",
         T::LightField,
         set(0, "BitDepthDepth", 17),
         {"cameras.json", "camera 'a' BitDepthDepth = 17", "out of range [1, 16]"}},
        {"BitDepthDepthNegative",
         T::LightField,
         set(1, "BitDepthDepth", -16),
         {"cameras.json", "camera 'b' BitDepthDepth = -16", "out of range [1, 16]"}},
        {"NameColorParent",
         T::LightField,
         set(0, "NameColor", "../a_color.png"),
         {"cameras.json", "camera 'a' NameColor = \"../a_color.png\"",
          "leaves the dataset folder"}},
        {"NameDepthAbsolute",
         T::LightField,
         set(0, "NameDepth", "/etc/passwd"),
         {"cameras.json", "camera 'a' NameDepth = \"/etc/passwd\"", "expected a relative file"}},
        {"EquirectangularMissingHorRange",
         T::LightField,
         [](Fixture& f) {
             f.cam(0)["Projection"] = "Equirectangular";
             f.cam(0)["Ver_range"] = {-90, 90};
         },
         {"cameras.json", "camera 'a' Hor_range", "missing key"}},
        {"EquirectangularMissingVerRange",
         T::LightField,
         [](Fixture& f) {
             f.cam(1)["Projection"] = "Equirectangular";
             f.cam(1)["Hor_range"] = {-180, 180};
         },
         {"cameras.json", "camera 'b' Ver_range", "missing key"}},
        // Colour and depth files.
        {"ColorFileMissing",
         T::LightField,
         [](Fixture& f) { fs::remove(f.color(0)); },
         {"a_color.png", "camera 'a' colour", "file not found"}},
        {"DepthFileMissing",
         T::LightField,
         [](Fixture& f) { fs::remove(f.depth(1)); },
         {"b_depth16.png", "camera 'b' depth", "file not found"}},
        {"ColorZeroBytes",
         T::LightField,
         [](Fixture& f) { writeText(f.color(0), ""); },
         {"a_color.png", "camera 'a' colour", "empty file"}},
        {"ColorTextNamedPng",
         T::LightField,
         [](Fixture& f) { writeText(f.color(0), "not an image\n"); },
         {"a_color.png", "camera 'a' colour", "cannot read image"}},
        {"DepthTruncatedPng",
         T::LightField,
         [](Fixture& f) { truncateTo(f.depth(0), 0.6); },
         {"a_depth16.png", "camera 'a' depth", "truncated PNG"}},
        {"ColorCorruptPng",
         T::LightField,
         [](Fixture& f) {
             std::string bytes = bytesOf(f.color(0));
             const std::size_t idat = bytes.find("IDAT");
             for (std::size_t i = idat + 6; i < idat + 12; ++i) bytes[i] = char(~bytes[i]);
             writeText(f.color(0), bytes);
         },
         {"a_color.png", "camera 'a' colour", "corrupt PNG (CRC mismatch in chunk IDAT)"}},
        {"DepthTruncatedExr",
         T::LightField,
         [](Fixture& f) {
             f.cam(0)["NameDepth"] = "a_depth.exr";
             writeImage(f.depth(0), kSize, kSize, 1, 2.0f, SampleType::Float);
             truncateTo(f.depth(0), 0.7);
         },
         {"a_depth.exr", "camera 'a' depth", "cannot read image", "end of file"}},
        {"ColorSizeMismatch",
         T::LightField,
         [](Fixture& f) { writeImage(f.color(0), 2 * kSize, kSize, 3, 0.5f, SampleType::Uint8); },
         {"a_color.png", "camera 'a' colour size = 16x8", "declares Resolution 8x8"}},
        {"ColorGiganticHeader",
         T::LightField,
         [](Fixture& f) { writePngHeaderOnly(f.color(0), 16000, 16000); },
         {"a_color.png", "camera 'a' colour size = 16000x16000", "declares Resolution 8x8"}},
        {"DepthFiveChannels",
         T::LightField,
         [](Fixture& f) {
             f.cam(0)["NameDepth"] = "a_depth.exr";
             writeImage(f.depth(0), kSize, kSize, 5, 2.0f, SampleType::Float);
         },
         {"a_depth.exr", "camera 'a' depth channels = 5", "expected 1 (grey)"}},
        {"DepthGreyRgb",
         T::LightField,
         [](Fixture& f) { writeImage(f.depth(0), kSize, kSize, 3, 0.5f, SampleType::Uint16); },
         {"a_depth16.png", "camera 'a' depth channels = 3", "expected 1 (grey) or 2",
          "not a colour image"}},
        {"DepthNamesColorFile",
         T::LightField,
         [](Fixture& f) {
             f.cam(0)["NameDepth"] = "a_color.png";
             f.cam(0)["BitDepthDepth"] = 8;
         },
         {"a_color.png", "camera 'a' depth channels = 3", "not a colour image"}},
        {"DepthGreyAlphaNotOpaque",
         T::LightField,
         [](Fixture& f) {
             Image grey_alpha(kSize, kSize, 2, 1.0f);
             grey_alpha.at(0, 5, 1) = 0.0f;
             writeImageFile(f.depth(1), grey_alpha, SampleType::Uint16);
         },
         {"b_depth16.png", "camera 'b' depth channels = 2", "pixel 0,5 is not opaque"}},
        {"Color16BitDeclared8",
         T::LightField,
         [](Fixture& f) { writeImage(f.color(0), kSize, kSize, 3, 0.5f, SampleType::Uint16); },
         {"a_color.png", "camera 'a' BitDepthColor = 8", "sample value 32768"}},
        {"DepthAboveDeclaredBits",
         T::LightField,
         set(0, "BitDepthDepth", 10),
         {"a_depth16.png", "camera 'a' BitDepthDepth = 10", "sample value 32768"}},
        // The views file and the render options.
        {"ViewNameEscapesOut",
         T::Render,
         [](Fixture& f) { f.views["cameras"][0]["Name"] = "../escaped"; },
         {"views.json", "cameras[0] Name = \"../escaped\"", "without '/'"}},
        {"RadiusNotNumber",
         T::Render,
         noOp,
         {"--radius = wide", "expected auto or a positive"},
         "--radius wide"},
        {"FalloffUnknown",
         T::Render,
         noOp,
         {"--falloff = box", "expected gaussian or linear"},
         "--falloff box"},
        {"RoundingUnknown",
         T::Render,
         noOp,
         {"--rounding = bilinear", "expected nearest"},
         "--rounding bilinear"},
        {"OnlyUnknownView",
         T::Render,
         noOp,
         {"views.json", "--only = nosuch", "no view"},
         "--only view,nosuch"},
        {"InputsUnknownCamera",
         T::Render,
         noOp,
         {"cameras.json", "camera = c", "no camera"},
         "--inputs a,c"},
        {"ZbandNotNumber", T::Render, noOp, {"--zband", "wide"}, "--zband wide"},
        {"ThreadsNegative", T::Render, noOp, {"--threads = -2", "expected 0"}, "--threads -2"},
        {"OutIsFile",
         T::Render,
         [](Fixture& f) { writeText(f.out, "keep me\n"); },
         {"--out", "/out", "exists and is not a folder"}},
        // Evaluation.
        {"EvalGroundTruthViewMissing",
         T::Eval,
         [](Fixture& f) { f.truth["cameras"][0]["Name"] = "other"; },
         {"gt/cameras.json", "camera = view", "no ground truth"}},
        {"EvalResolutionMismatch",
         T::Eval,
         [](Fixture& f) {
             f.truth["cameras"][0]["Resolution"] = {2 * kSize, 2 * kSize};
             writeImage(f.gt / "view_color.png", 2 * kSize, 2 * kSize, 3, 0.5f, SampleType::Uint8);
         },
         {"pred/cameras.json", "camera 'view' Resolution = 8x8", "ground truth has 16x16"}},
        {"EvalImageSizeMismatch",
         T::Eval,
         [](Fixture& f) {
             writeImage(f.gt / "view_color.png", kSize, 2 * kSize, 3, 0.5f, SampleType::Uint8);
         },
         {"gt/view_color.png", "camera 'view' colour size = 8x16", "declares Resolution 8x8"}},
        {"EvalGroundTruthTooFewFrames",
         T::Eval,
         [](Fixture& f) {
             f.predicted["Frames_number"] = 3;
             f.predicted["cameras"][0]["NameColor"] = "view_f%04d.png";
             f.truth["Frames_number"] = 2;
             f.truth["cameras"][0]["NameColor"] = "view_color_%04d.png";
         },
         {"gt/cameras.json", "Frames_number = 2", "the prediction holds 3 frames"}},
    };
}

void PrintTo(const HostileCase& c, std::ostream* os) {
    *os << c.name;
}

std::vector<std::string> commandsOf(const HostileCase& c, const Fixture& f) {
    switch (c.through) {
        case Through::LightField:
            return {f.info(), f.render()};
        case Through::Render:
            return {f.render(c.options)};
        case Through::Eval:
            return {f.eval()};
    }
    return {};
}

// One case after its commands ran: the fixture, what each command printed, and the scratch tree
// before and after.
struct Outcome {
    std::unique_ptr<Fixture> fixture;
    std::vector<std::string> commands;
    std::vector<test::CliResult> results;
    std::map<std::string, std::uintmax_t> before, after;
};

// The commands of every case the test filter selects run once, side by side on all cores,
// before the first case is checked.
const Outcome& outcomeOf(const std::string& name) {
    static const std::map<std::string, Outcome> outcomes = [] {
        std::set<std::string> selected;
        const ::testing::UnitTest& unit = *::testing::UnitTest::GetInstance();
        for (int i = 0; i < unit.total_test_suite_count(); ++i) {
            const ::testing::TestSuite& suite = *unit.GetTestSuite(i);
            if (std::string(suite.name()) != "Catalogue/HostileInput") continue;
            for (int j = 0; j < suite.total_test_count(); ++j) {
                const ::testing::TestInfo& info = *suite.GetTestInfo(j);
                const std::string test = info.name();  // FailsCleanly/<case>
                if (info.should_run()) selected.insert(test.substr(test.find('/') + 1));
            }
        }
        std::map<std::string, Outcome> out;
        std::vector<std::pair<Outcome*, std::size_t>> jobs;  // (case, command)
        for (const HostileCase& c : catalogue()) {
            if (!selected.count(c.name)) continue;
            Outcome& o = out[c.name];
            o.fixture = std::make_unique<Fixture>();
            c.make(*o.fixture);
            o.fixture->writeJson();
            o.commands = commandsOf(c, *o.fixture);
            o.results.resize(o.commands.size());
            o.before = treeOf(o.fixture->scratch.path());
            for (std::size_t k = 0; k < o.commands.size(); ++k) jobs.emplace_back(&o, k);
        }
        std::atomic<std::size_t> next{0};
        std::vector<std::thread> workers(std::max(2u, std::thread::hardware_concurrency()));
        for (auto& worker : workers) {
            worker = std::thread([&] {
                for (std::size_t j = next++; j < jobs.size(); j = next++) {
                    Outcome& o = *jobs[j].first;
                    o.results[jobs[j].second] = runOdibr(o.commands[jobs[j].second]);
                }
            });
        }
        for (auto& worker : workers) worker.join();
        for (auto& [case_name, o] : out) o.after = treeOf(o.fixture->scratch.path());
        return out;
    }();
    return outcomes.at(name);
}

class HostileInput : public ::testing::TestWithParam<HostileCase> {};

TEST_P(HostileInput, FailsCleanly) {
    const HostileCase& c = GetParam();
    const Outcome& o = outcomeOf(c.name);
    for (std::size_t i = 0; i < o.commands.size(); ++i) {
        const std::string& command = o.commands[i];
        const test::CliResult& result = o.results[i];
        EXPECT_EQ(result.exit_code, 2) << command << "\nstderr: " << result.err;
        ASSERT_FALSE(result.err.empty()) << command;
        EXPECT_EQ(result.err.find('\n'), result.err.size() - 1) << command << ": not one line:\n"
                                                                << result.err;
        EXPECT_EQ(result.err.rfind("odibr: error: ", 0), 0u) << command << ": " << result.err;
        const std::string line = result.err.substr(0, result.err.find('\n'));
        RecordProperty(command.substr(0, command.find(' ')), line);
        for (const std::string& part : c.expect) {
            EXPECT_NE(line.find(part), std::string::npos) << "missing '" << part << "' in\n"
                                                          << line;
        }
    }
    EXPECT_EQ(o.after, o.before) << "files were left behind or changed";
}

INSTANTIATE_TEST_SUITE_P(Catalogue, HostileInput, ::testing::ValuesIn(catalogue()),
                         [](const ::testing::TestParamInfo<HostileCase>& info) {
                             return info.param.name;
                         });

// The fixture itself is valid, so each case fails for the one thing it breaks; and the layouts
// the loaders accept on purpose (grey or grey + opaque alpha depth, 10-bit depth in a 16-bit
// file) are read.
TEST(HostileInputFixture, IsValid) {
    Fixture f;
    f.cam(1)["BitDepthDepth"] = 10;
    writeImage(f.depth(1), kSize, kSize, 1, 0.01f, SampleType::Uint16);
    writeImage(f.depth(0), kSize, kSize, 2, 1.0f, SampleType::Uint16);
    f.writeJson();
    const test::CliResult info = runOdibr(f.info());
    EXPECT_EQ(info.exit_code, 0) << info.err;
    const test::CliResult render = runOdibr(f.render());
    ASSERT_EQ(render.exit_code, 0) << render.err;
    EXPECT_TRUE(render.err.empty()) << render.err;
    EXPECT_TRUE(fs::exists(f.out / "view.png"));
    fs::copy_file(f.out / "view_holes.png", f.pred / "view_holes.png");
    const test::CliResult eval = runOdibr(f.eval());
    EXPECT_EQ(eval.exit_code, 0) << eval.err;
    EXPECT_TRUE(fs::exists(f.eval_json));
}

// Equirectangular cameras must declare Hor_range and Ver_range; odibr's own writers (rig,
// extension cameras, render outputs) all go through cameraListText, which writes both.
TEST(HostileInputFixture, WrittenEquirectangularCamerasAreRead) {
    CameraList list;
    list.cameras.emplace_back();
    Camera& pano = list.cameras[0].camera;
    pano.name = "pano";
    pano.projection = Projection::Equirectangular;
    pano.width = 2 * kSize;
    pano.height = kSize;
    pano.depth_near = 0.5;
    pano.depth_far = 10;
    pano.hor_min_deg = -90;
    pano.hor_max_deg = 90;
    pano.ver_min_deg = -45;
    pano.ver_max_deg = 30;
    const std::string text = cameraListText(list);
    const json written = json::parse(text)["cameras"][0];
    EXPECT_EQ(written["Hor_range"], json({-90.0, 90.0}));
    EXPECT_EQ(written["Ver_range"], json({-45.0, 30.0}));
    const Camera read = parseCameraList(text, "pano.json").cameras[0].camera;
    EXPECT_EQ(read.hor_min_deg, -90);
    EXPECT_EQ(read.hor_max_deg, 90);
    EXPECT_EQ(read.ver_min_deg, -45);
    EXPECT_EQ(read.ver_max_deg, 30);
}

}  // namespace
}  // namespace odibr
