#pragma once
// Faults put into a light field's inputs on purpose, the way estimated depth and real captures
// have them, so that a renderer's robustness can be measured against exact truth (the ground
// truth views stay exact): soft depth edges (the inverse depth blurred), relative depth noise,
// the depth quantised to a number of levels of normalized inverse depth, colour/depth
// misregistration (every k-th camera's depth one pixel off), and colour noise. Seeded: the same
// settings and seed give the same bytes on any number of threads.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "odibr/lightfield.h"

namespace odibr {

struct InputFaults {
    // Standard deviation, in pixels, of a Gaussian blur of the inverse depth over the pixels
    // with depth (a step edge becomes a ramp over about ±2σ); 0: none.
    double depth_blur_px = 0;
    // Standard deviation of multiplicative depth noise, relative (0.005 = 0.5 %); 0: none.
    double depth_noise = 0;
    // The depth quantised to this many levels of normalized inverse depth over each camera's
    // Depth_range (1024 = 10 bits); 0: none.
    int depth_levels = 0;
    // Every k-th camera's depth (the k-th, 2k-th, … in the light field's order) moved one pixel
    // to the right against its colour; 0: none.
    int depth_shift_every = 0;
    // Standard deviation of additive noise on the sRGB-encoded colour, as a fraction of full
    // scale (0.01 ≈ 2.6 8-bit codes); 0: none.
    double color_noise = 0;
    std::uint64_t seed = 1;

    [[nodiscard]] bool any() const {
        return depth_blur_px > 0 || depth_noise > 0 || depth_levels > 0 || depth_shift_every > 0 ||
               color_noise > 0;
    }
};

// Refuses settings that mean nothing (negative, non-finite, fewer than 2 levels), naming the
// field.
void validate(const InputFaults& faults);

// The faults put into view `index` (its place in the light field) of `frame`: soft edges, then
// the shift, noise and quantisation of depth; colour noise. Pixels without depth stay without.
void applyInputFaults(View& view, std::size_t index, std::size_t frame, const InputFaults& faults);

// The faults as the JSON recorded beside a light field that has them (input_faults.json).
[[nodiscard]] std::string inputFaultsJson(const InputFaults& faults);
constexpr const char* kInputFaultsFile = "input_faults.json";

}  // namespace odibr
