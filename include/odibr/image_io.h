#pragma once
// Image files through OpenImageIO (PNG 8/16-bit, JPEG, EXR, TIFF, ...).

#include <cstddef>
#include <filesystem>

#include "odibr/image.h"

namespace odibr {

// Images larger than this are refused before anything is allocated.
constexpr std::size_t kMaxImagePixels = std::size_t(1) << 28;

struct StoredImage {
    Image image;            // integer samples scaled to [0, 1]; float samples as stored
    int bits = 0;           // bits per sample in the file
    bool is_float = false;  // float/half samples (EXR, float TIFF)
};

// Reads every channel of the first subimage; throws odibr::Error naming the file.
[[nodiscard]] StoredImage readImageFile(const std::filesystem::path& file);

enum class SampleType { Uint8, Uint16, Float };
// Writes values as stored (integer types: [0, 1] scaled and rounded), atomically.
void writeImageFile(const std::filesystem::path& file, const Image& image, SampleType type);

[[nodiscard]] Image srgbDecoded(const Image& encoded);
[[nodiscard]] Image srgbEncoded(const Image& linear);

}  // namespace odibr
