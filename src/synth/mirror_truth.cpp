// Truth for view-dependent rendering: the unfolded depth of reflections and the mirror mask.

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "odibr/synth.h"

namespace odibr {

void renderMirrorTruth(const SynthScene& scene, const Camera& camera, Image& virtual_depth,
                       Image& mirror_mask) {
    virtual_depth = Image(camera.width, camera.height, 1);
    mirror_mask = Image(camera.width, camera.height, 1);
    const bool planar = camera.projection == Projection::Perspective;
    const Vec3d axis = camera.axis();
    tbb::parallel_for(tbb::blocked_range<int>(0, camera.height), [&](const auto& rows) {
        for (int row = rows.begin(); row != rows.end(); ++row) {
            for (int col = 0; col < camera.width; ++col) {
                const Vec3d dir = camera.rayDirection({col + 0.5, row + 0.5});
                const SynthScene::Path path = scene.trace(camera.C, dir);
                // Reflections keep the path length, so the surface seen in a mirror sits
                // `length` along the first ray: where a reprojection must put it.
                virtual_depth.at(col, row) =
                    path.surface ? float(planar ? path.length * dir.dot(axis) : path.length) : 0.0f;
                mirror_mask.at(col, row) = path.mirrors > 0 ? 1.0f : 0.0f;
            }
        }
    });
}

}  // namespace odibr
