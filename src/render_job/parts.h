#pragma once
// One part of a render job on disk: a tile of a view's film as one float EXR of 6 channels
// (R, G, B, depth, weight, hole) or 7 (and the view-dependent flag), exact, written
// atomically.

#include <filesystem>
#include <string>

#include "odibr/film.h"
#include "odibr/render_job.h"

namespace odibr {

// The pixels of `rect` of a view's film.
[[nodiscard]] Film cropFilm(const Film& film, const PixelRect& rect);
// `tile` written into `film` at the rect's place.
void pasteFilm(Film& film, const Film& tile, const PixelRect& rect);

void writePart(const std::filesystem::path& file, const Film& tile);
// Throws odibr::Error naming the file when it is not a part of that size.
[[nodiscard]] Film readPart(const std::filesystem::path& file, int width, int height);
// The same check from the file's header alone, without decoding its pixels.
void checkPart(const std::filesystem::path& file, int width, int height);

}  // namespace odibr
