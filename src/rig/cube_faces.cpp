// The six faces of a cubemap, oriented by the view they stand for.

#include "odibr/cube_faces.h"

#include <algorithm>
#include <cmath>

#include "odibr/rig.h"

namespace odibr {

const std::array<CubeFace, 6>& cubeFaces() {
    static const std::array<CubeFace, 6> faces = {{{"_px", Vec3d::UnitX()},
                                                   {"_nx", -Vec3d::UnitX()},
                                                   {"_py", Vec3d::UnitY()},
                                                   {"_ny", -Vec3d::UnitY()},
                                                   {"_pz", Vec3d::UnitZ()},
                                                   {"_nz", -Vec3d::UnitZ()}}};
    return faces;
}

int cubeFaceSize(const Camera& view) {
    // A 90° face of S pixels has a focal length of S/2 pixels.
    const double pixels = view.projection == Projection::Equirectangular
                              ? view.width * 90.0 / (view.hor_max_deg - view.hor_min_deg)
                              : 2.0 * view.fx;
    return std::max(1, int(std::lround(pixels)));
}

std::vector<Camera> cubeFaceCameras(const Camera& view, int size) {
    CameraSettings model;
    model.width = model.height = size;
    model.fov_deg = 90;
    // World from the view's MPEG frame: the view's rotation less that of a camera looking
    // along +X (a signed permutation, so a view looking along +X turns nothing).
    const Mat3d world_from_view = view.R_wc * rotationLookingAlong(Vec3d::UnitX()).transpose();
    std::vector<Camera> faces;
    for (const CubeFace& face : cubeFaces()) {
        Camera c = makeCamera(model, view.name + face.suffix, view.C,
                              world_from_view * rotationLookingAlong(face.axis));
        // As declared, also when unknown (0).
        c.depth_near = view.depth_near;
        c.depth_far = view.depth_far;
        faces.push_back(c);
    }
    return faces;
}

}  // namespace odibr
