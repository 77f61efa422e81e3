#include "odibr/camera.h"

#include <cmath>

namespace odibr {

Vec2d Distortion::distort(const Vec2d& n) const {
    const double x = n.x(), y = n.y();
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    return {x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x),
            y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y};
}

Eigen::Matrix2d Distortion::jacobian(const Vec2d& n) const {
    const double x = n.x(), y = n.y();
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double dradial = k1 + r2 * (2 * k2 + 3 * r2 * k3);  // d radial / d r2
    Eigen::Matrix2d j;
    j(0, 0) = radial + 2 * x * x * dradial + 2 * p1 * y + 6 * p2 * x;
    j(0, 1) = 2 * x * y * dradial + 2 * p1 * x + 2 * p2 * y;
    j(1, 0) = 2 * x * y * dradial + 2 * p1 * x + 2 * p2 * y;
    j(1, 1) = radial + 2 * y * y * dradial + 6 * p1 * y + 2 * p2 * x;
    return j;
}

Vec2d Distortion::undistort(const Vec2d& d) const {
    if (isZero()) return d;
    Vec2d n = d;
    for (int iteration = 0; iteration < 50; ++iteration) {
        const Vec2d step = jacobian(n).inverse() * (distort(n) - d);
        n -= step;
        if (step.squaredNorm() < 1e-30) break;
    }
    return n;
}

bool Distortion::invertsAt(const Vec2d& d) const {
    const Vec2d n = undistort(d);
    if (!n.allFinite() || (distort(n) - d).norm() > 1e-9 * (1 + d.norm())) return false;
    // The root found must be the one joined to the undistorted centre without a fold: the
    // Jacobian stays positive along the way there (else the model turns back in between, and
    // the root lies beyond a mirror).
    constexpr int kSteps = 32;
    for (int k = 1; k <= kSteps; ++k) {
        if (!(jacobian(n * (double(k) / kSteps)).determinant() > 0)) return false;
    }
    return true;
}

std::optional<Vec2d> Camera::distortionFold() const {
    if (projection != Projection::Perspective || distortion.isZero()) return std::nullopt;
    const auto fails = [&](const Vec2d& px) {
        return !distortion.invertsAt({(px.x() - cx) / fx, (px.y() - cy) / fy});
    };
    // Every pixel corner on the border, where the distortion is strongest, and a grid inside.
    for (int x = 0; x <= width; ++x) {
        for (const double y : {0.0, double(height)}) {
            if (fails({double(x), y})) return Vec2d(x, y);
        }
    }
    for (int y = 0; y <= height; ++y) {
        for (const double x : {0.0, double(width)}) {
            if (fails({x, double(y)})) return Vec2d(x, y);
        }
    }
    constexpr int kGrid = 16;
    for (int j = 1; j < kGrid; ++j) {
        for (int i = 1; i < kGrid; ++i) {
            const Vec2d px(width * double(i) / kGrid, height * double(j) / kGrid);
            if (fails(px)) return px;
        }
    }
    return std::nullopt;
}

Vec3d Camera::directionCameraModelled(const Vec2d& px) const {
    if (projection == Projection::Perspective) {
        const Vec2d n = distortion.undistort({(px.x() - cx) / fx, (px.y() - cy) / fy});
        return {n.x(), n.y(), 1.0};
    }
    const double phi = radians(hor_max_deg - px.x() / width * (hor_max_deg - hor_min_deg));
    const double theta = radians(ver_max_deg - px.y() / height * (ver_max_deg - ver_min_deg));
    return {-std::cos(theta) * std::sin(phi), -std::sin(theta), std::cos(theta) * std::cos(phi)};
}

std::optional<Vec2d> Camera::projectEquirectangular(const Vec3d& p) const {
    const double horizontal = std::hypot(p.x(), p.z());
    if (horizontal == 0 && p.y() == 0) return std::nullopt;
    // atan2 gives (−180°, 180°]; the image's longitudes may lie anywhere (e.g. [90°, 270°]):
    // take the turn of the longitude nearest the image's middle.
    double phi = degrees(std::atan2(-p.x(), p.z()));
    const double middle = 0.5 * (hor_min_deg + hor_max_deg);
    phi += 360.0 * std::round((middle - phi) / 360.0);
    const double theta = degrees(std::atan2(-p.y(), horizontal));
    double u = (hor_max_deg - phi) / (hor_max_deg - hor_min_deg) * width;
    double v = (ver_max_deg - theta) / (ver_max_deg - ver_min_deg) * height;
    // The south pole lies on the bottom edge: it belongs to the last row, so that a camera
    // reaching down to −90° sees straight down.
    if (ver_min_deg <= -90.0 && v >= height) v = std::nextafter(double(height), 0.0);
    if (hasFullLongitude()) {
        // The ±180° seam: wrap so that every longitude has exactly one column.
        u = std::fmod(u, double(width));
        if (u < 0) u += width;
    }
    return Vec2d{u, v};
}

Vec3d Camera::windowAxis() const {
    if (projection == Projection::Perspective) return axis();
    // Wider than a hemisphere, the camera looks every way and its disk faces every ray.
    if (hor_max_deg - hor_min_deg > 180.0) return Vec3d::Zero();
    return rayDirection({0.5 * width, 0.5 * height});
}

Vec3d Camera::unprojectCamera(const Vec2d& px, double depth) const {
    // directionCamera() has z = 1 for perspective (depth is planar z) and unit length for
    // equirectangular (depth is distance), so one product serves both.
    return directionCamera(px) * depth;
}

std::optional<Camera::Projected> Camera::project(const Vec3d& world) const {
    const Vec3d p = toCamera(world);
    const auto px = projectCamera(p);
    if (!px || !contains(*px)) return std::nullopt;
    return Projected{*px, depthOf(p)};
}

double Camera::pixelSolidAngle(const Vec2d& px) const {
    if (projection == Projection::Perspective) {
        // dΩ = cos³θ dA / f² on the image plane at unit distance.
        const double x = (px.x() - cx) / fx, y = (px.y() - cy) / fy;
        const double cos_theta = 1.0 / std::sqrt(1 + x * x + y * y);
        return cos_theta * cos_theta * cos_theta / (fx * fy);
    }
    const double d_phi = radians(hor_max_deg - hor_min_deg) / width;
    const double d_theta = radians(ver_max_deg - ver_min_deg) / height;
    const double latitude = radians(ver_max_deg - px.y() / height * (ver_max_deg - ver_min_deg));
    return std::cos(latitude) * d_phi * d_theta;
}

bool Camera::seesDirection(const Vec3d& world_dir) const {
    const auto px = projectCamera(R_wc.transpose() * world_dir);
    return px && contains(*px);
}

}  // namespace odibr
