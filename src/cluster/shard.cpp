#include "odibr/shard.h"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstdlib>

#include "odibr/error.h"

namespace odibr {

namespace {

bool readInt(const std::string& text, int& value) {
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    return !text.empty() && ec == std::errc() && end == text.data() + text.size();
}

std::string environment(const char* name) {
    const char* value = std::getenv(name);
    return value ? value : "";
}

}  // namespace

Shard parseShard(const std::string& text, const std::string& field) {
    if (text.empty()) return {};
    Shard shard;
    if (text == "auto") {
        const std::string id = environment("SLURM_ARRAY_TASK_ID");
        const std::string count = environment("SLURM_ARRAY_TASK_COUNT");
        const std::string min = environment("SLURM_ARRAY_TASK_MIN");
        int task = 0, first = 0;
        if (id.empty() && count.empty()) {
            throw Error("", field, "auto",
                        "needs a Slurm job array (SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT "
                        "are not set); outside one, name the shard as I/N");
        }
        if (!readInt(id, task) || !readInt(count, shard.count) ||
            (!min.empty() && !readInt(min, first))) {
            throw Error("", field, "auto",
                        "needs SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT as integers; got "
                        "task '" +
                            id + "' of '" + count + "'");
        }
        shard.index = task - first + 1;
        if (shard.count < 1 || shard.index < 1 || shard.index > shard.count) {
            throw Error("", field, "auto",
                        "task " + id + " (first " + std::to_string(first) + ") of " + count +
                            " is not one of the array's tasks; use --array=0-(N-1) or 1-N");
        }
        return shard;
    }
    const auto slash = text.find('/');
    if (slash == std::string::npos || !readInt(text.substr(0, slash), shard.index) ||
        !readInt(text.substr(slash + 1), shard.count) || shard.count < 1 || shard.index < 1 ||
        shard.index > shard.count) {
        throw Error("", field, text, "expected I/N with 1 <= I <= N, or auto");
    }
    return shard;
}

ShardRange shardRange(const Shard& shard, std::size_t items) {
    const auto boundary = [&](int i) {
        return std::size_t(items * std::uint64_t(i) / shard.count);
    };
    return {boundary(shard.index - 1), boundary(shard.index)};
}

Tiling parseTiling(const std::string& text, const std::string& field) {
    if (text.empty()) return {};
    Tiling t;
    const auto x = text.find('x');
    if (x == std::string::npos || !readInt(text.substr(0, x), t.rows) ||
        !readInt(text.substr(x + 1), t.cols) || t.rows < 1 || t.cols < 1 || t.rows > 64 ||
        t.cols > 64) {
        throw Error("", field, text, "expected RxC, rows and columns of tiles from 1 to 64");
    }
    return t;
}

PixelRect tileRect(const Tiling& tiling, int width, int height, int tile) {
    if (tiling.rows > height || tiling.cols > width) {
        throw Error("", "tiles", std::to_string(tiling.rows) + "x" + std::to_string(tiling.cols),
                    "more tiles than the " + std::to_string(width) + "x" + std::to_string(height) +
                        " view has pixels");
    }
    const int r = tile / tiling.cols, c = tile % tiling.cols;
    const auto cut = [](int size, int parts, int i) { return int(std::int64_t(size) * i / parts); };
    return {cut(width, tiling.cols, c), cut(height, tiling.rows, r), cut(width, tiling.cols, c + 1),
            cut(height, tiling.rows, r + 1)};
}

int launchedRanks() {
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"}) {
        if (const char* value = std::getenv(name)) return std::max(1, std::atoi(value));
    }
    return 1;
}

}  // namespace odibr
