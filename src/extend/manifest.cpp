#include "manifest.h"

#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "odibr/atomic_file.h"
#include "odibr/error.h"
#include "odibr/film.h"

namespace odibr {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kFormat = "odibr extend progress 1";
constexpr const char* kPrefix = "extend-done";

bool isManifestName(const std::string& name) {
    return name.rfind(kPrefix, 0) == 0 && name.size() > 5 &&
           name.compare(name.size() - 5, 5, ".json") == 0;
}

std::set<std::string> readManifest(const fs::path& file, const std::string& fingerprint) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Error(file.string(), "", "", "cannot read progress file");
    json root;
    try {
        root = json::parse(std::string(std::istreambuf_iterator<char>(in), {}));
    } catch (const json::exception&) {
        throw Error(file.string(), "", "", "malformed progress file");
    }
    if (!root.is_object() || root.value("format", "") != kFormat || !root.contains("done") ||
        !root.at("done").is_array()) {
        throw Error(file.string(), "format", "", "not a progress file of odibr extend");
    }
    const std::string job = root.value("job", "");
    if (job != fingerprint) {
        throw Error(file.string(), "job", job,
                    "progress of a different extension job; use another output folder");
    }
    std::set<std::string> done;
    for (const json& name : root.at("done")) {
        if (!name.is_string())
            throw Error(file.string(), "done", name.dump(), "expected view names");
        done.insert(name.get<std::string>());
    }
    return done;
}

bool filesPresent(const fs::path& dir, const std::string& name) {
    const FilmFiles files = filmFilesOf(name);
    return fs::is_regular_file(dir / files.color) && fs::is_regular_file(dir / files.depth) &&
           fs::is_regular_file(dir / files.holes);
}

}  // namespace

std::string manifestName(const Shard& shard) {
    if (shard.whole()) return std::string(kPrefix) + ".json";
    return std::string(kPrefix) + "-shard-" + std::to_string(shard.index) + "-of-" +
           std::to_string(shard.count) + ".json";
}

std::set<std::string> finishedViews(const fs::path& dir, const std::string& fingerprint,
                                    const std::vector<CameraEntry>& cameras) {
    std::set<std::string> recorded;
    if (!fs::is_directory(dir)) return recorded;
    for (const auto& item : fs::directory_iterator(dir)) {
        const std::string name = item.path().filename().string();
        if (!item.is_regular_file() || !isManifestName(name)) continue;
        const std::set<std::string> done = readManifest(item.path(), fingerprint);
        recorded.insert(done.begin(), done.end());
    }
    std::set<std::string> finished;
    for (const CameraEntry& entry : cameras) {
        const std::string& name = entry.camera.name;
        if (recorded.count(name) && filesPresent(dir, name)) finished.insert(name);
    }
    return finished;
}

Manifest::Manifest(fs::path dir, std::string fingerprint, const Shard& shard)
    : m_file(dir / manifestName(shard)), m_fingerprint(std::move(fingerprint)) {
    if (fs::exists(m_file)) m_done = readManifest(m_file, m_fingerprint);
}

void Manifest::record(const std::string& name) {
    m_done.insert(name);
    write();
}

void Manifest::write() const {
    const json root = {{"format", kFormat}, {"job", m_fingerprint}, {"done", m_done}};
    writeTextAtomically(m_file, root.dump(0) + "\n");
}

void removeStaleTemporaries(const fs::path& dir, const std::vector<std::string>& views,
                            const std::string& manifest_name) {
    std::set<std::string> stems = {fs::path(manifest_name).stem().string()};
    for (const std::string& view : views) {
        const FilmFiles files = filmFilesOf(view);
        for (const std::string* f : {&files.color, &files.depth, &files.holes}) {
            stems.insert(fs::path(*f).stem().string());
        }
    }
    removeTemporariesOf(dir, stems);
}

}  // namespace odibr
