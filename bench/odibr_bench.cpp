// Google Benchmark kernels of odibr's rendering path on one light field: surfel building,
// scene builds, the first-hit queries alone, full ray renders and forward warps; and the surfel
// primitives Embree could trace (the renderer's oriented discs against quads, single rays against
// packets), which is why the renderer uses discs and single rays.
//
// The light field is $ODIBR_BENCH_LIGHTFIELD, else data/classroom_front. The view is its first
// ground-truth view (DIR/gt) when it has one, else a camera at the rig centre looking along
// the first input's axis. Wall-clock time is what counts: the renderers run on every core.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <vector>

#include "data.h"
#include "machine.h"
#include "odibr/disk_window.h"
#include "odibr/lightfield.h"
#include "ray/embree_scene.h"
#include "ray/ray_renderer.h"
#include "ray/surfels.h"
#include "warp/forward_warper.h"

namespace odibr::bench {
namespace {

struct Sample {
    std::shared_ptr<const LightField> light_field;
    Camera view;
    Vec3d origin;
    double radius = 0;  // auto radius (gaussian) for the view
};

Sample loadSample() {
    Sample out;
    const auto dir = findLightField("ODIBR_BENCH_LIGHTFIELD", {"data/classroom_front"});
    out.light_field = std::make_shared<const LightField>(loadLightField(dir));
    const std::vector<Camera> cameras = out.light_field->cameras();
    out.origin = rigCentre(cameras);
    if (const auto gt = gtFolderOf(dir)) {
        out.view = readCameraList(cameraFileOf(*gt)).cameras.front().camera;
    } else {
        out.view = cameras.front();
        out.view.name = "centre";
        out.view.C = out.origin;
    }
    out.radius = chooseAutoRadius(cameras, {out.view}, Falloff::Gaussian).radius;
    std::fprintf(stderr, "light field %s: %zu views, view %s %dx%d, radius %.4f m\n",
                 dir.string().c_str(), out.light_field->views.size(), out.view.name.c_str(),
                 out.view.width, out.view.height, out.radius);
    return out;
}

const Sample& sample() {
    static const Sample s = [] {
        try {
            return loadSample();
        } catch (const std::exception& e) {
            std::fprintf(stderr, "odibr_bench: error: %s\n", e.what());
            std::exit(2);
        }
    }();
    return s;
}

// n × n colour rays per edge pixel over the default sub-pixel band; 1: the centre rays alone.
RaySettings raySettings(int edge_samples) {
    RaySettings settings;
    settings.blend.window = {Falloff::Gaussian, sample().radius};
    settings.edge_samples_per_axis = edge_samples;
    if (edge_samples == 1) settings.edge_subdivision = 1;
    return settings;
}

// One prepared ray renderer per edge-sample setting, shared by the kernels that render.
const RayRenderer& preparedRenderer(int edge_samples) {
    static std::map<int, std::unique_ptr<RayRenderer>> renderers;
    auto& renderer = renderers[edge_samples];
    if (!renderer) {
        renderer = std::make_unique<RayRenderer>(sample().light_field, raySettings(edge_samples));
        renderer->prepare({sample().view});
    }
    return *renderer;
}

// CPU time of the whole process (every thread) per iteration between construction and stop():
// far steadier than wall time on a machine that others share.
class ProcessCpu {
  public:
    explicit ProcessCpu(benchmark::State& state) : m_state(state), m_start(cpuSeconds()) {}
    void stop() {
        m_state.counters["cpu_ms"] =
            benchmark::Counter(1e3 * (cpuSeconds() - m_start), benchmark::Counter::kAvgIterations);
    }

  private:
    benchmark::State& m_state;
    double m_start;
};

void perViewCounters(benchmark::State& state) {
    const double pixels = double(sample().view.width) * sample().view.height;
    state.counters["rays/s"] =
        benchmark::Counter(pixels, benchmark::Counter::kIsIterationInvariantRate);
}

// Surfels of one input view (centres, normals, radii, edge map).
void BM_BuildSurfels(benchmark::State& state) {
    const View& view = sample().light_field->views.front();
    std::size_t surfels = 0, bytes = 0;
    ProcessCpu cpu(state);
    for (auto _ : state) {
        const SurfelSet set = buildSurfels(view, sample().origin);
        surfels = set.size();
        bytes = set.bytes();
        benchmark::DoNotOptimize(set.centres.data());
    }
    cpu.stop();
    state.counters["surfels/s"] =
        benchmark::Counter(double(surfels), benchmark::Counter::kIsIterationInvariantRate);
    state.counters["B/surfel"] = double(bytes) / double(std::max<std::size_t>(surfels, 1));
}
BENCHMARK(BM_BuildSurfels)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.5);

// Every input's surfel scene (surfels and Embree BVH), as a renderer builds them for views
// that activate all of them; includes creating the Embree device.
void BM_SceneBuild(benchmark::State& state) {
    const std::vector<Camera> all = sample().light_field->cameras();
    RenderStats stats;
    const double cpu_start = cpuSeconds();
    ProcessCpu cpu(state);
    for (auto _ : state) {
        RayRenderer renderer(sample().light_field, raySettings(3));
        renderer.prepare(all);
        stats = renderer.stats();
    }
    cpu.stop();
    // The rate two fully used cores would reach at this CPU cost: steadier than wall time on a
    // shared machine.
    const double cpu_per_build = (cpuSeconds() - cpu_start) / double(state.iterations());
    state.counters["surfels/s_2cores"] = 2.0 * double(stats.surfels) / cpu_per_build;
    state.counters["scenes"] = double(stats.scene_builds);
    state.counters["surfels/s"] =
        benchmark::Counter(double(stats.surfels), benchmark::Counter::kIsIterationInvariantRate);
    state.counters["B/surfel"] =
        double(stats.scene_bytes_peak) / double(std::max<std::size_t>(stats.surfels, 1));
}
BENCHMARK(BM_SceneBuild)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

// The auto radius: median spacing and the coverage check on a sample of the view's rays.
void BM_AutoRadius(benchmark::State& state) {
    const std::vector<Camera> cameras = sample().light_field->cameras();
    ProcessCpu cpu(state);
    for (auto _ : state) {
        benchmark::DoNotOptimize(
            chooseAutoRadius(cameras, {sample().view}, Falloff::Gaussian).radius);
    }
    cpu.stop();
}
BENCHMARK(BM_AutoRadius)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.3);

// The first-hit queries of a render alone: active cameras per ray and one Embree query each.
void BM_TraceOnly(benchmark::State& state) {
    const RayRenderer& renderer = preparedRenderer(1);
    const RenderStats before = renderer.stats();
    ProcessCpu cpu(state);
    for (auto _ : state) benchmark::DoNotOptimize(renderer.traceOnly(sample().view));
    cpu.stop();
    const RenderStats after = renderer.stats();
    const double rays = double(after.rays - before.rays);
    const double queries = double(after.bvh_queries - before.bvh_queries);
    const double active = double(after.camera_rays - before.camera_rays);
    perViewCounters(state);
    state.counters["queries/s"] = benchmark::Counter(queries / double(state.iterations()),
                                                     benchmark::Counter::kIsIterationInvariantRate);
    state.counters["active/ray"] = rays > 0 ? active / rays : 0;
    state.counters["queries/ray"] = rays > 0 ? queries / rays : 0;
}
BENCHMARK(BM_TraceOnly)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.5);

// A full render (trace, colour sampling, blending); arg = colour rays per axis on depth edges.
void BM_RayRender(benchmark::State& state) {
    const RayRenderer& renderer = preparedRenderer(int(state.range(0)));
    ProcessCpu cpu(state);
    for (auto _ : state) {
        const Film film = renderer.render(sample().view);
        benchmark::DoNotOptimize(film.rgb.pixels.data());
    }
    cpu.stop();
    perViewCounters(state);
}
BENCHMARK(BM_RayRender)
    ->ArgName("edge")
    ->Arg(1)
    ->Arg(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.5);

// The forward-warping baseline; arg = rounding (0 nearest, 1 four, 2 hybrid).
void BM_ForwardWarp(benchmark::State& state) {
    const Rounding rounding = Rounding(state.range(0));
    BlendSettings blend;
    blend.window = {Falloff::Gaussian, sample().radius};
    const ForwardWarper warper(sample().light_field, blend, rounding);
    ProcessCpu cpu(state);
    for (auto _ : state) {
        const Film film = warper.render(sample().view);
        benchmark::DoNotOptimize(film.rgb.pixels.data());
    }
    cpu.stop();
    state.SetLabel(roundingName(rounding));
    perViewCounters(state);
    std::size_t input_pixels = 0;
    for (const View& v : sample().light_field->views) input_pixels += v.depth.pixelCount();
    state.counters["rig_px/s"] =
        benchmark::Counter(double(input_pixels), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ForwardWarp)
    ->ArgName("rounding")
    ->DenseRange(0, 2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.5);

// --- Surfel primitives -------------------------------------------------------------------------
// The first input's surfels as the renderer builds them (SurfelScene: oriented discs), against
// the same discs as quads in their planes (side 2r, a filter keeping only hits within r of the
// centre: the same first hits), traced along the view's 2 × 2 sub-pixel rays per pixel (rays that
// miss the input's surfels cost little and count too) one at a time, and as packets of each
// pixel's 4 (the most coherent packets the renderer could form: its stratified edge rays).

const EmbreeDevice& primitiveDevice() {
    static const EmbreeDevice device;
    return device;
}

const SurfelSet& primitiveSurfels() {
    static const SurfelSet surfels =
        buildSurfels(sample().light_field->views.front(), sample().origin);
    return surfels;
}

// Quad corners in each disc's plane, 4 per surfel (xyz + pad).
std::vector<float> discQuads(const SurfelSet& surfels) {
    std::vector<float> corners(16 * surfels.size() + 4, 0.0f);
    for (std::size_t i = 0; i < surfels.size(); ++i) {
        const Vec3f n = surfels.normal(i), c = surfels.centre(i);
        const Vec3f helper = std::abs(n.x()) < 0.9f ? Vec3f::UnitX() : Vec3f::UnitY();
        const Vec3f u = n.cross(helper).normalized(), v = n.cross(u);
        const float r = surfels.radius(i);
        const float su[4] = {-1, 1, 1, -1}, sv[4] = {-1, -1, 1, 1};
        for (int k = 0; k < 4; ++k) {
            const Vec3f p = c + r * (su[k] * u + sv[k] * v);
            for (int a = 0; a < 3; ++a) corners[16 * i + 4 * k + a] = p[a];
        }
    }
    return corners;
}

// Keeps a quad's hit only inside its disc.
void keepHitsInsideDisc(const RTCFilterFunctionNArguments* args) {
    const SurfelSet& surfels = *static_cast<const SurfelSet*>(args->geometryUserPtr);
    for (unsigned k = 0; k < args->N; ++k) {
        if (args->valid[k] != -1) continue;
        const unsigned prim = RTCHitN_primID(args->hit, args->N, k);
        const float t = RTCRayN_tfar(args->ray, args->N, k);
        const Vec3f o(RTCRayN_org_x(args->ray, args->N, k), RTCRayN_org_y(args->ray, args->N, k),
                      RTCRayN_org_z(args->ray, args->N, k));
        const Vec3f d(RTCRayN_dir_x(args->ray, args->N, k), RTCRayN_dir_y(args->ray, args->N, k),
                      RTCRayN_dir_z(args->ray, args->N, k));
        const float r = surfels.radius(prim);
        if ((o + t * d - surfels.centre(prim)).squaredNorm() > r * r) args->valid[k] = 0;
    }
}

enum class Primitive { Disc, Quad };

// The first input's surfels as one kind of primitive, on the shared device.
class PrimitiveScene {
  public:
    // `quads`: discQuads() of the surfels, for Primitive::Quad.
    PrimitiveScene(Primitive primitive, const std::vector<float>& quads) {
        const EmbreeDevice& device = primitiveDevice();
        const SurfelSet& surfels = primitiveSurfels();
        if (primitive == Primitive::Disc) {
            m_discs = std::make_unique<SurfelScene>(device, surfels);
            return;
        }
        m_quads.reset(rtcNewScene(device.handle()));
        const GeometryOwner geometry(rtcNewGeometry(device.handle(), RTC_GEOMETRY_TYPE_QUAD));
        const std::size_t n = surfels.size();
        rtcSetSharedGeometryBuffer(geometry.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                   quads.data(), 0, 4 * sizeof(float), 4 * n);
        auto* index = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
            geometry.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4, 4 * sizeof(unsigned), n));
        for (unsigned i = 0; i < 4 * n; ++i) index[i] = i;
        rtcSetGeometryUserData(geometry.get(), const_cast<SurfelSet*>(&surfels));
        rtcSetGeometryIntersectFilterFunction(geometry.get(), &keepHitsInsideDisc);
        rtcCommitGeometry(geometry.get());
        rtcAttachGeometry(m_quads.get(), geometry.get());
        rtcCommitScene(m_quads.get());
        device.check("build the quad scene");
    }

    [[nodiscard]] RTCScene handle() const { return m_discs ? m_discs->handle() : m_quads.get(); }

  private:
    std::unique_ptr<SurfelScene> m_discs;
    SceneOwner m_quads;
};

std::vector<float> quadsFor(Primitive primitive) {
    return primitive == Primitive::Quad ? discQuads(primitiveSurfels()) : std::vector<float>{};
}

// arg: 0 discs, 1 quads. Per build of the first input's scene (a disc build copies the surfel
// set first, as SurfelScene takes its own).
void BM_PrimitiveBuild(benchmark::State& state) {
    const Primitive primitive = Primitive(state.range(0));
    const std::vector<float> quads = quadsFor(primitive);
    ProcessCpu cpu(state);
    for (auto _ : state) PrimitiveScene scene(primitive, quads);
    cpu.stop();
    state.SetLabel(primitive == Primitive::Disc ? "oriented discs" : "quads + disc filter");
    state.counters["prims/s"] = benchmark::Counter(double(primitiveSurfels().size()),
                                                   benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_PrimitiveBuild)
    ->ArgName("quads")
    ->DenseRange(0, 1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.3);

// Sub-pixel ray k of 4 through pixel (x, y) of the view, from the rig-centred origin.
void subPixelRay(int x, int y, int k, Vec3f& org, Vec3f& dir) {
    const Camera& view = sample().view;
    org = (view.C - sample().origin).cast<float>();
    dir = view.rayDirection({x + 0.25 + 0.5 * (k % 2), y + 0.25 + 0.5 * (k / 2)}).cast<float>();
}

// Hits of pixel (x, y)'s 4 sub-pixel rays, one query each.
int traceSingly(RTCScene scene, int x, int y) {
    int hits = 0;
    for (int k = 0; k < 4; ++k) {
        Vec3f o, d;
        subPixelRay(x, y, k, o, d);
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        RTCRayHit rh{};
        rh.ray = {o.x(), o.y(), o.z(),    0.0f,        d.x(), d.y(),
                  d.z(), 0.0f,  INFINITY, 0xFFFFFFFFu, 0,     0};
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene, &context, &rh);
        hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    }
    return hits;
}

// Hits of pixel (x, y)'s 4 sub-pixel rays, as one packet.
int traceAsPacket(RTCScene scene, int x, int y) {
    alignas(16) RTCRayHit4 rh{};
    alignas(16) const int valid[4] = {-1, -1, -1, -1};
    for (int k = 0; k < 4; ++k) {
        Vec3f o, d;
        subPixelRay(x, y, k, o, d);
        rh.ray.org_x[k] = o.x(), rh.ray.org_y[k] = o.y(), rh.ray.org_z[k] = o.z();
        rh.ray.dir_x[k] = d.x(), rh.ray.dir_y[k] = d.y(), rh.ray.dir_z[k] = d.z();
        rh.ray.tfar[k] = INFINITY;
        rh.ray.mask[k] = 0xFFFFFFFFu;
        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    }
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcIntersect4(valid, scene, &context, &rh);
    int hits = 0;
    for (int k = 0; k < 4; ++k) hits += rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
    return hits;
}

// args: quads (0 discs, 1 quads), packets (0 single rays, 1 packets of 4). First hits of the
// view's 4 sub-pixel rays per pixel in the first input's scene; hits/ray tells that the
// primitives agree.
void BM_PrimitiveTrace(benchmark::State& state) {
    const Primitive primitive = Primitive(state.range(0));
    const bool packets = state.range(1) != 0;
    const std::vector<float> quads = quadsFor(primitive);
    const PrimitiveScene scene(primitive, quads);
    const Camera& view = sample().view;
    std::size_t hits = 0;
    ProcessCpu cpu(state);
    for (auto _ : state) {
        hits = 0;
        for (int y = 0; y < view.height; ++y) {
            for (int x = 0; x < view.width; ++x) {
                hits += packets ? traceAsPacket(scene.handle(), x, y)
                                : traceSingly(scene.handle(), x, y);
            }
        }
        benchmark::DoNotOptimize(hits);
    }
    cpu.stop();
    const double rays = 4.0 * view.width * view.height;
    state.SetLabel(std::string(primitive == Primitive::Disc ? "discs" : "quads") +
                   (packets ? ", packets of 4" : ", single rays"));
    state.counters["rays/s"] =
        benchmark::Counter(rays, benchmark::Counter::kIsIterationInvariantRate);
    state.counters["hits/ray"] = double(hits) / rays;
}
BENCHMARK(BM_PrimitiveTrace)
    ->ArgNames({"quads", "packets"})
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.3);

}  // namespace
}  // namespace odibr::bench

BENCHMARK_MAIN();
