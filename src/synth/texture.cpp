// Solid procedural textures: checker, stripes and multi-octave value noise.

#include <cmath>
#include <cstdint>

#include "hash.h"
#include "odibr/synth.h"

namespace odibr {
namespace {

// Shifts the patterns' cell boundaries off round coordinates, where scene surfaces sit.
constexpr double kPhase = 0.3183;

double fade(double t) {
    return t * t * t * (t * (6 * t - 15) + 10);
}  // C2 smoothstep

double latticeValue(std::int64_t x, std::int64_t y, std::int64_t z) {
    return synth::unitInterval(synth::mix(std::uint64_t(x), std::uint64_t(y), std::uint64_t(z)));
}

// Value noise in [0, 1]: random values on the integer lattice, smoothly interpolated.
double valueNoise(const Vec3d& p) {
    const Vec3d cell = p.array().floor();
    const Vec3d f = p - cell;
    const auto x = std::int64_t(cell.x()), y = std::int64_t(cell.y()), z = std::int64_t(cell.z());
    const double u = fade(f.x()), v = fade(f.y()), w = fade(f.z());
    auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
    auto edge = [&](std::int64_t j, std::int64_t k) {
        return lerp(latticeValue(x, y + j, z + k), latticeValue(x + 1, y + j, z + k), u);
    };
    return lerp(lerp(edge(0, 0), edge(1, 0), v), lerp(edge(0, 1), edge(1, 1), v), w);
}

}  // namespace

Vec3d albedoAt(const Texture& tex, const Vec3d& point) {
    const Vec3d p = (point - tex.origin) / tex.period;
    switch (tex.pattern) {
        case Texture::Pattern::Constant:
            return tex.a;
        case Texture::Pattern::Checker: {
            const Vec3d cell = (p.array() + kPhase).floor();
            const auto parity = std::int64_t(cell.x() + cell.y() + cell.z()) & 1;
            return parity ? tex.b : tex.a;
        }
        case Texture::Pattern::Stripes: {
            const double s = p.dot(tex.across) + kPhase;
            return s - std::floor(s) < 0.5 ? tex.a : tex.b;
        }
        case Texture::Pattern::Noise: {
            double sum = 0, weight = 0, amplitude = 1, frequency = 1;
            for (int octave = 0; octave < tex.octaves; ++octave) {
                // A per-octave offset keeps the octaves' lattices from lining up.
                sum += amplitude * valueNoise(p * frequency + Vec3d::Constant(17.0 * octave));
                weight += amplitude;
                amplitude *= 0.5;
                frequency *= 2;
            }
            return tex.a + (tex.b - tex.a) * (sum / weight);
        }
    }
    return tex.a;
}

}  // namespace odibr
