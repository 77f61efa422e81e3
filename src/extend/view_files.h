#pragma once
// The files of one extension view, as writeFilm names them, written so that rendering the same
// view again yields the same bytes (a rerun or another shard then writes identical files).

#include <filesystem>
#include <string>

#include "odibr/film.h"

namespace odibr {

void writeViewFiles(const std::filesystem::path& dir, const std::string& name, const Film& film);

}  // namespace odibr
