#include "source.h"

#include <cstdio>
#include <optional>

#include "data.h"
#include "machine.h"
#include "odibr/error.h"
#include "odibr/rig.h"
#include "odibr/synth.h"

namespace odibr::bench {

namespace fs = std::filesystem;

void SourceArgs::addTo(CLI::App& app) {
    app.add_option("--lf", light_field,
                   "Light field folder (default: $ODIBR_BENCH_LIGHTFIELD, else "
                   "../shared/data/classroom_ico42_256, else data/classroom_front)");
    app.add_option("--gt", gt, "Ground-truth light field (default: LF/gt)");
    app.add_option("--label", label, "Short name of the source in tables");
}

void SourceArgs::addSynthTo(CLI::App& app) {
    app.add_option("--scene", scene, "Synthetic scene instead of --lf: plane | room | ...");
    app.add_option("--rig", rig, "Synthetic rig spec")->capture_default_str();
    app.add_option("--res", res, "Synthetic input resolution")->capture_default_str();
    app.add_option("--fov", fov, "Synthetic input field of view (degrees)")->capture_default_str();
    app.add_option("--view-res", view_res, "Synthetic view resolution")->capture_default_str();
    app.add_option("--view-fov", view_fov, "Synthetic view field of view (degrees)")
        ->capture_default_str();
    app.add_option("--views", views, "Synthetic truth views: centre | front")
        ->capture_default_str();
    app.add_option("--samples", samples, "Synthetic colour samples per pixel and axis")
        ->capture_default_str();
}

std::vector<std::string> SourceArgs::argv() const {
    std::vector<std::string> a;
    if (!scene.empty()) {
        a = {"--scene",    scene,
             "--rig",      rig,
             "--res",      std::to_string(res),
             "--fov",      std::to_string(fov),
             "--view-res", std::to_string(view_res),
             "--view-fov", std::to_string(view_fov),
             "--views",    views,
             "--samples",  std::to_string(samples)};
    } else {
        if (!light_field.empty()) a.insert(a.end(), {"--lf", light_field});
        if (!gt.empty()) a.insert(a.end(), {"--gt", gt});
    }
    if (!label.empty()) a.insert(a.end(), {"--label", label});
    return a;
}

fs::path defaultLightField() {
    return findLightField("ODIBR_BENCH_LIGHTFIELD",
                          {"../shared/data/classroom_ico42_256", "data/classroom_front"});
}

std::vector<const View*> Loaded::truths() const {
    std::vector<const View*> out;
    for (std::size_t i = 0; i < views.size(); ++i) {
        out.push_back(i < truth->views.size() ? &truth->views[i] : nullptr);
    }
    return out;
}

namespace {

std::string resolutionOf(const LightField& lf) {
    if (lf.views.empty()) return "-";
    const Camera& c = lf.views.front().camera();
    return std::to_string(c.width) + "x" + std::to_string(c.height);
}

// A light field folder, its views those of its ground truth, else one at the rig centre.
Loaded loadFolder(const SourceArgs& a) {
    Loaded out;
    const fs::path dir = a.light_field.empty() ? defaultLightField() : fs::path(a.light_field);
    Stopwatch load;
    out.light_field = std::make_shared<const LightField>(loadLightField(dir));
    out.load_seconds = load.seconds();
    const auto gt = a.gt.empty() ? gtFolderOf(dir) : std::optional<fs::path>(a.gt);
    if (gt) {
        Stopwatch truth;
        out.truth = std::make_shared<const LightField>(loadLightField(*gt));
        out.truth_seconds = truth.seconds();
        out.views = out.truth->cameras();
    } else {
        out.truth = std::make_shared<const LightField>();
        Camera view = out.light_field->views.front().camera();
        view.name = "centre";
        view.C = rigCentre(out.light_field->cameras());
        out.views = {view};
    }
    out.description = dir.string();
    out.label = a.label.empty() ? dir.lexically_normal().filename().string() : a.label;
    if (out.label.empty()) out.label = dir.lexically_normal().parent_path().filename().string();
    return out;
}

// Inputs and truth rendered from a synthetic scene.
Loaded loadSynthetic(const SourceArgs& a) {
    Loaded out;
    const SynthScene scene = makeScene(a.scene);
    const RigSpec spec = parseRigSpec(a.rig, "--rig");
    const std::vector<Camera> rig = makeRig(spec, perspective(a.res, a.fov));
    std::printf("synthesizing %zu x %dx%d inputs of scene %s ...\n", rig.size(), a.res, a.res,
                a.scene.c_str());
    std::fflush(stdout);
    Stopwatch load;
    out.light_field = std::make_shared<const LightField>(
        synthesizeLightField(scene, rig, a.samples, "synth " + a.scene));
    out.load_seconds = load.seconds();
    std::vector<Camera> views = centreViews(rigCentre(rig), perspective(a.view_res, a.view_fov));
    if (a.views == "front") {
        views.resize(1);
    } else if (a.views != "centre") {
        throw Error("", "--views", a.views, "expected centre or front");
    }
    Stopwatch truth;
    out.truth = std::make_shared<const LightField>(
        synthesizeLightField(scene, views, a.samples, "synth truth"));
    out.truth_seconds = truth.seconds();
    out.views = views;
    char text[256];
    std::snprintf(text, sizeof text,
                  "synthetic %s, %s (%zu cameras, %dx%d, %g deg), views %dx%d %g deg",
                  a.scene.c_str(), rigSpecText(spec).c_str(), rig.size(), a.res, a.res, a.fov,
                  a.view_res, a.view_res, a.view_fov);
    out.description = text;
    out.label = a.label.empty()
                    ? a.scene + " " + std::to_string(rig.size()) + "x" + std::to_string(a.res) + "²"
                    : a.label;
    return out;
}

}  // namespace

CameraSettings perspective(int res, double fov) {
    CameraSettings s;
    s.width = s.height = res;
    s.fov_deg = fov;
    return s;
}

Loaded loadSource(const SourceArgs& a) {
    Loaded out = a.scene.empty() ? loadFolder(a) : loadSynthetic(a);
    out.input_resolution = resolutionOf(*out.light_field);
    return out;
}

}  // namespace odibr::bench
