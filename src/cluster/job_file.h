#pragma once
// The job file of a resumable, shardable job: every setting that shapes the job's output as
// one JSON definition, written once into the job's folder. A later run, or another shard, with
// a different definition is refused, so that one folder never mixes the output of two jobs.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "odibr/camera_json.h"

namespace odibr {

// 16 hex digits of the 64-bit FNV-1a hash of `text`.
[[nodiscard]] std::string fnv1a(const std::string& text);

// A job's record of its inputs in folder `dir`: their content name, camera count and a
// fingerprint of their camera list and of the size of every colour and depth file (all
// frames), so that a rerun on other or regenerated inputs is refused.
[[nodiscard]] nlohmann::json inputRecord(const CameraList& inputs,
                                         const std::filesystem::path& dir);

// What kind of job a file holds: its "format" value and, for messages, the command that runs
// it ("extend") and what the job is called ("extension job").
struct JobKind {
    const char* format;
    const char* command;
    const char* name;
};

// Writes `definition` to `file` or checks that the file there holds the same; throws
// odibr::Error naming the first setting that differs and its value in the file.
void claimJobFile(const std::filesystem::path& file, const nlohmann::json& definition,
                  const JobKind& kind);

// The definition in `file`, which must be a job file of that kind.
[[nodiscard]] nlohmann::json readJobFile(const std::filesystem::path& file, const JobKind& kind);

}  // namespace odibr
