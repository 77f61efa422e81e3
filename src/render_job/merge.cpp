// The merge of a render job: its parts assembled into whole views, written as one process
// writes them.

#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <system_error>

#include "job.h"
#include "odibr/atomic_file.h"
#include "odibr/error.h"
#include "parts.h"

namespace odibr {

namespace fs = std::filesystem;

namespace {

// Every part of the job is there and of its tile's size (by its header), before any view is
// written; else how many are missing and the first.
void requireEveryPart(const PlannedRenderJob& job, const fs::path& dir) {
    std::size_t missing = 0;
    std::string first;
    for (std::size_t i = 0; i < job.partCount(); ++i) {
        const fs::path file = job.partFile(dir, i);
        if (!fs::exists(file)) {
            if (missing++ == 0) first = job.partName(i);
            continue;
        }
        const PartId id = job.part(i);
        const Camera& view = job.views[id.view].camera;
        const PixelRect rect = tileRect(job.tiles, view.width, view.height, id.tile);
        checkPart(file, rect.width(), rect.height());
    }
    if (missing > 0) {
        throw Error((dir / kPartsFolder).string(), "parts", first,
                    std::to_string(missing) + " of " + std::to_string(job.partCount()) +
                        " parts are not finished yet (the first is named); run the shards that "
                        "render them");
    }
}

}  // namespace

std::size_t mergeRenderJob(const fs::path& dir) {
    const PlannedRenderJob job = readRenderJob(dir);
    const std::size_t views = job.views.size() * job.frameCount();
    const fs::path parts = dir / kPartsFolder;
    if (!fs::exists(parts) && fs::exists(dir / "cameras.json")) return views;  // merged before
    requireEveryPart(job, dir);

    ViewOutput output(dir, job.views, job.layout, job.cameras_json);
    nlohmann::json reports = nlohmann::json::array();
    // What the parts' own reports say (absent from parts rendered before they were written).
    const auto partReport = [&](std::size_t i) -> std::optional<nlohmann::json> {
        const fs::path file = job.partReportFile(dir, i);
        if (!fs::exists(file)) return std::nullopt;
        std::ifstream in(file);
        return nlohmann::json::parse(in, nullptr, false);
    };
    std::optional<double> radius;
    std::size_t index = 0;  // of the first part of the next view
    for (std::size_t k = 0; k < job.frameCount(); ++k) {
        const std::vector<Camera> moved = job.viewsOfFrame(k);
        for (std::size_t v = 0; v < moved.size(); ++v) {
            const Camera& view = moved[v];
            Film film(view.width, view.height);
            double seconds = 0;
            bool timed = true;  // every part of the view has its seconds
            for (int t = 0; t < job.tiles.count(); ++t, ++index) {
                const PixelRect rect = tileRect(job.tiles, view.width, view.height, t);
                pasteFilm(film, readPart(job.partFile(dir, index), rect.width(), rect.height()),
                          rect);
                const auto part = partReport(index);
                const bool known = part && part->is_object() && part->contains("seconds");
                timed = timed && known;
                if (known) seconds += (*part)["seconds"].get<double>();
                if (k == 0 && !radius && known) radius = (*part)["radius"].get<double>();
            }
            // As one process does: holes filled on the whole view, the mask left as rendered.
            const std::size_t filled = job.inpaint == Inpaint::Depth ? fillHoles(film) : 0;
            output.write(k, v, view, film);
            if (k == 0) {
                reports.push_back({{"name", view.name}, {"hole_fraction", film.holeFraction()}});
                if (timed) reports.back()["seconds"] = seconds;
                if (job.inpaint != Inpaint::None) reports.back()["filled_pixels"] = filled;
            }
        }
    }
    output.commit();
    nlohmann::json render = job.definition.at("render");
    // The radius the first frame's parts were rendered with where the job left it to auto.
    if (radius) render["radius"] = *radius;
    const nlohmann::json report = {
        {"render", render},
        {"radius_auto", !(job.definition.at("render").at("radius").get<double>() > 0)},
        {"parts", job.partCount()},
        {"tiles", job.definition.at("tiles")},
        {"frames", job.frameCount()},
        {"views", reports}};
    writeTextAtomically(dir / "report.json", report.dump(1) + "\n");
    std::error_code ignored;
    fs::remove_all(parts, ignored);
    return views;
}

}  // namespace odibr
