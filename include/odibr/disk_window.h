#pragma once
// The disk window of disk-based blending (Overbeck et al.; dissertation §4.6), shared by every
// renderer. Input camera i has centre C, unit viewing axis a and a disk of radius R in its
// viewing plane. A line from the virtual centre O along d crosses that plane at
// P' = O + s·d, s = dot(C − O, a) / dot(d, a); rho = |P' − C|, and the camera's weight is
//   linear:   max(1 − rho/R, 0)
//   gaussian: exp(−rho² / (2 (R/3)²)) for rho ≤ R, else 0.
// The weight depends on the line only, so a renderer can pick a ray's active cameras before
// it traces anything. Lines that run parallel to the plane, or against the way the camera
// looks (dot(d, a) ≤ 0: the camera cannot have seen anything along them), get weight 0.
// An omnidirectional camera (an equirectangular one wider than a hemisphere) looks every way:
// its disk is the one facing the line, so rho is the line's distance from C.

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "odibr/camera.h"

namespace odibr {

enum class Falloff { Gaussian, Linear };

[[nodiscard]] std::optional<Falloff> falloffFromName(
    const std::string& name);  // "gaussian" | "linear"
[[nodiscard]] const char* falloffName(Falloff falloff);

// Distance from C at which the line crosses the camera's plane; +inf when it never does in
// the camera's direction. A zero axis is an omnidirectional camera's (Camera::windowAxis): its
// disk faces every line, and rho is the line's distance from C.
template <typename Vec>
[[nodiscard]] inline auto windowDistance(const Vec& O, const Vec& d, const Vec& C, const Vec& a) {
    using Scalar = typename Vec::Scalar;
    if (a.squaredNorm() == Scalar(0)) {
        const Vec to_centre = C - O;
        return (to_centre - (to_centre.dot(d) / d.squaredNorm()) * d).norm();
    }
    const Scalar denom = d.dot(a);
    const Scalar tolerance = Scalar(1e-7) * d.norm();
    if (!(denom > tolerance)) return std::numeric_limits<Scalar>::infinity();
    const Scalar s = (C - O).dot(a) / denom;
    return (O + s * d - C).norm();
}

// The Gaussian fall-off's disk radius in standard deviations.
constexpr double kRadiusInSigmas = 3;

template <typename Scalar>
[[nodiscard]] inline Scalar falloffWeight(Falloff falloff, Scalar rho, Scalar radius) {
    if (!(rho <= radius)) return Scalar(0);
    if (falloff == Falloff::Linear) return radius > 0 ? Scalar(1) - rho / radius : Scalar(1);
    if (rho == 0) return Scalar(1);
    const Scalar sigma = radius / Scalar(kRadiusInSigmas);
    return std::exp(-rho * rho / (Scalar(2) * sigma * sigma));
}

// rho² of a planar window for the unit direction (dx, dy, dz), given C − O = (tx, ty, tz), the
// camera's axis a and dot(C − O, a); +inf where the line never crosses the plane the camera's way.
// Written out by component so that a loop over many windows vectorises (WindowsFromCentre).
[[nodiscard]] inline float planarSquaredDistance(float dx, float dy, float dz, float tx, float ty,
                                                 float tz, float ax, float ay, float az,
                                                 float axis_offset) {
    const float denom = dx * ax + (dy * ay + dz * az);
    const float s = axis_offset / denom;
    const float ex = s * dx - tx, ey = s * dy - ty, ez = s * dz - tz;
    const float rho2 = ex * ex + (ey * ey + ez * ez);
    return denom > 1e-7f ? rho2 : std::numeric_limits<float>::infinity();
}

// One camera's window seen from a fixed virtual centre O, for the many unit directions d from it
// that a renderer tests: windowDistance() squared, with what does not depend on d evaluated once
// and no square root.
class WindowFromCentre {
  public:
    WindowFromCentre(const Vec3f& O, const Vec3f& C, const Vec3f& a)
        : m_to_centre(C - O),
          m_axis(a),
          m_axis_offset((C - O).dot(a)),
          m_omni(a.squaredNorm() == 0.0f) {}

    // rho² for a unit direction d; +inf where the line never crosses the plane the camera's way.
    [[nodiscard]] float squaredDistance(const Vec3f& d) const {
        if (m_omni) return (m_to_centre - m_to_centre.dot(d) * d).squaredNorm();
        return planarSquaredDistance(d.x(), d.y(), d.z(), m_to_centre.x(), m_to_centre.y(),
                                     m_to_centre.z(), m_axis.x(), m_axis.y(), m_axis.z(),
                                     m_axis_offset);
    }

  private:
    friend class WindowsFromCentre;
    Vec3f m_to_centre, m_axis;
    float m_axis_offset;
    bool m_omni;
};

// Several cameras' windows from one centre, stored by component so that squaredDistances() runs
// as one loop the compiler vectorises; the same values as each WindowFromCentre's.
class WindowsFromCentre {
  public:
    void clear();
    void add(const WindowFromCentre& window);
    [[nodiscard]] std::size_t size() const { return m_offset.size(); }
    // rho² of every window, in the order added, into out[0 .. size()).
    void squaredDistances(const Vec3f& d, float* out) const;

  private:
    std::vector<float> m_tx, m_ty, m_tz, m_ax, m_ay, m_az, m_offset;
    std::vector<std::pair<std::size_t, WindowFromCentre>> m_omni;  // their own rule
};

struct DiskWindow {
    Falloff falloff = Falloff::Gaussian;
    double radius = 0;

    template <typename Vec>
    [[nodiscard]] auto weight(const Vec& O, const Vec& d, const Vec& C, const Vec& a) const {
        using Scalar = typename Vec::Scalar;
        return falloffWeight<Scalar>(falloff, windowDistance(O, d, C, a), Scalar(radius));
    }
    // The Gaussian fall-off inside the disk is exp(k · rho²): k, for loops that weigh many lines
    // from rho² without its square root.
    [[nodiscard]] double gaussianExponent() const {
        return -(kRadiusInSigmas * kRadiusInSigmas / 2) / (radius * radius);
    }
    // The weight at rho² (WindowFromCentre::squaredDistance).
    [[nodiscard]] float weightOfSquared(float rho2) const {
        // The square root only for lines inside the disk, where the fall-off needs rho.
        const float r = float(radius);
        return rho2 <= r * r ? falloffWeight<float>(falloff, std::sqrt(rho2), r) : 0.0f;
    }
};

// The "auto" radius: base = 4.5 (gaussian) or 3.2 (linear) × the rig's median neighbour
// spacing, raised where needed so that every sampled ray of the requested views crosses the
// disk of at least one camera that sees in that direction. The factors blend ≈ 10 cameras per
// ray: on path-traced input, averaging the cameras' independent noise outweighs the angular
// error of the farther ones (measured by bench/; the dissertation's 0.75× and 0.625×, best on
// its data, lose ≈ 4 dB on the classroom rig). Pass a radius for view-dependent scenes that
// need the nearest cameras only.
struct RadiusChoice {
    double radius = 0;   // the radius to use
    double base = 0;     // factor × spacing
    double needed = 0;   // smallest radius covering every coverable sampled ray
    double spacing = 0;  // median neighbour spacing of the inputs
    std::size_t sampled_rays = 0;
    std::size_t unseen_rays = 0;  // rays no input camera sees at all (no radius helps)
};

// A cone that holds every ray of a view, or of a rectangle of its pixels.
struct ViewCone {
    Vec3d apex;
    Vec3d axis;  // unit
    double half_angle;
};
[[nodiscard]] ViewCone viewCone(const Camera& view);
// Pixels [x0, x1) × [y0, y1) of the view.
[[nodiscard]] ViewCone pixelRegionCone(const Camera& view, int x0, int y0, int x1, int y1);

// Indices of the inputs (all of them, or those listed in `among`) whose window some ray of
// the cone may cross: a conservative test of the cone against the cone of lines from its apex
// through each disk, and against the directions the camera looks.
[[nodiscard]] std::vector<int> camerasWithinWindow(const ViewCone& cone,
                                                   const std::vector<Camera>& inputs, double radius,
                                                   const std::vector<int>* among = nullptr);

[[nodiscard]] double baseRadiusFactor(Falloff falloff);
[[nodiscard]] RadiusChoice chooseAutoRadius(const std::vector<Camera>& inputs,
                                            const std::vector<Camera>& views, Falloff falloff,
                                            int samples_per_axis = 48);

}  // namespace odibr
