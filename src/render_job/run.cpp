// Running a render job: in one process, as a shard, or across MPI ranks.

#include <chrono>
#include <exception>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "cluster/mpi_share.h"
#include "cluster/progress.h"
#include "job.h"
#include "odibr/atomic_file.h"
#include "odibr/error.h"
#include "odibr/interrupt.h"
#include "odibr/lightfield.h"
#include "parts.h"
#include "render/frame_renderer.h"

namespace odibr {

namespace fs = std::filesystem;

namespace {

// How far a pixel's render reaches into its neighbours: its depth-edge band is found from
// depths two pixels away and its sub-pixels' edges from the band one pixel further, in both
// layers. A tile is rendered with this margin, so that its pixels equal the whole view's.
constexpr int kTileMargin = 8;

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::vector<std::uint8_t> maskAround(const PixelRect& rect, int width, int height) {
    std::vector<std::uint8_t> mask(std::size_t(width) * height, 0);
    for (int y = std::max(0, rect.y0 - kTileMargin); y < std::min(height, rect.y1 + kTileMargin);
         ++y) {
        for (int x = std::max(0, rect.x0 - kTileMargin); x < std::min(width, rect.x1 + kTileMargin);
             ++x) {
            mask[std::size_t(y) * width + x] = 1;
        }
    }
    return mask;
}

// Renders parts one at a time, keeping the inputs and renderer of the frame they belong to.
class PartRenderer {
  public:
    // `pending` (may be empty) are the parts this process will render: the views of a frame's
    // parts among them get their scenes ahead, when the frame is loaded.
    PartRenderer(const PlannedRenderJob& job, const RenderJob& request,
                 const RenderOptions& options, std::vector<std::size_t> pending)
        : m_job(job), m_request(request), m_options(options), m_pending(std::move(pending)) {}

    void render(std::size_t index) {
        const PartId id = m_job.part(index);
        if (m_frame != id.frame) load(id.frame);
        const auto start = std::chrono::steady_clock::now();
        const Camera& view = m_views[id.view];
        const Renderer& renderer = *m_renderer.renderer;
        Film tile;
        if (m_job.tiles.whole()) {
            tile = renderer.render(view);
        } else {
            const PixelRect rect = tileRect(m_job.tiles, view.width, view.height, id.tile);
            tile = cropFilm(renderer.renderPixels(view, maskAround(rect, view.width, view.height)),
                            rect);
        }
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        // The report first: a part whose image is there has its report too.
        const nlohmann::json report = {{"seconds", seconds}, {"radius", m_radius}};
        writeTextAtomically(m_job.partReportFile(m_request.folder.out, index),
                            report.dump() + "\n");
        writePart(m_job.partFile(m_request.folder.out, index), tile);
    }

  private:
    void load(std::size_t frame) {
        const FolderRender& folder = m_request.folder;
        m_renderer = {};
        auto light_field = std::make_shared<LightField>(
            loadLightField(folder.light_field, folder.inputs,
                           m_job.frames.count > 0 ? m_job.frames.start + frame : 0));
        (void)conditionInputs(*light_field, m_options);
        m_views = m_job.viewsOfFrame(frame);
        // The radius is chosen for all the frame's views, as one process chooses it.
        RenderReport report;
        m_renderer = frameRenderer(report, std::move(light_field), m_views, m_options);
        m_radius = report.radius.radius;
        std::set<std::size_t> needed;
        for (const std::size_t i : m_pending) {
            if (m_job.part(i).frame == frame) needed.insert(m_job.part(i).view);
        }
        std::vector<Camera> ahead;
        for (const std::size_t v : needed) ahead.push_back(m_views[v]);
        m_renderer.renderer->prepare(ahead);
        m_frame = frame;
    }

    const PlannedRenderJob& m_job;
    const RenderJob& m_request;
    const RenderOptions& m_options;
    std::vector<std::size_t> m_pending;
    std::optional<std::size_t> m_frame;
    std::vector<Camera> m_views;
    FrameRenderer m_renderer;
    double m_radius = 0;
};

// What a folder holds of a job, and what is left to render.
struct Prepared {
    bool merged = false;  // the views are written and the parts gone
    ShardRange range;
    std::vector<std::size_t> pending;
};

// Creates DIR, claims its job file and finds the share's parts still to render, removing
// what a killed process left of them.
Prepared prepareFolder(const PlannedRenderJob& job, const fs::path& dir, const Shard& shard) {
    const bool earlier = fs::exists(dir / kRenderJobFile);
    fs::create_directories(dir);
    claimRenderJob(dir, job);
    Prepared prepared;
    const fs::path parts = dir / kPartsFolder;
    if (earlier && !fs::exists(parts) && fs::exists(dir / "cameras.json")) {
        prepared.merged = true;
        return prepared;
    }
    fs::create_directories(parts);
    prepared.range = shardRange(shard, job.partCount());
    std::set<std::string> names;
    for (std::size_t i = prepared.range.first; i < prepared.range.last; ++i) {
        if (fs::exists(job.partFile(dir, i))) continue;
        prepared.pending.push_back(i);
        names.insert(job.partName(i));
    }
    // What a killed process left while writing these parts; no other process writes them.
    removeTemporariesOf(parts, names);
    return prepared;
}

#ifdef ODIBR_HAVE_MPI

RenderJobSummary runWithMpi(const RenderJob& request, const RenderOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    MpiSession mpi;
    const bool root = mpi.rank() == 0;
    constexpr int kFine = 0, kFailed = 1, kMerged = 2;

    // Every rank plans; a bad input stops all of them before anything is written.
    PlannedRenderJob job;
    std::exception_ptr failure;
    try {
        job = planRenderJob(request, options);
    } catch (...) {
        failure = std::current_exception();
    }
    if (mpi.agree(failure ? kFailed : kFine)) {
        if (failure) std::rethrow_exception(failure);
        throw Error("", "mpirun", "", "another rank refused the job");
    }
    // Rank 0 checks the folder and finds the parts left to do.
    Prepared prepared;
    try {
        if (root) prepared = prepareFolder(job, request.folder.out, request.shard);
    } catch (...) {
        failure = std::current_exception();
    }
    const int state = mpi.fromRankZero(failure ? kFailed : prepared.merged ? kMerged : kFine);
    if (state == kFailed) {
        if (failure) std::rethrow_exception(failure);
        throw Error(request.folder.out.string(), "mpirun", "", "rank 0 refused the output folder");
    }
    RenderJobSummary summary;
    summary.report = root;
    summary.parts = job.partCount();
    if (state == kMerged) {
        summary.merged = true;
        summary.assigned = summary.skipped = summary.parts;
        return summary;
    }
    try {
        PartRenderer parts(job, request, options, {});
        const std::size_t share = prepared.range.last - prepared.range.first;
        Progress progress("render", "parts", share, share - prepared.pending.size(),
                          root && !request.quiet);
        summary.per_rank = shareOverRanks(
            mpi, prepared.pending, [&](std::size_t i) { parts.render(i); },
            [&](std::size_t, int) { progress.itemDone(); });
        if (root) progress.finish();
        mpi.barrier();  // every rank's parts are written
        if (root) {
            summary.assigned = prepared.range.last - prepared.range.first;
            summary.skipped = summary.assigned - prepared.pending.size();
            summary.rendered = prepared.pending.size();
            if (request.shard.whole()) {
                (void)mergeRenderJob(request.folder.out);
                summary.merged = true;
            }
        }
    } catch (const std::exception& e) {
        abortAll(e);
    }
    mpi.barrier();
    summary.seconds = secondsSince(start);
    return summary;
}

#else

RenderJobSummary runWithMpi(const RenderJob&, const RenderOptions&) {
    throw Error("", "mpirun", std::to_string(launchedRanks()) + " ranks",
                "this odibr was built without MPI; run one process per shard instead");
}

#endif

}  // namespace

RenderJobSummary runRenderJob(const RenderJob& request, const RenderOptions& options) {
    const fs::path& dir = request.folder.out;
    if (fs::exists(dir) && !fs::is_directory(dir)) {
        throw Error("", "out", dir.string(), "exists and is not a folder");
    }
    const auto limit = threadLimit(options.threads);
    if (launchedRanks() > 1) return runWithMpi(request, options);

    const auto start = std::chrono::steady_clock::now();
    const PlannedRenderJob job = planRenderJob(request, options);
    const Prepared prepared = prepareFolder(job, dir, request.shard);
    RenderJobSummary summary;
    summary.parts = job.partCount();
    if (prepared.merged) {
        summary.merged = true;
        summary.assigned = summary.skipped = summary.parts;
        return summary;
    }
    summary.assigned = prepared.range.last - prepared.range.first;
    summary.skipped = summary.assigned - prepared.pending.size();
    PartRenderer parts(job, request, options, prepared.pending);
    Progress progress("render", "parts", summary.assigned, summary.skipped, !request.quiet);
    for (const std::size_t i : prepared.pending) {
        throwIfInterrupted();
        parts.render(i);
        ++summary.rendered;
        progress.itemDone();
    }
    progress.finish();
    if (request.shard.whole()) {
        (void)mergeRenderJob(dir);
        summary.merged = true;
    }
    summary.seconds = secondsSince(start);
    return summary;
}

}  // namespace odibr
