#include "odibr/film.h"

#include <numeric>

#include "odibr/image_io.h"

namespace odibr {

double Film::holeFraction() const {
    if (holes.empty()) return 0.0;
    const auto count = std::accumulate(holes.begin(), holes.end(), std::size_t(0));
    return double(count) / double(holes.size());
}

FilmFiles filmFilesOf(const std::string& name) {
    return {name + ".png", name + "_depth.exr", name + "_holes.png"};
}

void writeFilm(const std::filesystem::path& dir, const std::string& name, const Film& film) {
    const FilmFiles files = filmFilesOf(name);
    writeImageFile(dir / files.color, srgbEncoded(film.rgb), SampleType::Uint8);
    writeImageFile(dir / files.depth, film.depth, SampleType::Float);
    Image mask(film.width(), film.height(), 1);
    for (std::size_t i = 0; i < film.holes.size(); ++i)
        mask.pixels[i] = film.holes[i] ? 1.0f : 0.0f;
    writeImageFile(dir / files.holes, mask, SampleType::Uint8);
}

}  // namespace odibr
