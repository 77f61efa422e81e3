#include "parts.h"

#include <string>
#include <system_error>

#include "odibr/error.h"
#include "odibr/image_io.h"

namespace odibr {

namespace fs = std::filesystem;

namespace {

constexpr int kChannels = 6;  // R, G, B, depth, weight, hole; then the flag, when there is one

// Pixel `from` of one film into pixel `to` of another.
void copyPixel(const Film& source, std::size_t from, Film& target, std::size_t to) {
    for (int k = 0; k < 3; ++k) target.rgb.pixels[3 * to + k] = source.rgb.pixels[3 * from + k];
    target.depth.pixels[to] = source.depth.pixels[from];
    target.weight.pixels[to] = source.weight.pixels[from];
    target.holes[to] = source.holes[from];
    if (!source.flag.empty()) target.flag.pixels[to] = source.flag.pixels[from];
}

}  // namespace

Film cropFilm(const Film& film, const PixelRect& rect) {
    Film tile(rect.width(), rect.height());
    if (!film.flag.empty()) tile.flag = Image(rect.width(), rect.height(), 1);
    for (int y = 0; y < rect.height(); ++y) {
        for (int x = 0; x < rect.width(); ++x) {
            copyPixel(film, std::size_t(y + rect.y0) * film.width() + (x + rect.x0), tile,
                      std::size_t(y) * rect.width() + x);
        }
    }
    return tile;
}

void pasteFilm(Film& film, const Film& tile, const PixelRect& rect) {
    if (!tile.flag.empty() && film.flag.empty()) film.flag = Image(film.width(), film.height(), 1);
    for (int y = 0; y < rect.height(); ++y) {
        for (int x = 0; x < rect.width(); ++x) {
            copyPixel(tile, std::size_t(y) * rect.width() + x, film,
                      std::size_t(y + rect.y0) * film.width() + (x + rect.x0));
        }
    }
}

void writePart(const fs::path& file, const Film& tile) {
    const int channels = kChannels + (tile.flag.empty() ? 0 : 1);
    Image packed(tile.width(), tile.height(), channels);
    for (std::size_t p = 0; p < tile.holes.size(); ++p) {
        float* out = &packed.pixels[p * std::size_t(channels)];
        for (int k = 0; k < 3; ++k) out[k] = tile.rgb.pixels[3 * p + k];
        out[3] = tile.depth.pixels[p];
        out[4] = tile.weight.pixels[p];
        out[5] = tile.holes[p] ? 1.0f : 0.0f;
        if (!tile.flag.empty()) out[6] = tile.flag.pixels[p];
    }
    writeImageFile(file, packed, SampleType::Float);
}

namespace {

void requirePartHeader(const fs::path& file, const ImageHeader& header, int width, int height) {
    if (header.is_float && header.width == width && header.height == height &&
        (header.channels == kChannels || header.channels == kChannels + 1)) {
        return;
    }
    throw Error(file.string(), "",
                std::to_string(header.width) + "x" + std::to_string(header.height) + ", " +
                    std::to_string(header.channels) + " channels",
                "not a part of this job (expected " + std::to_string(width) + "x" +
                    std::to_string(height) + " float); remove it to render it again");
}

struct HeaderChecked {};

}  // namespace

void checkPart(const fs::path& file, int width, int height) {
    try {
        (void)readImageFile(file, "render part", [&](const ImageHeader& header) {
            requirePartHeader(file, header, width, height);
            throw HeaderChecked{};  // the pixels are not needed
        });
    } catch (const HeaderChecked&) {
    }
}

Film readPart(const fs::path& file, int width, int height) {
    const StoredImage stored = readImageFile(file, "render part", [&](const ImageHeader& header) {
        requirePartHeader(file, header, width, height);
    });
    const Image& packed = stored.image;
    const int channels = packed.channels;
    Film tile(width, height);
    if (channels > kChannels) tile.flag = Image(width, height, 1);
    for (std::size_t p = 0; p < tile.holes.size(); ++p) {
        const float* in = &packed.pixels[p * std::size_t(channels)];
        for (int k = 0; k < 3; ++k) tile.rgb.pixels[3 * p + k] = in[k];
        tile.depth.pixels[p] = in[3];
        tile.weight.pixels[p] = in[4];
        tile.holes[p] = in[5] != 0;
        if (channels > kChannels) tile.flag.pixels[p] = in[6];
    }
    return tile;
}

}  // namespace odibr
