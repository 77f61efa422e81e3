// odibr eval PRED_DIR GT_DIR: compares rendered views with ground truth by camera name.

#include <array>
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
    std::string prediction, ground_truth, json, out;
    bool heatmap = false, histogram = false;
};

// The figures of one view, in report order.
enum Figure { kPsnr, kPsnrValid, kHoleFraction, kSsim, kWsPsnr, kDepthMedian, kDepthP95, kFigures };
constexpr std::array<const char*, kFigures> kKeys = {
    "psnr", "psnr_valid", "hole_fraction", "ssim", "ws_psnr", "depth_rel_median", "depth_rel_p95"};
using Figures = std::array<double, kFigures>;

nlohmann::json number(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

nlohmann::json figuresJson(const Figures& values) {
    nlohmann::json out = nlohmann::json::object();
    for (int k = 0; k < kFigures; ++k) out[kKeys[k]] = number(values[k]);
    return out;
}

void checkSizeAs(const fs::path& file, const Image& image, const Camera& camera) {
    if (image.width != camera.width || image.height != camera.height) {
        throw Error(file.string(), "size",
                    std::to_string(image.width) + "x" + std::to_string(image.height),
                    "view '" + camera.name + "' has Resolution " + std::to_string(camera.width) +
                        "x" + std::to_string(camera.height));
    }
}

Image sizedAs(const fs::path& file, StoredImage stored, const Camera& camera) {
    checkSizeAs(file, stored.image, camera);
    return std::move(stored.image);
}

// One rendered view and its ground truth.
struct ViewPair {
    Image prediction, reference;
    std::vector<std::uint8_t> holes;  // empty when the view has no hole mask
};

ViewPair loadPair(const fs::path& pred_dir, const CameraEntry& entry, const fs::path& gt_dir,
                  const CameraEntry& truth) {
    ViewPair pair;
    const fs::path pred_color = colorFileOf(pred_dir, entry);
    const fs::path gt_color = colorFileOf(gt_dir, truth);
    // Colour is validated as a light field's (size, channels, bit depth); compared encoded.
    pair.prediction = srgbEncoded(loadColor(pred_color, entry));
    pair.reference = srgbEncoded(loadColor(gt_color, truth));
    const fs::path hole_file = pred_dir / filmFilesOf(entry.camera.name).holes;
    if (fs::exists(hole_file)) {
        const Image mask = sizedAs(
            hole_file, readImageFile(hole_file, "camera '" + entry.camera.name + "' hole mask"),
            entry.camera);
        pair.holes.resize(mask.pixelCount());
        for (std::size_t p = 0; p < pair.holes.size(); ++p) {
            pair.holes[p] = mask.pixels[p * mask.channels] > 0.5f;
        }
    }
    return pair;
}

// Relative depth error where the rendered depth (<Name>_depth.exr) and a ground-truth depth
// both exist; nothing otherwise.
DepthError depthErrorOf(const fs::path& pred_dir, const CameraEntry& entry, const fs::path& gt_dir,
                        const CameraEntry& truth, const std::vector<std::uint8_t>& holes) {
    const fs::path pred_file = pred_dir / filmFilesOf(entry.camera.name).depth;
    const fs::path gt_file = depthFileOf(gt_dir, truth);
    if (!fs::exists(pred_file) || !fs::exists(gt_file)) return {};
    // A rendered depth map is planar for perspective views whatever the view's DepthType.
    CameraEntry rendered = entry;
    rendered.depth_is_distance = false;
    std::size_t invalid = 0;
    const Image predicted = loadDepth(pred_file, rendered, invalid);
    const Image reference = loadDepth(gt_file, truth, invalid);
    checkSizeAs(gt_file, reference, entry.camera);
    return depthError(predicted, reference, holes);
}

Figures figuresOf(const ViewPair& pair, const Camera& camera, const DepthError& depth) {
    double hole_count = 0;
    for (auto h : pair.holes) hole_count += h;
    Figures v;
    v[kPsnr] = psnr8(pair.prediction, pair.reference);
    v[kPsnrValid] = psnr8(pair.prediction, pair.reference, pair.holes);
    v[kHoleFraction] = hole_count / double(pair.prediction.pixelCount());
    v[kSsim] = ssim8(pair.prediction, pair.reference);
    v[kWsPsnr] = wsPsnr8(pair.prediction, pair.reference, camera);
    v[kDepthMedian] = depth.rel_median;
    v[kDepthP95] = depth.rel_p95;
    return v;
}

// A right-aligned table cell; "-" where the figure is undefined.
std::string cell(double v, int width, int precision, double scale = 1.0) {
    char text[64];
    if (std::isfinite(v)) {
        std::snprintf(text, sizeof text, "%*.*f", width, precision, v * scale);
    } else {
        std::snprintf(text, sizeof text, "%*s", width, "-");
    }
    return text;
}

void printRow(const std::string& name, const Figures& v) {
    std::printf("%-28s %s %s %s %s %s %s %s\n", name.c_str(), cell(v[kPsnr], 9, 3).c_str(),
                cell(v[kPsnrValid], 11, 3).c_str(), cell(v[kHoleFraction], 9, 3, 100).c_str(),
                cell(v[kSsim], 7, 4).c_str(), cell(v[kWsPsnr], 9, 3).c_str(),
                cell(v[kDepthMedian], 12, 4, 100).c_str(), cell(v[kDepthP95], 12, 4, 100).c_str());
}

void writePictures(const fs::path& dir, const std::string& name, const ViewPair& pair, bool heatmap,
                   bool histogram) {
    if (heatmap) {
        writeImageFile(dir / (name + "_error.png"),
                       errorHeatmap(pair.prediction, pair.reference, pair.holes),
                       SampleType::Uint8);
    }
    if (histogram) {
        const ErrorHistogram counts = errorHistogram8(pair.prediction, pair.reference, pair.holes);
        writeTextAtomically(dir / (name + "_error_hist.csv"), errorHistogramCsv(counts));
        writeImageFile(dir / (name + "_error_hist.png"), errorHistogramChart(counts),
                       SampleType::Uint8);
    }
}

int runEval(const EvalArgs& args) {
    const fs::path pred_file = cameraFileOf(args.prediction);
    const fs::path gt_file = cameraFileOf(args.ground_truth);
    const CameraList predicted = readCameraList(pred_file);
    const CameraList truth = readCameraList(gt_file);
    std::map<std::string, const CameraEntry*> truth_by_name;
    for (const auto& entry : truth.cameras) truth_by_name[entry.camera.name] = &entry;

    const fs::path pred_dir = pred_file.parent_path(), gt_dir = gt_file.parent_path();
    std::vector<const CameraEntry*> matches;
    for (const auto& entry : predicted.cameras) {
        const auto found = truth_by_name.find(entry.camera.name);
        if (found == truth_by_name.end()) {
            throw Error(gt_file.string(), "camera", entry.camera.name,
                        "no ground truth of that name");
        }
        const Camera &view = entry.camera, &reference = found->second->camera;
        if (view.width != reference.width || view.height != reference.height) {
            throw Error(pred_file.string(), "camera '" + view.name + "' Resolution",
                        std::to_string(view.width) + "x" + std::to_string(view.height),
                        "the ground truth has " + std::to_string(reference.width) + "x" +
                            std::to_string(reference.height));
        }
        matches.push_back(found->second);
    }

    // First every figure: whatever can fail on bad input fails before a file is written.
    nlohmann::json views = nlohmann::json::array();
    Figures sums{}, counts{};
    std::printf("%-28s %9s %11s %9s %7s %9s %12s %12s\n", "view", "psnr", "psnr_valid", "holes %",
                "ssim", "ws_psnr", "depth_med %", "depth_p95 %");
    for (std::size_t i = 0; i < predicted.cameras.size(); ++i) {
        const CameraEntry& entry = predicted.cameras[i];
        const ViewPair pair = loadPair(pred_dir, entry, gt_dir, *matches[i]);
        const DepthError depth = depthErrorOf(pred_dir, entry, gt_dir, *matches[i], pair.holes);
        const Figures values = figuresOf(pair, entry.camera, depth);
        for (int k = 0; k < kFigures; ++k) {
            if (std::isfinite(values[k])) sums[k] += values[k], ++counts[k];
        }
        printRow(entry.camera.name, values);
        std::fflush(stdout);
        nlohmann::json view = figuresJson(values);
        view["name"] = entry.camera.name;
        views.push_back(std::move(view));
    }
    Figures mean;
    for (int k = 0; k < kFigures; ++k) mean[k] = counts[k] ? sums[k] / counts[k] : std::nan("");
    printRow("mean", mean);

    if (args.heatmap || args.histogram) {
        const fs::path dir = args.out.empty() ? pred_dir : fs::path(args.out);
        fs::create_directories(dir);
        for (std::size_t i = 0; i < predicted.cameras.size(); ++i) {
            const CameraEntry& entry = predicted.cameras[i];
            writePictures(dir, entry.camera.name, loadPair(pred_dir, entry, gt_dir, *matches[i]),
                          args.heatmap, args.histogram);
        }
    }
    const nlohmann::json report = {{"views", views}, {"mean", figuresJson(mean)}};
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
    sub->add_flag("--heatmap", args->heatmap,
                  "Write <Name>_error.png: the per-pixel grey error in false colour, holes red");
    sub->add_flag("--histogram", args->histogram,
                  "Write <Name>_error_hist.csv and .png: the grey-level absolute-error histogram");
    sub->add_option("--out", args->out,
                    "Folder for the --heatmap and --histogram files (default PRED_DIR)");
    return {sub, [args]() { return runEval(*args); }};
}

}  // namespace odibr::cli
