// odibr info DIR: validates a light field and describes it.

#include <algorithm>
#include <cstdio>
#include <limits>

#include "commands.h"
#include "odibr/camera_convert.h"
#include "odibr/lightfield.h"

namespace odibr::cli {

Subcommand addInfo(CLI::App& app) {
    auto* sub = app.add_subcommand("info", "Validate a light field and print its cameras");
    auto dir = std::make_shared<std::string>();
    sub->add_option("LIGHTFIELD", *dir, "Folder with cameras.json (or the JSON file)")->required();
    return {sub, [dir]() {
                const LightField lf = loadLightField(*dir);
                std::printf("%s: %zu cameras\n", lf.dir.string().c_str(), lf.views.size());
                std::printf("%-16s %-15s %-11s %-28s %-24s %-15s %-15s %s\n", "name", "projection",
                            "resolution", "position (m)", "yaw pitch roll (deg)", "declared depth",
                            "observed depth", "invalid");
                for (const View& v : lf.views) {
                    const Camera& c = v.camera();
                    float lo = std::numeric_limits<float>::infinity(), hi = 0;
                    for (float z : v.depth.pixels) {
                        if (z > 0) lo = std::min(lo, z), hi = std::max(hi, z);
                    }
                    const YawPitchRoll a = mpegFromWorldFromCamera(c.R_wc);
                    std::printf(
                        "%-16s %-15s %5dx%-5d %8.4f %8.4f %8.4f   %7.2f %7.2f %7.2f  "
                        "%6.3f-%-8.3f %6.3f-%-8.3f %zu\n",
                        c.name.c_str(),
                        c.projection == Projection::Perspective ? "perspective" : "equirect",
                        c.width, c.height, c.C.x(), c.C.y(), c.C.z(), a.yaw_deg, a.pitch_deg,
                        a.roll_deg, c.depth_near, c.depth_far, hi > 0 ? lo : 0.0f, hi,
                        v.invalid_depth);
                }
                const auto cameras = lf.cameras();
                const Vec3d centre = rigCentre(cameras);
                std::printf("rig centre: %.6f %.6f %.6f m\n", centre.x(), centre.y(), centre.z());
                std::printf("median neighbour spacing: %.6f m\n", medianNeighbourSpacing(cameras));
                return 0;
            }};
}

}  // namespace odibr::cli
