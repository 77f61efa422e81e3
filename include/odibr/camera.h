#pragma once
// Camera models: perspective pinhole (optional radial-tangential distortion) and
// equirectangular. Internal frame is OpenCV: x right, y down, z forward. Pixel coordinates
// are continuous with the origin at the image's top-left corner, so the centre of pixel
// (col, row) is (col + 0.5, row + 0.5). Depth is planar z for perspective cameras and
// Euclidean distance for equirectangular ones.

#include <optional>
#include <string>

#include "odibr/geometry.h"

namespace odibr {

enum class Projection { Perspective, Equirectangular };

// OpenCV's radial-tangential model on normalized image coordinates (x/z, y/z).
struct Distortion {
    double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;

    [[nodiscard]] bool isZero() const {
        return k1 == 0 && k2 == 0 && p1 == 0 && p2 == 0 && k3 == 0;
    }
    [[nodiscard]] Vec2d distort(const Vec2d& n) const;
    // Inverse of distort() by Newton iteration; exact to ~1e-14 inside the valid field of view.
    [[nodiscard]] Vec2d undistort(const Vec2d& d) const;
    // Whether undistort(d) converges to the root joined to the centre without a fold.
    [[nodiscard]] bool invertsAt(const Vec2d& d) const;

  private:
    [[nodiscard]] Eigen::Matrix2d jacobian(const Vec2d& n) const;  // of distort()
};

struct Camera {
    std::string name;
    Projection projection = Projection::Perspective;
    int width = 0;
    int height = 0;

    // Perspective intrinsics in pixels; (cx, cy) in continuous pixel coordinates.
    double fx = 0, fy = 0, cx = 0, cy = 0;
    Distortion distortion;

    // Equirectangular extent in degrees: longitude decreases left to right (MPEG/OMAF),
    // latitude decreases top to bottom.
    double hor_min_deg = -180, hor_max_deg = 180;
    double ver_min_deg = -90, ver_max_deg = 90;

    Mat3d R_wc = Mat3d::Identity();  // world-from-camera rotation (columns: camera axes in world)
    Vec3d C = Vec3d::Zero();         // camera centre in world coordinates

    double depth_near = 0, depth_far = 0;  // declared depth range in metres (0 when unknown)

    [[nodiscard]] Vec3d axis() const { return R_wc.col(2); }
    // The axis of the camera's disk window (see disk_window.h), in world space: the optical
    // axis, or the direction of an equirectangular image's centre; zero for an equirectangular
    // camera wider than a hemisphere, which looks every way and whose disk faces every ray.
    [[nodiscard]] Vec3d windowAxis() const;
    [[nodiscard]] Vec3d toCamera(const Vec3d& world) const {
        return R_wc.transpose() * (world - C);
    }
    [[nodiscard]] Vec3d toWorld(const Vec3d& cam) const { return R_wc * cam + C; }
    [[nodiscard]] bool contains(const Vec2d& px) const {
        return px.x() >= 0 && px.y() >= 0 && px.x() < width && px.y() < height;
    }
    [[nodiscard]] bool hasFullLongitude() const {
        return projection == Projection::Equirectangular && hor_max_deg - hor_min_deg >= 360.0;
    }

    // Camera-frame direction through a pixel: (x, y, 1) for perspective, unit for ERP. The
    // pinhole without distortion is inline: the renderers' inner loops call it per pixel.
    [[nodiscard]] Vec3d directionCamera(const Vec2d& px) const {
        if (projection == Projection::Perspective && distortion.isZero()) {
            return {(px.x() - cx) / fx, (px.y() - cy) / fy, 1.0};
        }
        return directionCameraModelled(px);
    }
    // Pixel of a camera-frame point, or nothing when the point is behind the camera or outside
    // the projection's angular domain (image bounds are not checked).
    [[nodiscard]] std::optional<Vec2d> projectCamera(const Vec3d& p) const {
        if (projection != Projection::Perspective) return projectEquirectangular(p);
        if (!(p.z() > 0)) return std::nullopt;
        const Vec2d n(p.x() / p.z(), p.y() / p.z());
        const Vec2d d = distortion.isZero() ? n : distortion.distort(n);
        return Vec2d{fx * d.x() + cx, fy * d.y() + cy};
    }
    // The value a depth map of this camera stores for a camera-frame point.
    [[nodiscard]] double depthOf(const Vec3d& p) const {
        return projection == Projection::Perspective ? p.z() : p.norm();
    }
    // Camera-frame point at a pixel with a depth-map value.
    [[nodiscard]] Vec3d unprojectCamera(const Vec2d& px, double depth) const;

    [[nodiscard]] Vec3d unproject(const Vec2d& px, double depth) const {
        return toWorld(unprojectCamera(px, depth));
    }
    struct Projected {
        Vec2d pixel;
        double depth;
    };
    // Projection of a world point that lands inside the image.
    [[nodiscard]] std::optional<Projected> project(const Vec3d& world) const;
    // Unit world-space direction of the ray through a pixel.
    [[nodiscard]] Vec3d rayDirection(const Vec2d& px) const {
        return (R_wc * directionCamera(px)).normalized();
    }
    // Solid angle a pixel at this position covers (steradians; lens distortion ignored).
    [[nodiscard]] double pixelSolidAngle(const Vec2d& px) const;
    // Whether a world-space direction falls inside the image (the camera sees that way).
    [[nodiscard]] bool seesDirection(const Vec3d& world_dir) const;
    // A pixel position where the lens distortion cannot be inverted (no ray, or a ray beyond a
    // fold of the model), or nothing when every pixel has its one ray.
    [[nodiscard]] std::optional<Vec2d> distortionFold() const;

  private:
    // directionCamera() with a lens distortion or for ERP; projectCamera() for ERP.
    [[nodiscard]] Vec3d directionCameraModelled(const Vec2d& px) const;
    [[nodiscard]] std::optional<Vec2d> projectEquirectangular(const Vec3d& p) const;
};

}  // namespace odibr
