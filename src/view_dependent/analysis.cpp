// The analysis of a light field's inputs and the light fields of the two layers.

#include <tbb/parallel_for.h>

#include <algorithm>

#include "odibr/depth_codec.h"
#include "odibr/error.h"
#include "odibr/interrupt.h"
#include "odibr/view_dependent.h"
#include "view_dependent/flag_region.h"
#include "view_dependent/photo_consistency.h"

namespace odibr {

namespace {

// Screening looks at every kScreeningStride-th pixel of each axis with the nearest few
// neighbours.
constexpr int kScreeningStride = 8;
constexpr int kScreeningNeighbours = 4;

// The analysis images of these cameras and of their neighbours, indexed by camera.
std::vector<vd::AnalysisImage> imagesFor(const LightField& lf,
                                         const std::vector<std::vector<int>>& neighbours,
                                         const std::vector<int>& cameras) {
    std::vector<std::uint8_t> needed(lf.views.size(), 0);
    for (std::size_t i = 0; i < cameras.size(); ++i) {
        needed[cameras[i]] = 1;
        for (int n : neighbours[i]) needed[n] = 1;
    }
    std::vector<vd::AnalysisImage> images(lf.views.size());
    tbb::parallel_for(std::size_t(0), lf.views.size(), [&](std::size_t c) {
        if (needed[c]) images[c] = vd::analysisImageOf(lf.views[c]);
    });
    return images;
}

std::vector<int> allCameras(const LightField& lf) {
    std::vector<int> all(lf.views.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = int(i);
    return all;
}

}  // namespace

std::size_t ParallaxLayer::flaggedPixels() const {
    return std::size_t(
        std::count_if(flag.pixels.begin(), flag.pixels.end(), [](float f) { return f > 0; }));
}

std::vector<ParallaxLayer> analyzeViews(const LightField& light_field,
                                        const std::vector<int>& which,
                                        const AnalysisSettings& settings) {
    const std::vector<int> cameras = which.empty() ? allCameras(light_field) : which;
    const std::vector<Camera> all = light_field.cameras();
    std::vector<std::vector<int>> neighbours;
    for (int c : cameras) {
        if (c < 0 || c >= int(all.size()))
            throw Error(light_field.dir.string(), "camera", std::to_string(c),
                        "no such input camera");
        neighbours.push_back(vd::analysisNeighbours(all, c, settings));
    }
    const std::vector<vd::AnalysisImage> images = imagesFor(light_field, neighbours, cameras);
    const double sweep_far = vd::sweepFar(light_field);
    std::vector<ParallaxLayer> layers(light_field.views.size());
    tbb::parallel_for(std::size_t(0), cameras.size(), [&](std::size_t i) {
        throwIfInterrupted();
        const int c = cameras[i];
        const vd::SweepEvidence evidence =
            vd::sweepView(light_field, images, c, neighbours[i], settings, sweep_far);
        ParallaxLayer layer = vd::flagRegion(evidence, light_field.views[c].depth, settings);
        if (layer.flaggedPixels() > 0) layers[c] = std::move(layer);
    });
    return layers;
}

std::vector<double> screenViews(const LightField& light_field, const AnalysisSettings& settings) {
    AnalysisSettings screening = settings;
    screening.neighbours = std::min(settings.neighbours, kScreeningNeighbours);
    const std::vector<Camera> all = light_field.cameras();
    const std::vector<int> cameras = allCameras(light_field);
    std::vector<std::vector<int>> neighbours;
    for (int c : cameras) neighbours.push_back(vd::analysisNeighbours(all, c, screening));
    const std::vector<vd::AnalysisImage> images = imagesFor(light_field, neighbours, cameras);
    const double sweep_far = vd::sweepFar(light_field);
    std::vector<double> shares(cameras.size(), 0.0);
    tbb::parallel_for(std::size_t(0), cameras.size(), [&](std::size_t c) {
        throwIfInterrupted();
        shares[c] = vd::seedShareOfSample(light_field, images, int(c), neighbours[c], screening,
                                          kScreeningStride, sweep_far);
    });
    return shares;
}

LightField withFlags(const LightField& light_field, const std::vector<ParallaxLayer>& layers) {
    LightField out = light_field;
    for (std::size_t i = 0; i < out.views.size() && i < layers.size(); ++i) {
        out.views[i].flag = layers[i].flag;
    }
    return out;
}

LightField parallaxLightField(const LightField& light_field,
                              const std::vector<ParallaxLayer>& layers) {
    LightField out = light_field;
    for (std::size_t i = 0; i < out.views.size(); ++i) {
        View& view = out.views[i];
        view.flag = Image();
        if (i < layers.size() && !layers[i].empty()) {
            view.depth = layers[i].depth;
        } else {
            view.depth = Image(view.depth.width, view.depth.height, 1);
        }
        view.invalid_depth =
            std::size_t(std::count_if(view.depth.pixels.begin(), view.depth.pixels.end(),
                                      [](float z) { return !isValidDepth(z); }));
    }
    return out;
}

}  // namespace odibr
