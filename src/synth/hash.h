#pragma once
// Integer hashing for the synthetic renderer: lattice values of the noise texture and the
// per-pixel sample jitter, both deterministic whatever the thread schedule.

#include <cstdint>

namespace odibr::synth {

// SplitMix64's finaliser: every input bit affects every output bit.
[[nodiscard]] inline std::uint64_t mix(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

[[nodiscard]] inline std::uint64_t mix(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
    return mix(mix(mix(a) ^ b) ^ c);
}

// Uniform in [0, 1) from the top 53 bits.
[[nodiscard]] inline double unitInterval(std::uint64_t h) {
    return double(h >> 11) * 0x1.0p-53;
}

}  // namespace odibr::synth
