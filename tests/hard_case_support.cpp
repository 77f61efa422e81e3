#include "hard_case_support.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "odibr/camera_json.h"
#include "odibr/image_io.h"
#include "odibr/metrics.h"

namespace odibr::test {

namespace fs = std::filesystem;

INSTANTIATE_TEST_SUITE_P(HardCases, BothRenderers, ::testing::Values("ray", "warp"),
                         [](const auto& info) { return info.param; });

Texture noiseTexture(const Vec3d& a, const Vec3d& b, double period) {
    Texture t;
    t.pattern = Texture::Pattern::Noise;
    t.a = a, t.b = b, t.period = period, t.octaves = 3;
    return t;
}

SynthScene planeAndBall() {
    SynthScene scene = makeScene("plane");
    scene.objects.push_back({"ball",
                             Sphere{Vec3d(1.3, 0.2, -0.1), 0.25},
                             {noiseTexture({0.9, 0.3, 0.3}, {0.2, 0.8, 0.4}, 0.1), 0}});
    return scene;
}

SynthScene planeAndPanel() {
    SynthScene scene = makeScene("plane");
    scene.objects.push_back({"panel",
                             Quad{Vec3d(1.2, 0.45, -0.35), Vec3d(0.25, -0.7, 0), Vec3d(0, 0, 0.6)},
                             {noiseTexture({0.9, 0.3, 0.3}, {0.2, 0.8, 0.4}, 0.1), 0}});
    return scene;
}

CameraSettings cameraSettings(int width, int height, double fov_deg) {
    CameraSettings s;
    s.width = width, s.height = height, s.fov_deg = fov_deg;
    return s;
}

std::vector<Camera> frontRig(const CameraSettings& settings, double spacing) {
    return makeRig(parseRigSpec("plane:3:3:" + std::to_string(spacing)), settings);
}

Camera PanelRig::atCentreInput() const {
    Camera view = rig[4];
    view.name = "view";
    return view;
}

Camera perspectiveView(const CameraSettings& settings, const Vec3d& centre,
                       const YawPitchRoll& angles) {
    return makeCamera(settings, "view", centre, worldFromCameraFromMpeg(angles));
}

Camera fullSphere(int width, int height, const Vec3d& centre, double yaw_deg,
                  const std::string& name) {
    CameraSettings s;
    s.projection = Projection::Equirectangular;
    s.width = width, s.height = height;
    return makeCamera(s, name, centre, worldFromCameraFromMpeg({yaw_deg, 0, 0}));
}

Truth truthOf(const SynthScene& scene, const Camera& view) {
    Truth t;
    renderView(scene, view, 2, t.color, t.depth);
    return t;
}

BlendSettings blendFor(const LightField& lf, const std::vector<Camera>& views, Falloff falloff,
                       double radius) {
    BlendSettings blend;
    blend.window.falloff = falloff;
    blend.window.radius =
        radius > 0 ? radius : chooseAutoRadius(lf.cameras(), views, falloff).radius;
    return blend;
}

Film renderWith(const std::string& method, const LightField& lf, const Camera& view,
                const BlendSettings& blend) {
    return rendererFor(method, lf, blend)->render(view);
}

Film renderAuto(const std::string& method, const LightField& lf, const Camera& view) {
    return renderWith(method, lf, view, blendFor(lf, {view}));
}

::testing::AssertionResult filmIsSane(const Film& film, double max_weight) {
    const auto finite = [](float v) { return std::isfinite(v) && v >= 0; };
    for (std::size_t p = 0; p < film.holes.size(); ++p) {
        const float* rgb = &film.rgb.pixels[3 * p];
        const float z = film.depth.pixels[p], w = film.weight.pixels[p];
        const std::string where = "pixel " + std::to_string(p % film.width()) + "," +
                                  std::to_string(p / film.width()) + ": ";
        if (!finite(rgb[0]) || !finite(rgb[1]) || !finite(rgb[2]) || !finite(z) || !finite(w)) {
            return ::testing::AssertionFailure()
                   << where << "rgb " << rgb[0] << " " << rgb[1] << " " << rgb[2] << " depth " << z
                   << " weight " << w;
        }
        if (film.holes[p] && (z != 0 || w != 0 || rgb[0] + rgb[1] + rgb[2] != 0)) {
            return ::testing::AssertionFailure() << where << "a hole with data";
        }
        if (!film.holes[p] && (!(z > 0) || !(w > 0) || w > max_weight)) {
            return ::testing::AssertionFailure() << where << "depth " << z << " weight " << w
                                                 << " (at most " << max_weight << ")";
        }
    }
    return ::testing::AssertionSuccess();
}

double rayWeightBound(const std::string& method, const LightField& lf) {
    return method == "ray" ? double(lf.views.size()) : std::numeric_limits<double>::infinity();
}

double neighbourChange(const Image& depth, std::size_t p) {
    const int x = int(p % depth.width), y = int(p / depth.width);
    const double z = depth.pixels[p];
    double change = 0;
    for (int ny = std::max(0, y - 1); ny <= std::min(depth.height - 1, y + 1); ++ny) {
        for (int nx = std::max(0, x - 1); nx <= std::min(depth.width - 1, x + 1); ++nx) {
            const double zn = depth.at(nx, ny);
            if (zn == 0) return std::numeric_limits<double>::infinity();
            change = std::max(change, std::abs(zn - z) / z);
        }
    }
    return change;
}

bool interior(const Image& truth_depth, std::size_t p) {
    return truth_depth.pixels[p] > 0 && neighbourChange(truth_depth, p) <= 0.05;
}

std::ostream& operator<<(std::ostream& out, const DepthAgreement& a) {
    return out << a.within << " of " << a.covered << " covered pixels within tolerance (of "
               << a.truth_pixels << " interior pixels), worst " << a.worst;
}

DepthAgreement depthAgreement(const Film& film, const Image& truth,
                              const std::function<double(std::size_t)>& tolerance,
                              bool all_pixels) {
    DepthAgreement a;
    for (std::size_t p = 0; p < film.holes.size(); ++p) {
        if (all_pixels ? truth.pixels[p] == 0 : !interior(truth, p)) continue;
        ++a.truth_pixels;
        if (film.holes[p]) continue;
        ++a.covered;
        const double e = std::abs(double(film.depth.pixels[p]) - truth.pixels[p]) / truth.pixels[p];
        a.worst = std::max(a.worst, e);
        a.within += e <= tolerance(p);
    }
    return a;
}

DepthAgreement depthAgreement(const std::string& method, const Film& film, const Image& truth,
                              double tolerance, bool all_pixels) {
    return depthAgreement(
        film, truth,
        [&](std::size_t p) {
            return tolerance + (method == "warp" ? neighbourChange(truth, p) : 0.0);
        },
        all_pixels);
}

double psnrAgainst(const Film& film, const Image& linear_reference) {
    return psnr8(srgbEncoded(film.rgb), srgbEncoded(linear_reference), film.holes);
}

Tolerance toleranceOf(const std::string& method) {
    return method == "ray" ? Tolerance{1e-4, 0.99, 0.03, 38} : Tolerance{2e-3, 0.98, 0.03, 32};
}

void expectMatchesTruth(const std::string& method, const Film& film, const Truth& truth,
                        const std::string& label, const Tolerance& tol) {
    const DepthAgreement a = depthAgreement(method, film, truth.depth, tol.depth);
    EXPECT_GE(a.fraction(), tol.within) << method << " " << label << ": " << a;
    EXPECT_GE(a.coverage(), 1 - tol.holes) << method << " " << label << ": " << a;
    EXPECT_GE(psnrAgainst(film, truth.color), tol.psnr) << method << " " << label;
}

DiskLightField::DiskLightField(const std::vector<Camera>& view_cameras) {
    writeSyntheticViews(planeAndBall(), frontRig(cameraSettings(32, 32)), 1, inputs, "lf");
    CameraList list;
    for (const Camera& c : view_cameras) {
        CameraEntry entry;
        entry.camera = c;
        list.cameras.push_back(entry);
    }
    writeCameraList(views, list);
}

std::vector<Camera> DiskLightField::defaultViews() {
    const CameraSettings s = cameraSettings(32, 32, 80);
    return {makeCamera(s, "centre", Vec3d::Zero(), worldFromCameraFromMpeg({})),
            makeCamera(s, "off", {0.03, -0.02, 0.01}, worldFromCameraFromMpeg({7, 4, 2}))};
}

fs::path DiskLightField::shuffled(unsigned seed) const {
    CameraList list = readCameraList(inputs / "cameras.json");
    std::mt19937 rng(seed);
    std::shuffle(list.cameras.begin(), list.cameras.end(), rng);
    const fs::path file = inputs / ("shuffled" + std::to_string(seed) + ".json");
    writeCameraList(file, list);
    return file;
}

std::vector<std::string> viewFiles(const fs::path& out, const std::vector<std::string>& names) {
    std::vector<std::string> bytes;
    for (const std::string& name : names) {
        const FilmFiles files = filmFilesOf(name);
        for (const std::string& f : {files.color, files.depth, files.holes}) {
            EXPECT_TRUE(fs::exists(out / f)) << out / f;
            bytes.push_back(readText(out / f));
        }
    }
    return bytes;
}

std::string renderCommand(const fs::path& inputs, const fs::path& views, const fs::path& out,
                          const std::string& method, const std::string& extra) {
    return "render " + inputs.string() + " --views " + views.string() + " --out " + out.string() +
           " --method " + method + " " + extra;
}

}  // namespace odibr::test
