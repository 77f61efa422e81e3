// Rendering a light field with Blender: the job Blender runs, its messages, and the files made
// from what it rendered.

#include "odibr/blender_capture.h"

#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "child_process.h"
#include "odibr/atomic_file.h"
#include "odibr/camera_json.h"
#include "odibr/error.h"
#include "odibr/image_io.h"
#include "odibr/lightfield.h"

namespace odibr {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The Z pass of a ray that meets nothing (Cycles writes 1e10 there).
constexpr float kBackgroundZ = 1e9f;
constexpr const char* kSettingsFile = "blender_capture.json";

// One set of views in its own folder: the rig in OUT, the gt views in OUT/gt.
struct ViewSet {
    fs::path dir;
    std::string label;  // "" for the rig, "gt/" for the gt views
    CameraList list;
};

struct Item {
    const ViewSet* set;
    std::size_t camera;
    std::size_t frame;
    [[nodiscard]] const CameraEntry& entry() const { return set->list.cameras[camera]; }
    [[nodiscard]] std::string name() const { return set->label + entry().camera.name; }
};

ViewSet viewSetOf(const BlenderCaptureOptions& o, const std::vector<Camera>& cameras,
                  const fs::path& dir, const std::string& label, const std::string& content) {
    ViewSet set{dir, label, {}};
    set.list.content_name = content;
    set.list.frames = o.frames;
    const std::string pattern = o.frames > 1 ? "_%04d" : "";
    const std::string colour_extension = o.color == CaptureColor::Exr ? ".exr" : ".png";
    for (const Camera& camera : cameras) {
        checkCameraFileName(dir, camera.name);
        (void)blenderCameraOf(camera);  // refuses what Blender cannot render before any work
        CameraEntry entry;
        entry.camera = camera;
        entry.color_file = camera.name + "_color" + pattern + colour_extension;
        entry.depth_file = camera.name + "_depth" + pattern + ".exr";
        if (o.color == CaptureColor::Png16) entry.bit_depth_color = 16;
        entry.depth_is_distance = camera.projection == Projection::Equirectangular;
        set.list.cameras.push_back(entry);
    }
    return set;
}

// The stems of a set's colour and depth files (atomic_file.h names their temporaries by them).
std::set<std::string> stemsOf(const ViewSet& set) {
    std::set<std::string> stems;
    for (const CameraEntry& entry : set.list.cameras) {
        for (std::size_t k = 0; k < std::size_t(set.list.frames); ++k) {
            stems.insert(colorFileOf(set.dir, entry, k).stem().string());
            stems.insert(depthFileOf(set.dir, entry, k).stem().string());
        }
    }
    return stems;
}

bool finished(const Item& item) {
    std::error_code ec;
    return fs::exists(colorFileOf(item.set->dir, item.entry(), item.frame), ec) &&
           fs::exists(depthFileOf(item.set->dir, item.entry(), item.frame), ec);
}

// What the files of a capture depend on. A folder keeps it, so that a rerun with other settings
// is refused instead of mixing two captures.
json settingsJson(const BlenderCaptureOptions& o, const std::vector<ViewSet>& sets) {
    json cameras = json::object();
    for (const ViewSet& set : sets)
        cameras[set.label.empty() ? "rig" : "gt"] = cameraListText(set.list);
    return {{"scene", fs::absolute(o.scene).lexically_normal().string()},
            {"samples", o.samples},
            {"seed", o.seed},
            {"frame_start", o.frame_start},
            {"frames", o.frames},
            {"color", o.color == CaptureColor::Exr ? "exr" : "png"},
            {"background_depth", o.background_depth},
            {"cameras", cameras}};
}

// Refuses a folder whose capture was made with other settings; whether it holds one at all.
bool holdsSameCapture(const fs::path& out, const json& settings) {
    const fs::path file = out / kSettingsFile;
    std::ifstream in(file);
    if (!in) return false;
    json held;
    try {
        held = json::parse(in);
    } catch (const json::exception& e) {
        throw Error(file.string(), "", "", std::string("not a capture's settings: ") + e.what());
    }
    const auto brief = [](const json& value) {
        const std::string text = value.dump();
        return text.size() > 40 ? std::string("other cameras") : text;
    };
    for (const auto& [key, value] : settings.items()) {
        if (!held.contains(key) || held[key] != value) {
            const std::string was = held.contains(key) ? brief(held[key]) : "none";
            throw Error(file.string(), key, brief(value),
                        "the folder holds a capture made with " + was +
                            "; give another out or remove the folder");
        }
    }
    return true;
}

// The channel of Blender's multilayer EXR named "<layer>.<suffix>" ("ViewLayer.Combined.R").
int channelOf(const StoredImage& stored, const std::string& suffix, const fs::path& file) {
    const int channel = channelEndingWith(stored, suffix);
    if (channel < 0) throw Error(file.string(), "channel", suffix, "Blender's render lacks it");
    return channel;
}

// Colour and depth of a camera from Blender's multilayer EXR.
void writeViewFiles(const fs::path& raw, const Item& item, const BlenderCaptureOptions& o,
                    double metres_per_unit) {
    const StoredImage stored = readImageFile(raw, "Blender's render");
    const Image& in = stored.image;
    const Camera& camera = item.entry().camera;
    if (in.width != camera.width || in.height != camera.height) {
        throw Error(raw.string(), "size",
                    std::to_string(in.width) + "x" + std::to_string(in.height),
                    "expected the camera's " + std::to_string(camera.width) + "x" +
                        std::to_string(camera.height));
    }
    const int rgb[3] = {channelOf(stored, "Combined.R", raw), channelOf(stored, "Combined.G", raw),
                        channelOf(stored, "Combined.B", raw)};
    const int z = channelOf(stored, "Depth.Z", raw);
    Image colour(in.width, in.height, 3), depth(in.width, in.height, 1);
    for (int y = 0; y < in.height; ++y) {
        for (int x = 0; x < in.width; ++x) {
            const std::size_t p = std::size_t(y) * std::size_t(in.width) + std::size_t(x);
            const float* sample = &in.pixels[p * std::size_t(in.channels)];
            for (int c = 0; c < 3; ++c) colour.pixels[p * 3 + std::size_t(c)] = sample[rgb[c]];
            float d = sample[z];
            if (d < kBackgroundZ) {
                d = float(d * metres_per_unit);
            } else {
                // A sphere of radius D around the camera: planar z = D · cos(angle to the axis).
                const Vec2d px(x + 0.5, y + 0.5);
                d = o.background_depth <= 0 ? 0.0f
                    : camera.projection == Projection::Perspective
                        ? float(o.background_depth / camera.directionCamera(px).norm())
                        : float(o.background_depth);
            }
            depth.pixels[p] = d;
        }
    }
    const fs::path colour_file = colorFileOf(item.set->dir, item.entry(), item.frame);
    if (o.color == CaptureColor::Exr) {
        writeImageFile(colour_file, colour, SampleType::Float);
    } else {
        writeImageFile(colour_file, srgbEncoded(colour), SampleType::Uint16);
    }
    // Depth last: a camera counts as finished once both exist.
    writeImageFile(depthFileOf(item.set->dir, item.entry(), item.frame), depth, SampleType::Float);
    std::error_code ec;
    fs::remove(raw, ec);
}

// The observed depth range and invalid pixels of a finished set, put into its camera file.
void writeCameraFile(ViewSet& set) {
    double near = std::numeric_limits<double>::infinity(), far = 0;
    for (CameraEntry& entry : set.list.cameras) {
        for (std::size_t k = 0; k < std::size_t(set.list.frames); ++k) {
            const fs::path file = depthFileOf(set.dir, entry, k);
            for (const float d : readImageFile(file, "depth").image.pixels) {
                if (d > 0) {
                    near = std::min(near, double(d));
                    far = std::max(far, double(d));
                } else {
                    entry.has_invalid_depth = true;
                }
            }
        }
    }
    if (!(far > 0)) {
        throw Error(set.dir.string(), "scene", "", "no camera sees anything of the scene");
    }
    if (!(near < far)) far = near * (1 + 1e-6);  // the MPEG format needs near < far
    for (CameraEntry& entry : set.list.cameras) {
        entry.camera.depth_near = near;
        entry.camera.depth_far = far;
    }
    writeCameraList(set.dir / "cameras.json", set.list);
}

struct BlenderMessage {
    std::string event;
    json fields;
};

// "ODIBR {json}" lines are the script's messages; other lines are Blender's log.
std::optional<BlenderMessage> messageOf(const std::string& line) {
    static const std::string kPrefix = "ODIBR ";
    if (line.rfind(kPrefix, 0) != 0) return std::nullopt;
    json j = json::parse(line.substr(kPrefix.size()), nullptr, false);
    if (j.is_discarded() || !j.contains("event")) return std::nullopt;
    return BlenderMessage{j["event"].get<std::string>(), j};
}

// The files of one Blender run in OUT/.blender: its job, its log and a render per item.
struct BlenderJobFiles {
    fs::path job, log;
    std::vector<fs::path> renders;
};

BlenderJobFiles writeBlenderJob(const BlenderCaptureOptions& o,
                                const std::vector<const Item*>& todo) {
    const fs::path work = o.out / ".blender";
    fs::create_directories(work);
    // Named for this process, as the temporaries of atomic writes are: shards share the folder.
    const fs::path job = temporaryFor(work / "job.json");
    BlenderJobFiles files{job, fs::path(job).replace_extension(".log"), {}};
    json items = json::array();
    for (const Item* item : todo) {
        files.renders.push_back(work / ((item->set->label.empty() ? "rig-" : "gt-") +
                                        item->entry().camera.name + "-" +
                                        std::to_string(item->frame) + ".exr"));
        items.push_back({{"frame", o.frame_start + int(item->frame)},
                         {"output", fs::absolute(files.renders.back()).string()},
                         {"camera", json::parse(blenderCameraJson(item->entry().camera))}});
    }
    writeTextAtomically(files.job, json{{"scene", fs::absolute(o.scene).string()},
                                        {"samples", o.samples},
                                        {"seed", o.seed},
                                        {"items", items}}
                                       .dump());
    return files;
}

struct BlenderOutcome {
    std::optional<BlenderMessage> error;  // what the script refused
    int status = 0;                       // Blender's exit status
};

// Runs Blender on the job; each camera it reports rendered becomes its files at once (after
// `first_finished`, called once), counted in `stats`. Blender's own output goes to the log.
BlenderOutcome runBlender(const fs::path& blender, const fs::path& script,
                          const BlenderCaptureOptions& o, const BlenderJobFiles& job,
                          const std::vector<const Item*>& todo,
                          const std::function<void()>& first_finished,
                          const std::function<void(const CaptureProgress&)>& progress,
                          BlenderCaptureStats& stats) {
    std::vector<std::string> arguments = {"-b", "--factory-startup"};
    if (o.threads > 0) arguments.insert(arguments.end(), {"-t", std::to_string(o.threads)});
    arguments.insert(arguments.end(), {"--python-exit-code", "3", "--python", script.string(), "--",
                                       job.job.string()});
    std::ofstream log(job.log);
    BlenderOutcome outcome;
    double metres_per_unit = 1;
    ChildProcess child(blender, arguments);
    while (const auto line = child.nextLine()) {
        const auto message = messageOf(*line);
        if (!message) {
            log << *line << '\n';
        } else if (message->event == "ready") {
            stats.blender_version = message->fields.value("blender", "");
            metres_per_unit = message->fields.value("metres_per_unit", 1.0);
        } else if (message->event == "error") {
            outcome.error = message;
        } else if (message->event == "rendered") {
            const std::size_t index = message->fields.value("item", std::size_t(0));
            if (index >= todo.size()) continue;
            if (stats.rendered == 0) first_finished();
            writeViewFiles(job.renders[index], *todo[index], o, metres_per_unit);
            const double seconds = message->fields.value("seconds", 0.0);
            ++stats.rendered;
            stats.blender_seconds += seconds;
            if (progress) {
                const double mean = stats.blender_seconds / double(stats.rendered);
                progress({todo[index]->name(), todo[index]->frame, stats.rendered, todo.size(),
                          seconds, mean * double(todo.size() - stats.rendered)});
            }
        }
    }
    outcome.status = child.wait();
    return outcome;
}

}  // namespace

fs::path installedBlenderScript() {
    // Installed: share/odibr/blender beside the library's lib folder.
    Dl_info info{};
    if (::dladdr(reinterpret_cast<void*>(&installedBlenderScript), &info) && info.dli_fname) {
        const fs::path installed = fs::path(info.dli_fname).parent_path() / ODIBR_LIB_TO_DATA /
                                   "odibr" / "blender" / "odibr_blender.py";
        std::error_code ec;
        if (fs::exists(installed, ec)) return installed.lexically_normal();
    }
    return ODIBR_BLENDER_SCRIPT_SOURCE;
}

// Blender and odibr's script for it, once the options are known to be sound.
struct BlenderPrograms {
    fs::path blender, script;
};

BlenderPrograms checkedPrograms(const BlenderCaptureOptions& o) {
    if (o.samples < 1) throw Error("", "samples", std::to_string(o.samples), "expected >= 1");
    if (o.frames < 1) throw Error("", "frames", std::to_string(o.frames), "expected >= 1");
    if (o.threads < 0) throw Error("", "threads", std::to_string(o.threads), "expected >= 0");
    if (o.background_depth < 0 || !std::isfinite(o.background_depth)) {
        throw Error("", "background_depth", std::to_string(o.background_depth),
                    "expected 0 (invalid) or a distance in metres");
    }
    if (o.rig.empty()) throw Error("", "rig", "0 cameras", "expected at least one camera");
    std::error_code ec;
    if (!fs::is_regular_file(o.scene, ec)) {
        throw Error(o.scene.string(), "scene", "",
                    fs::exists(o.scene, ec) ? "not a regular file" : "file not found");
    }
    const auto blender = findProgram(o.blender);
    if (!blender) {
        throw Error("", "blender", o.blender,
                    "not found on PATH: install Blender (Debian: apt-get install blender) or "
                    "name the program");
    }
    const fs::path script = o.script.empty() ? installedBlenderScript() : o.script;
    if (!fs::is_regular_file(script, ec)) {
        throw Error(script.string(), "script", "", "Blender's side of odibr is missing");
    }
    return {*blender, script};
}

BlenderCaptureStats captureWithBlender(
    const BlenderCaptureOptions& o, const std::function<void(const CaptureProgress&)>& progress) {
    const auto start = std::chrono::steady_clock::now();
    // Everything that can fail on bad input is checked before anything is written.
    const BlenderPrograms programs = checkedPrograms(o);
    std::error_code ec;
    std::vector<ViewSet> sets;
    sets.push_back(viewSetOf(o, o.rig, o.out, "", "odibr blender " + o.scene.stem().string()));
    if (!o.gt.empty()) {
        sets.push_back(viewSetOf(o, o.gt, o.out / "gt", "gt/",
                                 "odibr blender " + o.scene.stem().string() + " ground truth"));
    }
    std::vector<Item> all;
    for (std::size_t k = 0; k < std::size_t(o.frames); ++k) {
        for (const ViewSet& set : sets) {
            for (std::size_t i = 0; i < set.list.cameras.size(); ++i) all.push_back({&set, i, k});
        }
    }
    const ShardRange share = shardRange(o.shard, all.size());

    const json settings = settingsJson(o, sets);
    // Written with the first camera finished, so that a run that fails first leaves nothing.
    bool settings_written = holdsSameCapture(o.out, settings);
    BlenderCaptureStats stats;
    stats.items = share.last - share.first;
    std::vector<const Item*> todo;
    for (std::size_t i = share.first; i < share.last; ++i) {
        if (finished(all[i])) {
            ++stats.skipped;
        } else {
            todo.push_back(&all[i]);
        }
    }

    if (!todo.empty()) {
        const bool fresh = !fs::exists(o.out, ec);
        for (const ViewSet& set : sets) fs::create_directories(set.dir);
        const BlenderJobFiles job = writeBlenderJob(o, todo);
        const BlenderOutcome outcome = runBlender(
            programs.blender, programs.script, o, job, todo,
            [&] {
                // The folder is a capture from its first finished camera on, not before.
                if (!settings_written) {
                    writeTextAtomically(o.out / kSettingsFile, settings.dump(1) + "\n");
                    settings_written = true;
                }
            },
            progress, stats);
        fs::remove(job.job, ec);
        if (outcome.error) fs::remove(job.log, ec);  // the message says it all
        // A refused start leaves nothing (other shards may have started in the same folder); a
        // failed one keeps Blender's log.
        if (outcome.error && stats.rendered == 0 && fresh && o.shard.whole()) {
            fs::remove_all(o.out, ec);
        }
        if (outcome.error) {
            const json& f = outcome.error->fields;
            const std::string field = f.value("field", "");
            throw Error(field == "scene" ? o.scene.string() : "", field,
                        field == "scene" ? "" : f.value("value", ""), f.value("reason", ""));
        }
        if (outcome.status != 0 || stats.rendered < todo.size()) {
            throw Error(job.log.string(), "blender",
                        "exit status " + std::to_string(outcome.status),
                        "Blender stopped after " + std::to_string(stats.rendered) + " of " +
                            std::to_string(todo.size()) + " cameras; its output is in the log");
        }
        fs::remove(job.log, ec);
        fs::remove(job.log.parent_path(), ec);  // only when no other share still works in it
    }

    stats.complete = std::all_of(all.begin(), all.end(), finished);
    if (stats.complete) {
        // What killed runs left behind (their job, log and partial renders, the temporaries of
        // files they were writing): nothing is left to render, so no share still needs it.
        fs::remove_all(o.out / ".blender", ec);
        for (const ViewSet& set : sets) removeTemporariesOf(set.dir, stemsOf(set));
        for (ViewSet& set : sets) writeCameraFile(set);
        stats.depth_near = sets.front().list.cameras.front().camera.depth_near;
        stats.depth_far = sets.front().list.cameras.front().camera.depth_far;
    }
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return stats;
}

}  // namespace odibr
