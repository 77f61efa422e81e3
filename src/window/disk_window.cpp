#include "odibr/disk_window.h"

namespace odibr {

std::optional<Falloff> falloffFromName(const std::string& name) {
    if (name == "gaussian") return Falloff::Gaussian;
    if (name == "linear") return Falloff::Linear;
    return std::nullopt;
}

const char* falloffName(Falloff falloff) {
    return falloff == Falloff::Gaussian ? "gaussian" : "linear";
}

void WindowsFromCentre::clear() {
    for (std::vector<float>* v : {&m_tx, &m_ty, &m_tz, &m_ax, &m_ay, &m_az, &m_offset}) v->clear();
    m_omni.clear();
}

void WindowsFromCentre::add(const WindowFromCentre& window) {
    if (window.m_omni) m_omni.emplace_back(size(), window);
    m_tx.push_back(window.m_to_centre.x());
    m_ty.push_back(window.m_to_centre.y());
    m_tz.push_back(window.m_to_centre.z());
    m_ax.push_back(window.m_axis.x());
    m_ay.push_back(window.m_axis.y());
    m_az.push_back(window.m_axis.z());
    m_offset.push_back(window.m_axis_offset);
}

void WindowsFromCentre::squaredDistances(const Vec3f& d, float* out) const {
    const float dx = d.x(), dy = d.y(), dz = d.z();
    const float *tx = m_tx.data(), *ty = m_ty.data(), *tz = m_tz.data();
    const float *ax = m_ax.data(), *ay = m_ay.data(), *az = m_az.data(), *offset = m_offset.data();
    const std::size_t n = size();
    for (std::size_t i = 0; i < n; ++i) {
        out[i] =
            planarSquaredDistance(dx, dy, dz, tx[i], ty[i], tz[i], ax[i], ay[i], az[i], offset[i]);
    }
    for (const auto& [i, window] : m_omni) out[i] = window.squaredDistance(d);
}

}  // namespace odibr
