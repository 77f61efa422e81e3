// Equirectangular views as six cube faces, for renderers whose disk windows face one way.

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "odibr/cube_faces.h"
#include "odibr/depth_codec.h"
#include "odibr/play.h"

namespace odibr {

namespace {

// Bilinear colour at a continuous pixel; longitude wraps around a full-sphere image.
void sampleColour(const View& erp, const Vec2d& px, float* rgb) {
    const Camera& cam = erp.camera();
    const double fx = px.x() - 0.5, fy = std::clamp(px.y() - 0.5, 0.0, cam.height - 1.0);
    const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
    const double ax = fx - x0, ay = fy - y0;
    const auto column = [&](int x) {
        return cam.hasFullLongitude() ? (x % cam.width + cam.width) % cam.width
                                      : std::clamp(x, 0, cam.width - 1);
    };
    const int xs[2] = {column(x0), column(x0 + 1)};
    const int ys[2] = {y0, std::min(y0 + 1, cam.height - 1)};
    for (int c = 0; c < 3; ++c) {
        double v = 0;
        for (int j = 0; j < 2; ++j) {
            for (int i = 0; i < 2; ++i) {
                v += (i ? ax : 1 - ax) * (j ? ay : 1 - ay) * erp.color.at(xs[i], ys[j], c);
            }
        }
        rgb[c] = float(v);
    }
}

}  // namespace

std::vector<View> cubeFacesOf(const View& erp) {
    const Camera& source = erp.camera();
    const int size = cubeFaceSize(source);
    std::vector<View> faces;
    for (const Camera& face : cubeFaceCameras(source, size)) {
        View v;
        v.entry = erp.entry;
        v.entry.camera = face;
        v.entry.depth_is_distance = false;
        const Camera& cam = v.entry.camera;
        v.color = Image(size, size, 3);
        v.depth = Image(size, size, 1);
        tbb::parallel_for(0, size, [&](int y) {
            for (int x = 0; x < size; ++x) {
                const Vec3d d = cam.rayDirection({x + 0.5, y + 0.5});
                const auto px = source.projectCamera(source.R_wc.transpose() * d);
                if (!px) continue;
                sampleColour(erp, *px, &v.color.pixels[v.color.index(x, y)]);
                const int sx = std::clamp(int(px->x()), 0, source.width - 1);
                const int sy = std::clamp(int(px->y()), 0, source.height - 1);
                const float distance = erp.depth.at(sx, sy);
                // Planar depth along the face's axis.
                v.depth.at(x, y) = distance > 0 ? float(distance * d.dot(cam.axis())) : 0.0f;
            }
        });
        for (const float z : v.depth.pixels) v.invalid_depth += !isValidDepth(z);
        faces.push_back(std::move(v));
    }
    return faces;
}

}  // namespace odibr
