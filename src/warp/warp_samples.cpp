#include "warp/warp_samples.h"

#include <algorithm>
#include <cmath>

#include "odibr/blend.h"
#include "odibr/depth_codec.h"

namespace odibr {

namespace {

bool isPinhole(const Camera& camera) {
    return camera.projection == Projection::Perspective && camera.distortion.isZero();
}

}  // namespace

SourceWarp::SourceWarp(const View& input, const Camera& view, const DiskWindow& window)
    : m_input(input),
      m_view(view),
      m_window(window),
      m_pinhole(isPinhole(input.camera()) && isPinhole(view)) {
    const Camera& in = input.camera();
    m_view_from_input = view.R_wc.transpose() * in.R_wc;
    m_input_in_view = view.toCamera(in.C);
    m_view_in_input = in.toCamera(view.C);
    m_disk_axis = in.R_wc.transpose() * in.windowAxis();
    if (!m_pinhole) return;
    m_rotation = m_view_from_input.cast<float>();
    m_translation = m_input_in_view.cast<float>();
    m_view_centre = m_view_in_input.cast<float>();
    m_axis = m_disk_axis.cast<float>();
    m_axis_offset = m_view_centre.dot(m_axis);
    m_column_x.resize(std::size_t(in.width));
    for (int x = 0; x < in.width; ++x) m_column_x[x] = float((x + 0.5 - in.cx) / in.fx);
    m_focal_ratio = float((in.fx * in.fy) / (view.fx * view.fy));
    m_radius_squared = float(window.radius * window.radius);
    m_gaussian_exponent = float(window.gaussianExponent());
}

float SourceWarp::windowWeight(float rho2) const {
    if (m_window.falloff != Falloff::Gaussian) return m_window.weightOfSquared(rho2);
    return rho2 <= m_radius_squared ? std::exp(m_gaussian_exponent * rho2) : 0.0f;
}

void SourceWarp::appendRow(int y, std::vector<WarpSample>& out) const {
    if (m_pinhole) {
        appendRowPinhole(y, out);
    } else {
        appendRowGeneral(y, out);
    }
}

void SourceWarp::appendRowPinhole(int y, std::vector<WarpSample>& out) const {
    const Camera& in = m_input.camera();
    const float* depth_row = m_input.depth.row(y);
    const float row_y = float((y + 0.5 - in.cy) / in.fy);
    const float fx = float(m_view.fx), fy = float(m_view.fy);
    const float cx = float(m_view.cx), cy = float(m_view.cy);
    const std::uint32_t row_start = std::uint32_t(y) * std::uint32_t(in.width);
    for (int x = 0; x < in.width; ++x) {
        const float z = depth_row[x];
        if (!isValidDepth(z)) continue;  // 0 from the loader; NaN, Inf and the like in memory
        const float column_x = m_column_x[x];
        const Vec3f p(column_x * z, row_y * z, z);
        // windowDistance's planar rule (disk_window.h), squared, for a camera at its frame's
        // origin: the line from the view centre through the point crosses the input's disk plane
        // at centre + s · (p − centre); the offset dot(centre, axis) is evaluated once and the
        // tolerance compared squared (the general rule costs this loop 15 %).
        const Vec3f d = p - m_view_centre;
        const float denom = d.dot(m_axis);
        if (!(denom > 0 && denom * denom > 1e-14f * d.squaredNorm())) continue;
        const float s = -m_axis_offset / denom;
        const float window_weight = windowWeight((m_view_centre + s * d).squaredNorm());
        if (!(window_weight > 0)) continue;
        const Vec3f q = m_rotation * p + m_translation;
        if (!(q.z() > 0)) continue;
        const float inverse_z = 1.0f / q.z();
        const float u = fx * (q.x() * inverse_z) + cx, v = fy * (q.y() * inverse_z) + cy;
        if (!inViewRim(u, v)) continue;
        // The detail factor's footprint ratio, squared: |q| √Ω_view over |p| √Ω_input, with a
        // pinhole pixel's solid angle cos³θ / (fx fy) and cos θ = q_z / |q| in the view,
        // 1 / |(x, y, 1)| in the input.
        const float depth_ratio = q.z() / z;
        const float footprint_squared = depth_ratio * depth_ratio *
                                        std::sqrt((q.z() * q.z()) / q.squaredNorm() *
                                                  (column_x * column_x + row_y * row_y + 1.0f)) *
                                        m_focal_ratio;
        const float area_ratio = std::min(1.0f, footprint_squared);
        out.emplace_back(u, v, q.z(), window_weight * (area_ratio * area_ratio),
                         row_start + std::uint32_t(x));
    }
}

void SourceWarp::appendRowGeneral(int y, std::vector<WarpSample>& out) const {
    const Camera& in = m_input.camera();
    const float* depth_row = m_input.depth.row(y);
    const Vec3d disk_centre = Vec3d::Zero();
    const std::uint32_t row_start = std::uint32_t(y) * std::uint32_t(in.width);
    for (int x = 0; x < in.width; ++x) {
        const float z = depth_row[x];
        if (!isValidDepth(z)) continue;
        const Vec2d pixel(x + 0.5, y + 0.5);
        const Vec3d p_in = in.unprojectCamera(pixel, z);
        const double window_weight = m_window.weight(m_view_in_input, Vec3d(p_in - m_view_in_input),
                                                     disk_centre, m_disk_axis);
        if (!(window_weight > 0)) continue;
        const Vec3d p_view = m_view_from_input * p_in + m_input_in_view;
        const auto px = m_view.projectCamera(p_view);
        if (!px || !inViewRim(px->x(), px->y())) continue;
        const double footprint = (p_view.norm() * std::sqrt(m_view.pixelSolidAngle(*px))) /
                                 (p_in.norm() * std::sqrt(in.pixelSolidAngle(pixel)));
        out.emplace_back(float(px->x()), float(px->y()), float(m_view.depthOf(p_view)),
                         float(sampleWeights(window_weight, footprint, 1.0).depth),
                         row_start + std::uint32_t(x));
    }
}

}  // namespace odibr
