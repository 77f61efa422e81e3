#pragma once
// The image codecs behind image_io.h: PNG (libpng) and OpenEXR, which light fields and films
// use, read and written here; every other format through OpenImageIO, in a module loaded on
// first use (oiio_module.h) so that a process that never needs it does not pay for loading its
// few hundred shared libraries.
//
// Readers throw odibr::Error(file, field, "", message); `accept` sees the header before any
// pixel is allocated and may throw to refuse the file.

#include <filesystem>
#include <functional>
#include <string>

#include "odibr/image_io.h"

namespace odibr::codec {

// `flat`: a 2-D image of one layer (neither a volume nor deep samples).
using Accept = std::function<void(const ImageHeader& header, bool flat)>;

[[nodiscard]] StoredImage readPng(const std::filesystem::path& file, const std::string& field,
                                  const Accept& accept);
[[nodiscard]] StoredImage readExr(const std::filesystem::path& file, const std::string& field,
                                  const Accept& accept);
[[nodiscard]] StoredImage readWithOiio(const std::filesystem::path& file, const std::string& field,
                                       const Accept& accept);

// Each writes `temporary` (its name need not end in the format's extension); `file` is the
// name errors report.
void writePng(const std::filesystem::path& file, const std::filesystem::path& temporary,
              const Image& image, SampleType type);
void writeExr(const std::filesystem::path& file, const std::filesystem::path& temporary,
              const Image& image);
void writeWithOiio(const std::filesystem::path& file, const std::filesystem::path& temporary,
                   const Image& image, SampleType type);

// The first line of a library's message (they can span lines; odibr reports one per error).
[[nodiscard]] inline std::string firstLine(const std::string& text) {
    const std::string line = text.substr(0, text.find('\n'));
    return line.empty() ? std::string("unknown error") : line;
}

// A [0, 1] value as the integer sample of `max` (255 or 65535): clamped, rounded half up; NaN
// is 0.
[[nodiscard]] inline unsigned quantizedSample(float v, float max) {
    if (!(v > 0)) return 0;
    const float scaled = v * max + 0.5f;
    return scaled >= max ? unsigned(max) : unsigned(scaled);
}

}  // namespace odibr::codec
