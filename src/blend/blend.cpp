#include "odibr/blend.h"

#include "odibr/depth_codec.h"

namespace odibr {

bool sameSurfaceAlong(const Image& depth, int x, int y, int dx, int dy, float threshold) {
    const float z = depth.at(x, y), next = depth.at(x + dx, y + dy);
    if (sameSurface(z, next, threshold)) return true;
    const auto valid = [&](int px, int py) {
        return px >= 0 && py >= 0 && px < depth.width && py < depth.height &&
               isValidDepth(depth.at(px, py));
    };
    if (!valid(x - dx, y - dy) || !valid(x + 2 * dx, y + 2 * dy)) return false;
    return inverseDepthsCollinear(depth.at(x - dx, y - dy), z, next) &&
           inverseDepthsCollinear(z, next, depth.at(x + 2 * dx, y + 2 * dy));
}

bool touchesDepthEdge(const Image& depth, int x, int y, float threshold) {
    for (int ny = y - 1; ny <= y + 1; ++ny) {
        for (int nx = x - 1; nx <= x + 1; ++nx) {
            if (nx < 0 || ny < 0 || nx >= depth.width || ny >= depth.height) continue;
            if (!isValidDepth(depth.at(nx, ny)) ||
                !sameSurfaceAlong(depth, x, y, nx - x, ny - y, threshold))
                return true;
        }
    }
    return false;
}

}  // namespace odibr
