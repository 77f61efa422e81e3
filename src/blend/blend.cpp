#include "odibr/blend.h"

#include "odibr/depth_codec.h"

namespace odibr {

bool touchesDepthEdge(const Image& depth, int x, int y, float threshold) {
    const float z = depth.at(x, y);
    for (int ny = y - 1; ny <= y + 1; ++ny) {
        for (int nx = x - 1; nx <= x + 1; ++nx) {
            if (nx < 0 || ny < 0 || nx >= depth.width || ny >= depth.height) continue;
            const float zn = depth.at(nx, ny);
            if (!isValidDepth(zn) || !sameSurface(z, zn, threshold)) return true;
        }
    }
    return false;
}

}  // namespace odibr
