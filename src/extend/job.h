#pragma once
// An extension job: the planned cameras and every setting that shapes their pixels. Written
// once to DIR/extend-job.json; a later run (or another shard) with other settings is refused,
// so that one folder never mixes views of two jobs.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "odibr/extend.h"
#include "odibr/lightfield.h"

namespace odibr {

constexpr const char* kJobFile = "extend-job.json";

struct ExtendJob {
    std::vector<CameraEntry> cameras;
    std::string content_name;   // of the extended light field
    nlohmann::json definition;  // the job file's content
    std::string fingerprint;    // names the job in its progress files
    Covering covering;          // empty when read back from a job file
    RadiusChoice radius;
    Vec3d centre = Vec3d::Zero();
};

// Plans the job for the inputs: the covering, its cameras and the disk radius (auto: chosen for
// every camera of the job, so that every shard renders with the same one).
[[nodiscard]] ExtendJob planJob(const ExtendOptions& options, const LightField& inputs);

// Writes the job file into DIR, or checks that the one there describes the same job; throws
// odibr::Error naming the first setting that differs.
void claimJobFile(const std::filesystem::path& dir, const ExtendJob& job);

// The job of an earlier run in DIR (cameras, content name, fingerprint).
[[nodiscard]] ExtendJob readJobFile(const std::filesystem::path& dir);

// The extended light field's camera list.
[[nodiscard]] CameraList extendedCameraList(const ExtendJob& job);

}  // namespace odibr
