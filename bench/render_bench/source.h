#pragma once
// Where a run's light field and ground truth come from: a folder, or a synthetic scene and
// rig rendered in memory.

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "odibr/lightfield.h"
#include "odibr/rig.h"

namespace odibr::bench {

struct SourceArgs {
    std::string light_field, gt;
    std::string scene;  // synthetic when set
    std::string rig = "icosphere:2:0.4";
    int res = 512, view_res = 1024, samples = 1;
    double fov = 110, view_fov = 90;
    std::string views = "centre";  // synthetic truth: centre (four directions) | front
    std::string label;

    void addTo(CLI::App& app);
    void addSynthTo(CLI::App& app);
    // The options that name this source to a child run.
    [[nodiscard]] std::vector<std::string> argv() const;
};

// $ODIBR_BENCH_LIGHTFIELD, else the shared classroom, else the sample.
[[nodiscard]] std::filesystem::path defaultLightField();

struct Loaded {
    std::shared_ptr<const LightField> light_field;
    std::shared_ptr<const LightField> truth;  // ground-truth views; none when there are none
    std::vector<Camera> views;
    double load_seconds = 0;   // inputs (synthetic: rendering them)
    double truth_seconds = 0;  // ground truth (not part of any setup)
    std::string description, label;
    std::string input_resolution;

    // Each view's truth, or null.
    [[nodiscard]] std::vector<const View*> truths() const;
};

[[nodiscard]] Loaded loadSource(const SourceArgs& args);

// A square perspective camera.
[[nodiscard]] CameraSettings perspective(int res, double fov);

}  // namespace odibr::bench
