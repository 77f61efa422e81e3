#pragma once
// Cubemaps: six 90° square perspective faces that share a centre and together see the whole
// sphere. The faces turn with the view they stand for: the front face looks along the view's
// forward direction and has the view's image up. A view looking along world +X with image up
// +Z (MPEG forward and up, as rig.h orients cameras) has faces looking along the world axes.
//
// Face order and names, in the view's MPEG frame (X forward, Y left, Z up):
//   <name>_px front, _nx back, _py left, _ny right, _pz up, _nz down.

#include <array>
#include <vector>

#include "odibr/camera.h"

namespace odibr {

struct CubeFace {
    const char* suffix;  // appended to the view's name
    Vec3d axis;          // the direction the face looks along, in the view's MPEG frame
};
// The six faces in file order.
[[nodiscard]] const std::array<CubeFace, 6>& cubeFaces();

// Pixels per face edge that keep a view's angular resolution at its centre (on the equator
// for an equirectangular view).
[[nodiscard]] int cubeFaceSize(const Camera& view);

// The six faces of `view` in file order, `size` pixels square, at the view's centre, named
// after it and with its depth range.
[[nodiscard]] std::vector<Camera> cubeFaceCameras(const Camera& view, int size);

}  // namespace odibr
