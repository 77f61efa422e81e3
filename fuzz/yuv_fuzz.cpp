// Fuzzes the raw YUV reader: the input's first bytes pick the declared format (size, bit depth,
// chroma), the rest is the file. A file either reads, frame by frame, or is refused with
// odibr::Error; every frame read converts to colour, and to depth that is 0 (invalid) or valid.

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "odibr/error.h"
#include "odibr/lightfield.h"
#include "odibr/yuv.h"
#include "scratch_file.h"

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kFormatBytes = 3;
// Reading more frames of one input proves nothing the first few do not.
constexpr std::size_t kMaxFramesRead = 4;

// Small sizes (1 to 32 pixels, odd ones included) keep the fuzzer fast and test the rounding
// of the chroma planes.
odibr::YuvFormat formatOf(const std::uint8_t* bytes) {
    odibr::YuvFormat format;
    format.width = 1 + bytes[0] % 32;
    format.height = 1 + bytes[1] % 32;
    format.bits = 1 + bytes[2] % 16;
    format.chroma = bytes[2] & 16 ? odibr::ChromaFormat::Yuv400 : odibr::ChromaFormat::Yuv420;
    return format;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < kFormatBytes) return 0;
    const odibr::YuvFormat format = formatOf(data);
    const fs::path& file = odibr::fuzz::scratchFile(".yuv");
    if (!odibr::fuzz::writeScratch(file, data + kFormatBytes, size - kFormatBytes)) std::abort();
    std::size_t frames = 0;
    try {
        frames = odibr::yuvFrameCount(file, format);
    } catch (const odibr::Error&) {
        return 0;
    }
    if (frames * format.frameBytes() != size - kFormatBytes) std::abort();
    for (std::size_t k = 0; k < std::min(frames, kMaxFramesRead); ++k) {
        odibr::YuvFrame frame;
        try {
            frame = odibr::readYuvFrame(file, format, k);
        } catch (const odibr::Error&) {
            continue;  // a code above the bit depth
        }
        const std::size_t pixels = std::size_t(format.width) * format.height;
        if (frame.y.size() != pixels) std::abort();
        if (format.chroma == odibr::ChromaFormat::Yuv420) {
            const odibr::Image rgb = odibr::yuvToRgb(frame, {});
            if (rgb.pixelCount() != pixels) std::abort();
        }
        const odibr::Image depth = odibr::depthFromYuv(frame, 0.1, 1000, true);
        for (const float z : depth.pixels) {
            if (z != 0 && !odibr::isValidDepth(z)) std::abort();
        }
    }
    return 0;
}
