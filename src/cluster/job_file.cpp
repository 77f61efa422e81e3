#include "job_file.h"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

#include "odibr/atomic_file.h"
#include "odibr/error.h"
#include "odibr/lightfield.h"

namespace odibr {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The first key (dotted path) where two definitions differ.
std::string firstDifference(const json& a, const json& b, const std::string& path) {
    if (a.is_object() && b.is_object()) {
        // Settings before the camera lists they produce, which differ whenever they do.
        std::vector<std::string> keys;
        for (const auto& item : a.items()) keys.push_back(item.key());
        std::stable_partition(keys.begin(), keys.end(),
                              [](const std::string& k) { return k != "cameras"; });
        for (const std::string& key : keys) {
            const json& value = a.at(key);
            const std::string where = path.empty() ? key : path + "." + key;
            if (!b.contains(key)) return where;
            if (value != b.at(key)) return firstDifference(value, b.at(key), where);
        }
        for (const auto& [key, value] : b.items()) {
            if (!a.contains(key)) return path.empty() ? key : path + "." + key;
        }
    }
    return path;
}

std::string shortDump(const json& value) {
    const std::string text = value.dump();
    return text.size() > 60 ? text.substr(0, 57) + "..." : text;
}

std::string readWhole(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Error(file.string(), "", "", "cannot read file");
    return std::string(std::istreambuf_iterator<char>(in), {});
}

json parsed(const fs::path& file, const JobKind& kind) {
    try {
        return json::parse(readWhole(file));
    } catch (const json::exception&) {
        throw Error(file.string(), "", "",
                    std::string("not a job file of odibr ") + kind.command + " (malformed JSON)");
    }
}

}  // namespace

std::string fnv1a(const std::string& text) {
    std::uint64_t hash = 14695981039346656037ull;
    for (const char c : text) {
        hash ^= std::uint8_t(c);
        hash *= 1099511628211ull;
    }
    char out[17];
    std::snprintf(out, sizeof out, "%016" PRIx64, hash);
    return out;
}

namespace {

// The size of a file, "-" when it cannot be read. Not its modification time: the nodes of a
// cluster job may each read their own copy of the inputs.
std::string fileStamp(const fs::path& file) {
    std::error_code error;
    const auto size = fs::file_size(file, error);
    return error ? "-" : std::to_string(size);
}

}  // namespace

nlohmann::json inputRecord(const CameraList& inputs, const fs::path& dir) {
    std::string files;
    const std::size_t frames = std::size_t(std::max(inputs.frames, 1));
    for (const CameraEntry& entry : inputs.cameras) {
        for (std::size_t k = 0; k < frames; ++k) {
            files += fileStamp(colorFileOf(dir, entry, k)) + " " +
                     fileStamp(depthFileOf(dir, entry, k)) + "\n";
        }
    }
    return {{"content_name", inputs.content_name},
            {"cameras", inputs.cameras.size()},
            {"fingerprint", fnv1a(cameraListText(inputs))},
            {"files", fnv1a(files)}};
}

void claimJobFile(const fs::path& file, const json& definition, const JobKind& kind) {
    if (!fs::exists(file)) {
        writeTextAtomically(file, definition.dump(1) + "\n");
        return;
    }
    const json stored = parsed(file, kind);
    if (stored == definition) return;
    const std::string key = firstDifference(definition, stored, "");
    json::json_pointer pointer;
    std::string where = key;
    for (std::size_t dot; (dot = where.find('.')) != std::string::npos;
         where = where.substr(dot + 1)) {
        pointer /= where.substr(0, dot);
    }
    pointer /= where;
    const std::string value = stored.contains(pointer) ? shortDump(stored.at(pointer)) : "";
    throw Error(file.string(), key, value,
                std::string("the folder holds a different ") + kind.name +
                    "; use another output folder, or the job's own settings");
}

json readJobFile(const fs::path& file, const JobKind& kind) {
    if (!fs::exists(file)) {
        throw Error(file.string(), "", "", std::string("no ") + kind.name + " in this folder");
    }
    json definition = parsed(file, kind);
    if (!definition.is_object() || definition.value("format", "") != kind.format) {
        throw Error(file.string(), "format", "",
                    std::string("not a job file of odibr ") + kind.command);
    }
    return definition;
}

}  // namespace odibr
