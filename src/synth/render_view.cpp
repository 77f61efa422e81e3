// One synthetic view: jittered stratified colour samples and an exact depth ray per pixel.

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "hash.h"
#include "odibr/error.h"
#include "odibr/synth.h"

namespace odibr {

void renderView(const SynthScene& scene, const Camera& camera, int samples, Image& color,
                Image& depth) {
    if (samples < 1) throw Error("", "samples", std::to_string(samples), "expected >= 1");
    color = Image(camera.width, camera.height, 3);
    depth = Image(camera.width, camera.height, 1);
    const bool planar = camera.projection == Projection::Perspective;
    const Vec3d axis = camera.axis();
    tbb::parallel_for(tbb::blocked_range<int>(0, camera.height), [&](const auto& rows) {
        for (int row = rows.begin(); row != rows.end(); ++row) {
            for (int col = 0; col < camera.width; ++col) {
                const Vec3d centre_dir = camera.rayDirection({col + 0.5, row + 0.5});
                const auto hit = scene.intersect(camera.C, centre_dir);
                depth.at(col, row) =
                    hit ? float(planar ? hit->t * centre_dir.dot(axis) : hit->t) : 0.0f;

                Vec3d sum = Vec3d::Zero();
                if (samples == 1) {
                    sum = scene.radiance(camera.C, centre_dir);
                } else {
                    for (int k = 0; k < samples * samples; ++k) {
                        // Jitter from a hash of (pixel, sample): the same image on any
                        // number of threads.
                        const std::uint64_t h = synth::mix(col, row, k);
                        const double jx = synth::unitInterval(h);
                        const double jy = synth::unitInterval(synth::mix(h));
                        const Vec2d px(col + (k % samples + jx) / samples,
                                       row + (k / samples + jy) / samples);
                        sum += scene.radiance(camera.C, camera.rayDirection(px));
                    }
                    sum /= double(samples * samples);
                }
                for (int c = 0; c < 3; ++c) color.at(col, row, c) = float(sum[c]);
            }
        }
    });
}

}  // namespace odibr
