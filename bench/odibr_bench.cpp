// Google Benchmark kernels of odibr's rendering path on one light field: surfel building,
// scene builds, the first-hit queries alone, full ray renders and forward warps.
//
// The light field is $ODIBR_BENCH_LIGHTFIELD, else data/classroom_front. The view is its first
// ground-truth view (DIR/gt) when it has one, else a camera at the rig centre looking along
// the first input's axis. Wall-clock time is what counts: the renderers run on every core.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>

#include "data.h"
#include "machine.h"
#include "odibr/disk_window.h"
#include "odibr/lightfield.h"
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

RaySettings raySettings(int edge_samples) {
    RaySettings settings;
    settings.blend.window = {Falloff::Gaussian, sample().radius};
    settings.edge_samples_per_axis = edge_samples;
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

}  // namespace
}  // namespace odibr::bench

BENCHMARK_MAIN();
