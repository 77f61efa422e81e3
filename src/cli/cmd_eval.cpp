// odibr eval PRED_DIR GT_DIR: compares rendered views with ground truth by camera name.

#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "odibr/atomic_file.h"
#include "odibr/error.h"
#include "odibr/film.h"
#include "odibr/image_io.h"
#include "odibr/lightfield.h"
#include "odibr/metrics.h"

namespace odibr::cli {

namespace fs = std::filesystem;

namespace {

struct EvalArgs {
    std::string prediction, ground_truth, json;
};

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

Image sizedAs(const fs::path& file, StoredImage stored, const Camera& camera) {
    if (stored.image.width != camera.width || stored.image.height != camera.height) {
        throw Error(file.string(), "size",
                    std::to_string(stored.image.width) + "x" + std::to_string(stored.image.height),
                    "view '" + camera.name + "' has Resolution " + std::to_string(camera.width) +
                        "x" + std::to_string(camera.height));
    }
    return std::move(stored.image);
}

int runEval(const EvalArgs& args) {
    const fs::path pred_file = cameraFileOf(args.prediction);
    const fs::path gt_file = cameraFileOf(args.ground_truth);
    const CameraList predicted = readCameraList(pred_file);
    const CameraList truth = readCameraList(gt_file);
    std::map<std::string, const CameraEntry*> truth_by_name;
    for (const auto& entry : truth.cameras) truth_by_name[entry.camera.name] = &entry;

    const fs::path pred_dir = pred_file.parent_path(), gt_dir = gt_file.parent_path();
    nlohmann::json views = nlohmann::json::array();
    double sums[3] = {0, 0, 0};
    int counts[3] = {0, 0, 0};
    std::printf("%-28s %9s %11s %9s\n", "view", "psnr", "psnr_valid", "holes %");
    for (const auto& entry : predicted.cameras) {
        const std::string& name = entry.camera.name;
        const auto found = truth_by_name.find(name);
        if (found == truth_by_name.end()) {
            throw Error(gt_file.string(), "camera", name, "no ground truth of that name");
        }
        const fs::path pred_color = colorFileOf(pred_dir, entry);
        const fs::path gt_color = colorFileOf(gt_dir, *found->second);
        const Image prediction = sizedAs(pred_color, readImageFile(pred_color), entry.camera);
        const Image reference = sizedAs(gt_color, readImageFile(gt_color), entry.camera);
        std::vector<std::uint8_t> holes;
        const fs::path hole_file = pred_dir / filmFilesOf(name).holes;
        if (fs::exists(hole_file)) {
            const Image mask = sizedAs(hole_file, readImageFile(hole_file), entry.camera);
            holes.resize(mask.pixelCount());
            for (std::size_t p = 0; p < holes.size(); ++p) {
                holes[p] = mask.pixels[p * mask.channels] > 0.5f;
            }
        }
        double hole_count = 0;
        for (auto h : holes) hole_count += h;
        const double values[3] = {psnr8(prediction, reference), psnr8(prediction, reference, holes),
                                  hole_count / double(prediction.pixelCount())};
        for (int k = 0; k < 3; ++k) {
            if (std::isfinite(values[k])) sums[k] += values[k], ++counts[k];
        }
        std::printf("%-28s %9.3f %11.3f %9.3f\n", name.c_str(), values[0], values[1],
                    100.0 * values[2]);
        views.push_back({{"name", name},
                         {"psnr", number(values[0])},
                         {"psnr_valid", number(values[1])},
                         {"hole_fraction", number(values[2])}});
    }
    const auto mean = [&](int k) { return counts[k] ? sums[k] / counts[k] : std::nan(""); };
    std::printf("%-28s %9.3f %11.3f %9.3f\n", "mean", mean(0), mean(1), 100.0 * mean(2));
    const nlohmann::json report = {
        {"views", views},
        {"mean",
         {{"psnr", number(mean(0))}, {"psnr_valid", number(mean(1))}, {"hole_fraction", number(mean(2))}}}};
    if (!args.json.empty()) writeTextAtomically(args.json, report.dump(1) + "\n");
    return 0;
}

}  // namespace

Subcommand addEval(CLI::App& app) {
    auto* sub = app.add_subcommand("eval", "Compare rendered views with ground truth");
    auto args = std::make_shared<EvalArgs>();
    sub->add_option("PRED_DIR", args->prediction, "Folder written by odibr render")->required();
    sub->add_option("GT_DIR", args->ground_truth, "Ground-truth light field")->required();
    sub->add_option("--json", args->json, "Write the figures as JSON to this file");
    return {sub, [args]() { return runEval(*args); }};
}

}  // namespace odibr::cli
