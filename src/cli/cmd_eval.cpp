// odibr eval PRED_DIR GT_DIR: compares rendered views with ground truth by camera name, a video
// frame by frame.

#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "odibr/atomic_file.h"
#include "odibr/error.h"
#include "odibr/evaluate.h"
#include "odibr/film.h"
#include "odibr/image_io.h"
#include "odibr/lightfield.h"
#include "odibr/metrics.h"
#include "options.h"

namespace odibr::cli {

namespace fs = std::filesystem;

namespace {

struct EvalArgs {
    std::string prediction, ground_truth, json, out, frames;
    bool heatmap = false, histogram = false, edge_mask = false;
};

nlohmann::json number(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

// The edge-band figures are left out where the truth has no depth to find the band in.
nlohmann::json figuresJson(const ViewFigures& values, bool with_edge_band) {
    nlohmann::json out = nlohmann::json::object();
    for (const FigureKey& figure : kFigureKeys) {
        const bool edge_figure =
            figure.member == &ViewFigures::psnr_edge || figure.member == &ViewFigures::psnr_smooth;
        if (!edge_figure || with_edge_band) out[figure.key] = number(values.*figure.member);
    }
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

// One frame of one view: the prediction's frame and the ground truth's frame it shows.
struct Frame {
    std::size_t predicted = 0, truth = 0;
};

// The name of the files a render writes beside a view's colour: <Name>_f<k> for frame k of an
// image sequence (render --frames), <Name> otherwise.
std::string filmNameOf(const CameraEntry& entry, std::size_t frame) {
    const bool sequence = frameFileName(entry.color_file, 0) != entry.color_file;
    return entry.camera.name + (sequence ? frameFileName(kFilmFramePattern, frame) : "");
}

// One rendered view and its ground truth; no holes when the view has no hole mask.
EncodedPair loadPair(const fs::path& pred_dir, const CameraEntry& entry, const fs::path& gt_dir,
                     const CameraEntry& truth, Frame frame) {
    // Colour is validated as a light field's (size, channels, bit depth).
    const Image prediction =
        loadColor(colorFileOf(pred_dir, entry, frame.predicted), entry, frame.predicted);
    const Image reference = loadColor(colorFileOf(gt_dir, truth, frame.truth), truth, frame.truth);
    std::vector<std::uint8_t> holes;
    const fs::path hole_file = pred_dir / filmFilesOf(filmNameOf(entry, frame.predicted)).holes;
    if (fs::exists(hole_file)) {
        const Image mask = sizedAs(
            hole_file, readImageFile(hole_file, "camera '" + entry.camera.name + "' hole mask"),
            entry.camera);
        holes.resize(mask.pixelCount());
        for (std::size_t p = 0; p < holes.size(); ++p) {
            holes[p] = mask.pixels[p * mask.channels] > 0.5f;
        }
    }
    return encodedPair(prediction, reference, std::move(holes));
}

// The ground-truth depth map of a view, or an empty image when the truth has none.
Image truthDepthOf(const fs::path& gt_dir, const CameraEntry& truth, const Camera& view,
                   std::size_t frame) {
    const fs::path gt_file = depthFileOf(gt_dir, truth, frame);
    if (!fs::exists(gt_file)) return {};
    std::size_t invalid = 0;
    Image reference = loadDepth(gt_file, truth, invalid, frame);
    checkSizeAs(gt_file, reference, view);
    return reference;
}

// Relative depth error where the rendered depth (<Name>_depth.exr) and a ground-truth depth
// both exist; nothing otherwise.
DepthError depthErrorOf(const fs::path& pred_dir, const CameraEntry& entry, std::size_t frame,
                        const Image& truth_depth, const std::vector<std::uint8_t>& holes) {
    const fs::path pred_file = pred_dir / filmFilesOf(filmNameOf(entry, frame)).depth;
    if (!fs::exists(pred_file) || truth_depth.pixels.empty()) return {};
    // A rendered depth map is planar for perspective views whatever the view's DepthType.
    CameraEntry rendered = entry;
    rendered.depth_is_distance = false;
    std::size_t invalid = 0;
    const Image predicted = loadDepth(pred_file, rendered, invalid);
    return depthError(predicted, truth_depth, holes);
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

void printRow(const std::string& name, const ViewFigures& v) {
    std::printf("%-28s %s %s %s %s %s %s %s %s %s\n", name.c_str(), cell(v.psnr, 9, 3).c_str(),
                cell(v.psnr_valid, 11, 3).c_str(), cell(v.hole_fraction, 9, 3, 100).c_str(),
                cell(v.ssim, 7, 4).c_str(), cell(v.ws_psnr, 9, 3).c_str(),
                cell(v.depth_rel_median, 12, 4, 100).c_str(),
                cell(v.depth_rel_p95, 12, 4, 100).c_str(), cell(v.psnr_edge, 10, 3).c_str(),
                cell(v.psnr_smooth, 12, 3).c_str());
}

void writePictures(const fs::path& dir, const std::string& name, const EncodedPair& pair,
                   bool heatmap, bool histogram) {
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

// <Name>_edge_band.png: the truth's depth-edge band in white; nothing without a truth depth.
void writeEdgeMask(const fs::path& dir, const std::string& name, const Image& truth_depth) {
    if (truth_depth.pixels.empty()) return;
    const std::vector<std::uint8_t> band = depthEdgeBand(truth_depth);
    Image mask(truth_depth.width, truth_depth.height, 1);
    for (std::size_t p = 0; p < band.size(); ++p) mask.pixels[p] = band[p];
    writeImageFile(dir / (name + "_edge_band.png"), mask, SampleType::Uint8);
}

// Which frame of the ground truth each of the prediction's `predicted` frames shows: --frames
// START:COUNT names them (COUNT = predicted); by default frame k shows frame k, or the one frame
// of a still ground truth.
std::vector<Frame> framesToCompare(const EvalArgs& args, std::size_t predicted,
                                   const fs::path& gt_file) {
    const std::size_t available = framesOfLightField(gt_file);
    FrameRange range{0, predicted};
    if (!args.frames.empty()) {
        range = parseFrameRange(args.frames, available);
        if (range.count != predicted) {
            throw Error("", "--frames", args.frames,
                        "the prediction holds " + std::to_string(predicted) +
                            (predicted == 1 ? " frame" : " frames"));
        }
    } else if (available > 1 && predicted > available) {
        throw Error(gt_file.string(), "Frames_number", std::to_string(available),
                    "the prediction holds " + std::to_string(predicted) +
                        (predicted == 1 ? " frame" : " frames"));
    }
    std::vector<Frame> frames;
    for (std::size_t k = 0; k < predicted; ++k) {
        frames.push_back({k, available == 1 && args.frames.empty() ? 0 : range.start + k});
    }
    return frames;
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
    const std::size_t predicted_frames = framesOfLightField(pred_file);
    const std::vector<Frame> frames = framesToCompare(args, predicted_frames, gt_file);
    // A video's rows and views are labelled with the frame: <Name>_f<k>, as render names them.
    const auto label = [&](const CameraEntry& entry, Frame frame) {
        return predicted_frames > 1
                   ? entry.camera.name + frameFileName(kFilmFramePattern, frame.predicted)
                   : entry.camera.name;
    };

    // First every figure: whatever can fail on bad input fails before a file is written.
    nlohmann::json views = nlohmann::json::array();
    std::vector<ViewFigures> figures;
    std::printf("%-28s %9s %11s %9s %7s %9s %12s %12s %10s %12s\n", "view", "psnr", "psnr_valid",
                "holes %", "ssim", "ws_psnr", "depth_med %", "depth_p95 %", "psnr_edge",
                "psnr_smooth");
    bool any_edge_band = false;
    for (const Frame frame : frames) {
        for (std::size_t i = 0; i < predicted.cameras.size(); ++i) {
            const CameraEntry& entry = predicted.cameras[i];
            const EncodedPair pair = loadPair(pred_dir, entry, gt_dir, *matches[i], frame);
            const Image truth_depth = truthDepthOf(gt_dir, *matches[i], entry.camera, frame.truth);
            const bool has_band = !truth_depth.pixels.empty();
            const std::vector<std::uint8_t> band =
                has_band ? depthEdgeBand(truth_depth) : std::vector<std::uint8_t>{};
            const DepthError depth =
                depthErrorOf(pred_dir, entry, frame.predicted, truth_depth, pair.holes);
            const ViewFigures values = evaluateView(pair, entry.camera, depth, band);
            figures.push_back(values);
            any_edge_band = any_edge_band || has_band;
            printRow(label(entry, frame), values);
            std::fflush(stdout);
            nlohmann::json view = figuresJson(values, has_band);
            view["name"] = entry.camera.name;
            if (predicted_frames > 1) view["frame"] = frame.predicted;
            views.push_back(std::move(view));
        }
    }
    const ViewFigures mean = meanFigures(figures);
    printRow("mean", mean);

    if (args.heatmap || args.histogram || args.edge_mask) {
        const fs::path dir = args.out.empty() ? pred_dir : fs::path(args.out);
        fs::create_directories(dir);
        for (const Frame frame : frames) {
            for (std::size_t i = 0; i < predicted.cameras.size(); ++i) {
                const CameraEntry& entry = predicted.cameras[i];
                const std::string name = label(entry, frame);
                writePictures(dir, name, loadPair(pred_dir, entry, gt_dir, *matches[i], frame),
                              args.heatmap, args.histogram);
                if (args.edge_mask) {
                    writeEdgeMask(dir, name,
                                  truthDepthOf(gt_dir, *matches[i], entry.camera, frame.truth));
                }
            }
        }
    }
    const nlohmann::json report = {{"views", views}, {"mean", figuresJson(mean, any_edge_band)}};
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
    sub->add_option("--frames", args->frames,
                    "START:COUNT: the ground-truth frames a video prediction shows, as given to "
                    "render --frames (default: frame k shows frame k)");
    sub->add_flag("--heatmap", args->heatmap,
                  "Write <Name>_error.png: the per-pixel grey error in false colour, holes red");
    sub->add_flag("--histogram", args->histogram,
                  "Write <Name>_error_hist.csv and .png: the grey-level absolute-error histogram");
    sub->add_flag("--edge-mask", args->edge_mask,
                  "Write <Name>_edge_band.png: the ground truth's depth-edge band (psnr_edge)");
    sub->add_option(
        "--out", args->out,
        "Folder for the --heatmap, --histogram and --edge-mask files (default PRED_DIR)");
    return {sub, [args]() { return runEval(*args); }};
}

}  // namespace odibr::cli
