#pragma once
// What a renderer produces for one virtual view.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "odibr/image.h"

namespace odibr {

struct Film {
    Image rgb;     // linear RGB; 0 in holes
    Image depth;   // planar depth (distance for equirectangular views); 0 in holes
    Image weight;  // sum of blending weights
    std::vector<std::uint8_t> holes;  // 1 where nothing was kept
    // The inputs' View::flag blended like colour; empty when no input carries one.
    Image flag;

    Film() = default;
    Film(int width, int height)
        : rgb(width, height, 3),
          depth(width, height, 1),
          weight(width, height, 1),
          holes(std::size_t(width) * height, 0) {}

    [[nodiscard]] int width() const { return rgb.width; }
    [[nodiscard]] int height() const { return rgb.height; }
    [[nodiscard]] double holeFraction() const;
};

// The files of one rendered view in `dir`: <name>.png (8-bit sRGB), <name>_depth.exr (float
// metres, 0 = hole) and <name>_holes.png (255 = hole), each written atomically.
struct FilmFiles {
    std::string color, depth, holes;
};
[[nodiscard]] FilmFiles filmFilesOf(const std::string& name);
// Frame k of a rendered video view is the view <name>_f<k> (4 digits, frameFileName fills the
// pattern in), so its files are filmFilesOf(name + that) and the sequence's pattern is name +
// kFilmFramePattern.
inline constexpr const char* kFilmFramePattern = "_f%04d";
void writeFilm(const std::filesystem::path& dir, const std::string& name, const Film& film);

}  // namespace odibr
