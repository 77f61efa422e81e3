// Viewing volumes: box, sphere and cylinder, their spec text and the geometric questions the
// covering asks of them.

#include <algorithm>
#include <cmath>
#include <sstream>

#include "odibr/error.h"
#include "odibr/lattice.h"

namespace odibr {

namespace {

std::vector<std::string> split(const std::string& text, char separator) {
    std::vector<std::string> parts;
    std::stringstream in(text);
    std::string part;
    while (std::getline(in, part, separator)) parts.push_back(part);
    if (!text.empty() && text.back() == separator) parts.push_back("");
    return parts;
}

// The shortest text that parses back to the same double.
std::string numberText(double value) {
    for (int precision = 6; precision < 17; ++precision) {
        std::ostringstream out;
        out.precision(precision);
        out << value;
        if (std::stod(out.str()) == value) return out.str();
    }
    std::ostringstream out;
    out.precision(17);
    out << value;
    return out.str();
}

}  // namespace

Volume parseVolume(const std::string& text, const Vec3d& centre, const std::string& field) {
    const auto colon = text.find(':');
    const std::string shape = text.substr(0, colon);
    const std::vector<std::string> values = colon == std::string::npos
                                                ? std::vector<std::string>{}
                                                : split(text.substr(colon + 1), ',');
    const auto fail = [&](const std::string& reason) {
        return Error("", field, text, reason + " (expected box:W,H,D, sphere:R or cylinder:R,H)");
    };
    const std::size_t wanted = shape == "box"        ? 3
                               : shape == "sphere"   ? 1
                               : shape == "cylinder" ? 2
                                                     : 0;
    if (wanted == 0) throw fail("unknown volume shape '" + shape + "'");
    if (values.size() != wanted) {
        throw fail(shape + " takes " + std::to_string(wanted) + " length" +
                   (wanted > 1 ? "s" : ""));
    }
    std::vector<double> lengths;
    for (const std::string& v : values) {
        std::size_t used = 0;
        double d = 0;
        try {
            d = std::stod(v, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (v.empty() || used != v.size() || !std::isfinite(d) || !(d > 0)) {
            throw fail("'" + v + "' is not a positive length in metres");
        }
        lengths.push_back(d);
    }
    for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(centre[i]))
            throw Error("", "center", numberText(centre[i]), "not finite");
    }
    Volume volume;
    volume.centre = centre;
    if (shape == "box") {
        volume.shape = Volume::Shape::Box;
        volume.extent = Vec3d(lengths[0], lengths[1], lengths[2]);
    } else if (shape == "sphere") {
        volume.shape = Volume::Shape::Sphere;
        volume.radius = lengths[0];
    } else {
        volume.shape = Volume::Shape::Cylinder;
        volume.radius = lengths[0];
        volume.height = lengths[1];
    }
    return volume;
}

std::string volumeSpecText(const Volume& volume) {
    switch (volume.shape) {
        case Volume::Shape::Box:
            return "box:" + numberText(volume.extent.x()) + "," + numberText(volume.extent.y()) +
                   "," + numberText(volume.extent.z());
        case Volume::Shape::Sphere:
            return "sphere:" + numberText(volume.radius);
        case Volume::Shape::Cylinder:
            return "cylinder:" + numberText(volume.radius) + "," + numberText(volume.height);
    }
    return "";
}

bool Volume::contains(const Vec3d& p, double tolerance) const {
    return distance(p) <= tolerance;
}

Vec3d Volume::closestPoint(const Vec3d& p) const {
    const Vec3d q = p - centre;
    switch (shape) {
        case Shape::Box: {
            const Vec3d h = extent / 2;
            return centre + q.cwiseMax(-h).cwiseMin(h);
        }
        case Shape::Sphere: {
            const double r = q.norm();
            return r <= radius ? p : Vec3d(centre + q * (radius / r));
        }
        case Shape::Cylinder: {
            const double r = std::hypot(q.x(), q.y());
            const double s = r <= radius ? 1.0 : radius / r;
            const double z = std::clamp(q.z(), -height / 2, height / 2);
            return centre + Vec3d(q.x() * s, q.y() * s, z);
        }
    }
    return p;
}

Vec3d Volume::halfExtent() const {
    switch (shape) {
        case Shape::Box:
            return extent / 2;
        case Shape::Sphere:
            return Vec3d::Constant(radius);
        case Shape::Cylinder:
            return Vec3d(radius, radius, height / 2);
    }
    return Vec3d::Zero();
}

double Volume::measure() const {
    switch (shape) {
        case Shape::Box:
            return extent.prod();
        case Shape::Sphere:
            return 4.0 / 3.0 * kPi * radius * radius * radius;
        case Shape::Cylinder:
            return kPi * radius * radius * height;
    }
    return 0;
}

double Volume::surfaceArea() const {
    switch (shape) {
        case Shape::Box:
            return 2 *
                   (extent.x() * extent.y() + extent.y() * extent.z() + extent.z() * extent.x());
        case Shape::Sphere:
            return 4 * kPi * radius * radius;
        case Shape::Cylinder:
            return 2 * kPi * radius * (radius + height);
    }
    return 0;
}

namespace {

Vec3d unitDirection(double u, double v) {
    const double z = 2 * u - 1, phi = 2 * kPi * v;
    const double s = std::sqrt(std::max(0.0, 1 - z * z));
    return {s * std::cos(phi), s * std::sin(phi), z};
}

}  // namespace

Vec3d Volume::pointAt(const Vec3d& u) const {
    switch (shape) {
        case Shape::Box:
            return centre + (u - Vec3d::Constant(0.5)).cwiseProduct(extent);
        case Shape::Sphere:
            return centre + radius * std::cbrt(u[0]) * unitDirection(u[1], u[2]);
        case Shape::Cylinder: {
            const double r = radius * std::sqrt(u[0]), phi = 2 * kPi * u[1];
            return centre + Vec3d(r * std::cos(phi), r * std::sin(phi), (u[2] - 0.5) * height);
        }
    }
    return centre;
}

Vec3d Volume::surfacePointAt(const Vec3d& u) const {
    switch (shape) {
        case Shape::Box: {
            // A face chosen in proportion to its area, then a uniform point on it.
            const Vec3d h = extent / 2;
            const double areas[3] = {extent.y() * extent.z(), extent.z() * extent.x(),
                                     extent.x() * extent.y()};
            double pick = u[0] * (areas[0] + areas[1] + areas[2]);
            int axis = 0;
            while (axis < 2 && pick >= areas[axis]) pick -= areas[axis++];
            const double side = pick / areas[axis] < 0.5 ? -1.0 : 1.0;
            Vec3d p;
            p[axis] = side * h[axis];
            p[(axis + 1) % 3] = (u[1] - 0.5) * extent[(axis + 1) % 3];
            p[(axis + 2) % 3] = (u[2] - 0.5) * extent[(axis + 2) % 3];
            return centre + p;
        }
        case Shape::Sphere:
            return centre + radius * unitDirection(u[1], u[2]);
        case Shape::Cylinder: {
            const double side = 2 * kPi * radius * height, cap = kPi * radius * radius;
            const double pick = u[0] * (side + 2 * cap);
            const double phi = 2 * kPi * u[1];
            if (pick < side) {
                return centre +
                       Vec3d(radius * std::cos(phi), radius * std::sin(phi), (u[2] - 0.5) * height);
            }
            const double r = radius * std::sqrt(u[2]);
            const double z = pick < side + cap ? -height / 2 : height / 2;
            return centre + Vec3d(r * std::cos(phi), r * std::sin(phi), z);
        }
    }
    return centre;
}

}  // namespace odibr
