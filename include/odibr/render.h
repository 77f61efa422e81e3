#pragma once
// The render pipeline: options in, rendered views and a report out. The command line, the
// player, the extension job, the bench, the tests and the Python module all render through
// it:
//   makeRenderer(light_field, options, views)   one renderer (ray or warp) for a set of views
//   renderViews(light_field, views, options)    that, plus inpainting, per view, and a report
//   renderToFolder(request, options)            the light field loaded from and the views
//                                               written to folders, as `odibr render` does
// Options are validated here: a bad value throws odibr::Error naming the option's field.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "odibr/blend.h"
#include "odibr/camera_json.h"
#include "odibr/depth_repair.h"
#include "odibr/film.h"
#include "odibr/inpaint.h"
#include "odibr/lightfield.h"
#include "odibr/play.h"
#include "odibr/preprocess.h"
#include "odibr/renderer.h"
#include "odibr/view_dependent.h"

namespace odibr {

enum class Method { Ray, Warp };
[[nodiscard]] const char* methodName(Method method);
[[nodiscard]] std::optional<Method> methodFromName(const std::string& name);  // "ray" | "warp"

// How the forward warper splats a projected pixel:
//   nearest: the pixel containing the projection;
//   four:    the four pixels whose centres surround it;
//   hybrid:  both, but a pixel that any projection landed in keeps only those (the
//            order-independent form of "fill the four neighbours when empty, always
//            overwrite the nearest").
enum class Rounding { Nearest, Four, Hybrid };
[[nodiscard]] const char* roundingName(Rounding rounding);
[[nodiscard]] std::optional<Rounding> roundingFromName(const std::string& name);

// Whether a render models view-dependent surfaces with a parallax layer (view_dependent.h):
//   auto: every input is screened cheaply and those where screening finds view-dependent
//         pixels are analysed; a light field with none renders exactly as with off;
//   on:   every input is analysed;
//   off:  the inputs render as recorded.
enum class ViewDependent { Auto, On, Off };
[[nodiscard]] const char* viewDependentName(ViewDependent mode);
[[nodiscard]] std::optional<ViewDependent> viewDependentFromName(const std::string& name);

struct SurfelSettings {
    // Neighbours whose depths differ by more than this fraction lie on different surfaces.
    float edge_threshold = kSameSurfaceThreshold;
    // Largest disc radius as a multiple of the camera-facing footprint.
    float max_stretch = float(1 / kGrazingCosine);
};

// The surfel-scene budget when none is given: a share of physical memory that leaves room for
// images and the rest of the process.
[[nodiscard]] std::size_t defaultMemoryBudget();

struct RenderOptions {
    Method method = Method::Ray;
    // window.radius 0 chooses the radius from the views (chooseAutoRadius).
    BlendSettings blend;
    // Ray renderer only; its blend and memory budget are taken from the fields here.
    SurfelSettings surfels;
    int tile_size = 16;
    // Colour of a pixel on a depth edge of the view from at least n × n stratified rays.
    int edge_samples_per_axis = 3;
    // The view's depth-edge band (dilated by a pixel) rendered as s × s sub-pixels of 1/s the
    // footprint, each on an edge taking ⌈n / s⌉² stratified rays, box-averaged in linear light
    // (1: the band at pixel scale). The two act on their own; n = s = 1: the centre rays alone.
    int edge_subdivision = 2;
    // Ray renderer: trace every active camera of a ray. By default only the strongest are traced
    // when they agree on the surface, and the others' hits are taken from their depth maps
    // where those show that surface (the exact traces being the reference the fast path is
    // measured against).
    bool exact = false;
    // Forward warper only.
    Rounding rounding = Rounding::Hybrid;
    // Holes filled from the background side (their mask still says where); None keeps them.
    Inpaint inpaint = Inpaint::Depth;
    bool fix_edges = false;  // recolour input pixels across depth edges first (the pipeline's)
    // Soft depth edges of the inputs repaired first (depth_repair.h); by default where found.
    DepthRepairSettings depth_repair;
    std::size_t max_memory_bytes = 0;  // surfel-scene budget; 0 = defaultMemoryBudget()
    int threads = 0;                   // worker threads; 0 = all cores
    ViewDependent view_dependent = ViewDependent::Auto;
    // The analysis to use, as `odibr analyze` wrote it; empty: analysed as view_dependent says.
    std::filesystem::path layers;
    // Analyses are cached here, keyed by the inputs' content and the analysis settings, for
    // the next render or extension job; empty: defaultLayerCache(), which may be empty too
    // (no caching).
    std::filesystem::path layer_cache;
    bool cache_layers = true;
    AnalysisSettings analysis;
};

// $ODIBR_CACHE_DIR, else $XDG_CACHE_HOME/odibr, else $HOME/.cache/odibr; empty without any.
[[nodiscard]] std::filesystem::path defaultLayerCache();

// What the view-dependent step of a render did.
struct ViewDependentReport {
    ViewDependent mode = ViewDependent::Auto;
    std::string source;  // "off", "analysis", "cache" or "layers" (a folder given)
    double screening_seconds = 0, analysis_seconds = 0;
    std::vector<int> screened;    // inputs screened
    std::vector<int> analysed;    // inputs analysed in full
    std::vector<double> flagged;  // per input, the flagged share of its pixels
};

// The parallax layers a render with these options uses, one per input (all empty when nothing
// is flagged or the options turn the layer off).
[[nodiscard]] std::vector<ParallaxLayer> parallaxLayersFor(const LightField& light_field,
                                                           const RenderOptions& options,
                                                           ViewDependentReport* report = nullptr);

// Throws odibr::Error naming the field ("zband", "window.radius", ...) of a value out of range.
void validate(const RenderOptions& options);

// The disk radius a render of `views` uses: the options' own, else the auto radius.
[[nodiscard]] RadiusChoice radiusFor(const LightField& light_field,
                                     const std::vector<Camera>& views, const BlendSettings& blend);

// A renderer of the options' method for these views: the radius is chosen for them when the
// options leave it to auto, and the ray renderer builds the scenes they need (refusing, before
// anything is built, a view whose scenes alone exceed the memory budget). The renderer shares
// ownership of the light field.
[[nodiscard]] std::unique_ptr<Renderer> makeRenderer(std::shared_ptr<const LightField> light_field,
                                                     const RenderOptions& options,
                                                     const std::vector<Camera>& views);
// The same with the parallax layers given (parallaxLayersFor): two layers where some input has
// flagged pixels, else the plain renderer.
[[nodiscard]] std::unique_ptr<Renderer> makeRenderer(std::shared_ptr<const LightField> light_field,
                                                     const RenderOptions& options,
                                                     const std::vector<Camera>& views,
                                                     const std::vector<ParallaxLayer>& layers);

// What conditioning the inputs did: per input, what the depth repair found (empty when it is
// off), and what fixing the edges' colour did.
struct InputConditioning {
    std::vector<DepthRepairStats> depth_repair;
    double depth_repair_seconds = 0;
    std::optional<EdgeFixStats> edge_fix;
};

// The light field a render uses: `light_field` itself, or, where the options repair its depth
// or fix its depth edges and there is something to change, a copy with that done (`report`,
// when given, receives what was found and done).
[[nodiscard]] std::shared_ptr<const LightField> inputsFor(
    std::shared_ptr<const LightField> light_field, const RenderOptions& options,
    InputConditioning* report = nullptr);
// The same, in place.
InputConditioning conditionInputs(LightField& light_field, const RenderOptions& options);

struct ViewReport {
    std::string name;
    double seconds = 0;      // rendering
    double cpu_seconds = 0;  // of every thread of the process while rendering
    double hole_fraction = 0;
    std::size_t filled_pixels = 0;  // by inpainting
    // The share of pixels whose blended view-dependent flag is at least one half; absent
    // without a parallax layer.
    std::optional<double> flagged_fraction;
};

struct RenderReport {
    Method method = Method::Ray;
    RenderOptions options;
    RadiusChoice radius;
    bool radius_auto = true;
    std::size_t inputs = 0;
    double setup_seconds = 0;  // loading, edge fixing, radius choice and scene builds
    InputConditioning conditioning;
    std::vector<ViewReport> views;
    std::optional<RenderStats> ray;  // the ray renderer's statistics
    ViewDependentReport view_dependent;
};

// Receives each view as it is rendered (inpainted as the options say; the hole mask stays the
// renderer's). `index` counts the views from 0.
using ViewSink = std::function<void(std::size_t index, const Camera& view, const Film& film,
                                    const ViewReport& report)>;

// Renders every view of `views` from a light field in memory.
[[nodiscard]] RenderReport renderViews(std::shared_ptr<const LightField> light_field,
                                       const std::vector<Camera>& views,
                                       const RenderOptions& options, const ViewSink& sink = {});

// `odibr render`: the light field loaded from a folder (only `inputs`, when given), its depth
// edges fixed when the options say so, every view rendered and written to `out` as a light
// field (cameras.json beside <Name>.png, <Name>_depth.exr, <Name>_holes.png) with report.json.
// Frames of a video light field, from `start`.
struct FrameRange {
    std::size_t start = 0, count = 0;
};

struct FolderRender {
    std::filesystem::path light_field;
    std::vector<std::string> inputs;
    std::vector<CameraEntry> views;
    std::filesystem::path out;
    bool disk_pattern = false;  // also <Name>_disks.png: whose disk window each pixel sees
    // Video: these frames of the inputs, each view written as <Name>_f0000.png … (numbered
    // from 0) and cameras.json naming the sequences; none (count 0): the still light field.
    FrameRange frames;
    // Each view's colour and depth as raw YUV files instead (frames appended; 4:2:0 colour and
    // depth at the first input's bit depths and colour conversion, holes as depth code 0).
    bool yuv_output = false;
    // A pose trace: line k moves every view in frame k of the light field (cameraMovedBy),
    // whichever frames are rendered (line `frames.start` moves the first); none: views stay.
    std::vector<Pose> poses;
    // Called once set-up is done (per frame), after each view is written and after each frame
    // (its index from 0 and its seconds).
    std::function<void(const RenderReport&)> on_setup;
    std::function<void(const ViewReport&)> on_view;
    std::function<void(std::size_t frame, double seconds)> on_frame;
};
RenderReport renderToFolder(const FolderRender& request, const RenderOptions& options);

// The trace's poses of the rendered frames (line start + k for output frame k; the first line
// for a still render); refused when the trace ends before the last of them.
[[nodiscard]] std::vector<Pose> posesOfFrames(const std::vector<Pose>& trace, FrameRange frames);

// The report as `odibr render` writes it to report.json.
[[nodiscard]] std::string reportJson(const RenderReport& report);

// Each view as the six faces of its cubemap, at the view's angular resolution, named
// <Name>_px, _nx, _py, _ny, _pz, _nz.
[[nodiscard]] std::vector<CameraEntry> cubemapFacesOf(const std::vector<CameraEntry>& views);

}  // namespace odibr
