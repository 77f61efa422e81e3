#pragma once
// The z-band rule shared by every renderer: of the samples that land on one output pixel, the
// nearest wins, and the samples within a relative band behind it blend with it. The default
// band equals the relative depth jump that separates surfaces (SurfelSettings::edge_threshold).

namespace odibr {

constexpr float kDefaultZBand = 0.05f;

[[nodiscard]] inline bool withinZBand(float z, float z_front, float band) {
    return z <= z_front * (1.0f + band);
}

}  // namespace odibr
