#pragma once
// Image files: PNG (libpng) and OpenEXR read and written by odibr itself, other formats (JPEG,
// TIFF, ...) through OpenImageIO, loaded on first use (src/io/image_codecs.h).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "odibr/image.h"

namespace odibr {

// Images larger than this are refused before anything is allocated.
constexpr std::size_t kMaxImagePixels = std::size_t(1) << 28;
// ... and so are images with more samples (pixels × channels) than this.
constexpr std::size_t kMaxImageSamples = std::size_t(4) << 28;

// What a file's header says, known before any pixel is decoded.
struct ImageHeader {
    int width = 0;
    int height = 0;
    int channels = 0;
    int bits = 0;           // bits per sample in the file
    bool is_float = false;  // float/half samples (EXR, float TIFF)
};

struct StoredImage {
    Image image;            // integer samples scaled to [0, 1]; float samples as stored
    int bits = 0;           // bits per sample in the file
    bool is_float = false;  // float/half samples (EXR, float TIFF)
    std::vector<std::string> channel_names;  // as the file names them ("R", "Layer.Depth.Z")
};

// The first channel whose name ends in `suffix` ("Depth.Z" of "ViewLayer.Depth.Z"), or -1.
[[nodiscard]] int channelEndingWith(const StoredImage& stored, const std::string& suffix);

// Checks a header before the pixels are allocated and decoded; throws odibr::Error to refuse.
using ImageHeaderCheck = std::function<void(const ImageHeader&)>;

// Reads every channel of the first subimage; throws odibr::Error naming the file and `field`
// (what the file is, e.g. "camera 'v001' colour"; may be empty). `check`, when given, sees the
// header first.
[[nodiscard]] StoredImage readImageFile(const std::filesystem::path& file,
                                        const std::string& field = "",
                                        const ImageHeaderCheck& check = {});

enum class SampleType { Uint8, Uint16, Float };
// Writes values as stored (integer types: [0, 1] scaled and rounded), atomically.
void writeImageFile(const std::filesystem::path& file, const Image& image, SampleType type);
// The 8-bit samples writeImageFile stores for SampleType::Uint8 (clamped to [0, 1], rounded).
[[nodiscard]] std::vector<std::uint8_t> uint8Samples(const Image& image);

[[nodiscard]] Image srgbDecoded(const Image& encoded);
[[nodiscard]] Image srgbEncoded(const Image& linear);

}  // namespace odibr
