#pragma once
// Scenes, renders and judgements shared by the numerical hard cases (docs/hard-cases.md):
// exact synthetic inputs, a check that a film holds only sane numbers, agreement with exact
// truth on the pixels away from depth edges, and the usual tolerances of each renderer.

#include <gtest/gtest.h>

#include <cstddef>
#include <filesystem>
#include <functional>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "odibr/camera_convert.h"
#include "odibr/lightfield.h"
#include "odibr/rig.h"
#include "odibr/synth.h"
#include "test_support.h"

namespace odibr::test {

// Parameterised by renderer ("ray" | "warp"); instantiated once, as HardCases/BothRenderers,
// for the tests of every file.
class BothRenderers : public ::testing::TestWithParam<std::string> {};

Texture noiseTexture(const Vec3d& a, const Vec3d& b, double period);

// The smooth plane 2 m ahead (+X) with a ball in front of it: one depth edge, smooth colour.
SynthScene planeAndBall();

// The same plane with a tilted panel in front of it: flat surfaces only (where surfel hits are
// exact), and an occlusion edge.
SynthScene planeAndPanel();

CameraSettings cameraSettings(int width, int height, double fov_deg = 90);

// 3 × 3 cameras in the world Y–Z plane at x = 0, looking along +X; v004 is the centre one.
std::vector<Camera> frontRig(const CameraSettings& settings, double spacing = 0.1);

// planeAndPanel() from the front rig of 40² pixels, the inputs of most cases.
struct PanelRig {
    SynthScene scene = planeAndPanel();
    std::vector<Camera> rig = frontRig(cameraSettings(40, 40));
    LightField lf = synthLightField(scene, rig);

    // A view at the centre camera's (v004's) own pose.
    [[nodiscard]] Camera atCentreInput() const;
};

Camera perspectiveView(const CameraSettings& settings, const Vec3d& centre,
                       const YawPitchRoll& angles);

// A full-sphere equirectangular camera turned by `yaw_deg`.
Camera fullSphere(int width, int height, const Vec3d& centre, double yaw_deg,
                  const std::string& name = "erp");

// Where a rig 10.03 km from the world origin stands.
inline const Vec3d kFarAway(8000, -5000, 3400);

struct Truth {
    Image color, depth;
};
Truth truthOf(const SynthScene& scene, const Camera& view);

// Gaussian or linear fall-off; the auto radius for `views` unless `radius` is positive.
BlendSettings blendFor(const LightField& lf, const std::vector<Camera>& views,
                       Falloff falloff = Falloff::Gaussian, double radius = 0);

Film renderWith(const std::string& method, const LightField& lf, const Camera& view,
                const BlendSettings& blend);

// With the auto radius for this view alone.
Film renderAuto(const std::string& method, const LightField& lf, const Camera& view);

// Every sample of a film is a finite number >= 0; a hole has no colour, depth or weight and
// every other pixel has positive depth and weight, at most `max_weight`.
::testing::AssertionResult filmIsSane(const Film& film,
                                      double max_weight = std::numeric_limits<double>::infinity());

// Each window weight is at most 1, so the ray renderer's sum is at most the number of inputs;
// the forward warper's weights carry splat kernels and have no such bound.
double rayWeightBound(const std::string& method, const LightField& lf);

// The largest relative depth change from pixel p to its 8-neighbours in a depth image; +inf
// beside a pixel without depth.
double neighbourChange(const Image& depth, std::size_t p);

// Depth edges of the truth (some 8-neighbour missing or on another surface, by the renderers'
// own 5 % rule) are where disocclusion and silhouettes decide; the numerical cases are judged
// on the pixels away from them.
bool interior(const Image& truth_depth, std::size_t p);

// Interior pixels of the truth, how many the film covers, and how many lie within tolerance.
struct DepthAgreement {
    std::size_t truth_pixels = 0, covered = 0, within = 0;
    double worst = 0;

    [[nodiscard]] double fraction() const { return covered ? double(within) / covered : 0.0; }
    [[nodiscard]] double coverage() const {
        return truth_pixels ? double(covered) / truth_pixels : 0.0;
    }
};
std::ostream& operator<<(std::ostream& out, const DepthAgreement& a);

// `tolerance(p)` is the largest relative error allowed at pixel p; `all_pixels` judges every
// pixel with truth, not only the interior ones.
DepthAgreement depthAgreement(const Film& film, const Image& truth,
                              const std::function<double(std::size_t)>& tolerance,
                              bool all_pixels = false);

// A relative tolerance, plus for the forward warper (which splats each input pixel's own
// depth) the truth's depth change to a neighbouring pixel.
DepthAgreement depthAgreement(const std::string& method, const Film& film, const Image& truth,
                              double tolerance, bool all_pixels = false);

// 8-bit sRGB PSNR of a linear film against a linear reference, holes left out.
double psnrAgainst(const Film& film, const Image& linear_reference);

// Tolerances shared by most cases: relative depth error, share of covered interior pixels
// within it, largest share of interior pixels left as holes, and smallest PSNR (dB) of each
// renderer against exact truth.
struct Tolerance {
    double depth, within, holes, psnr;
};
Tolerance toleranceOf(const std::string& method);

// Checks a film against exact truth with these tolerances.
void expectMatchesTruth(const std::string& method, const Film& film, const Truth& truth,
                        const std::string& label, const Tolerance& tol);

// planeAndBall() from the 3 × 3 front rig of 32² pixels on disk, and a views file.
struct DiskLightField {
    ScratchDir dir{"disk-lf"};
    std::filesystem::path inputs = dir / "lf", views = dir / "views.json";

    explicit DiskLightField(const std::vector<Camera>& view_cameras = defaultViews());

    // One view at the centre of the symmetric rig (exact weight ties between cameras), one off
    // it.
    static std::vector<Camera> defaultViews();

    // The input camera list in another order, as a JSON file beside the images.
    [[nodiscard]] std::filesystem::path shuffled(unsigned seed) const;
};

// The bytes of every file a render writes per view (colour, depth, holes), in order.
std::vector<std::string> viewFiles(const std::filesystem::path& out,
                                   const std::vector<std::string>& names);

// `odibr render` arguments for these folders and renderer.
std::string renderCommand(const std::filesystem::path& inputs, const std::filesystem::path& views,
                          const std::filesystem::path& out, const std::string& method,
                          const std::string& extra = "");

}  // namespace odibr::test
