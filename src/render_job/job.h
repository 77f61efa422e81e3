#pragma once
// A planned render job (render_job.h): its parts, what each renders, and the definition the job
// file holds. A merge reads everything it needs back from that file.

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "odibr/inpaint.h"
#include "odibr/render_job.h"
#include "render/view_output.h"

namespace odibr {

constexpr const char* kRenderJobFile = "render-job.json";
constexpr const char* kPartsFolder = "parts";

struct PartId {
    std::size_t frame = 0;  // from 0, into the job's frames
    std::size_t view = 0;
    int tile = 0;
};

struct PlannedRenderJob {
    std::vector<CameraEntry> views;  // as given, unmoved
    FrameRange frames;               // count 0: a still render
    Tiling tiles;
    std::vector<Pose> poses;  // one per frame, or none
    OutputLayout layout;
    std::string cameras_json;  // the output's cameras.json, as one process writes it
    Inpaint inpaint = Inpaint::None;
    nlohmann::json definition;

    [[nodiscard]] std::size_t frameCount() const { return frames.count > 0 ? frames.count : 1; }
    [[nodiscard]] std::size_t partCount() const;
    [[nodiscard]] PartId part(std::size_t index) const;
    // "<Name>", "<Name>_f0003", "<Name>_r0c1", "<Name>_f0003_r0c1".
    [[nodiscard]] std::string partName(std::size_t index) const;
    [[nodiscard]] std::filesystem::path partFile(const std::filesystem::path& dir,
                                                 std::size_t index) const;
    // Beside each part, what rendering it took: {"seconds", "radius"} (the frame's disk radius).
    [[nodiscard]] std::filesystem::path partReportFile(const std::filesystem::path& dir,
                                                       std::size_t index) const;
    // The views of frame k of the job, moved by its pose.
    [[nodiscard]] std::vector<Camera> viewsOfFrame(std::size_t frame) const;
};

// The job a request describes; reads the inputs' cameras.json, no image. Throws odibr::Error
// on bad input, naming the option.
[[nodiscard]] PlannedRenderJob planRenderJob(const RenderJob& job, const RenderOptions& options);

// The job file into DIR, or a check that the one there describes the same job.
void claimRenderJob(const std::filesystem::path& dir, const PlannedRenderJob& job);

// The job of DIR's job file.
[[nodiscard]] PlannedRenderJob readRenderJob(const std::filesystem::path& dir);

}  // namespace odibr
