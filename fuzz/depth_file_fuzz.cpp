// Fuzzes the depth decoders: the input is a depth file (the format follows ODIBR_FUZZ_EXTENSION,
// .png for 16-bit inverse depth, .exr for float depth), loaded as the depth map of a camera
// that declares the file's own size, so that the decoder runs rather than the size check. A
// file either loads or is refused with odibr::Error; every loaded depth is 0 (invalid, and
// counted) or a valid depth.

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "odibr/error.h"
#include "odibr/image_io.h"
#include "odibr/lightfield.h"
#include "scratch_file.h"

namespace fs = std::filesystem;

namespace {

// Decoding larger images proves nothing more and would only slow the fuzzer down.
constexpr std::size_t kMaxFuzzPixels = std::size_t(1) << 20;

struct HeaderSeen {};

// The camera a file's header fits. The input's size picks the variant of the depth code
// (linear or inverse quantization, perspective or equirectangular), so that mutations try all.
odibr::CameraEntry cameraFor(const odibr::ImageHeader& header, std::size_t variant) {
    odibr::CameraEntry entry;
    odibr::Camera& camera = entry.camera;
    camera.name = "fuzz";
    camera.width = header.width;
    camera.height = header.height;
    camera.projection =
        variant & 2 ? odibr::Projection::Equirectangular : odibr::Projection::Perspective;
    camera.fx = camera.fy = std::max(header.width, header.height);
    camera.cx = header.width / 2.0;
    camera.cy = header.height / 2.0;
    camera.depth_near = 0.1;
    camera.depth_far = 1000;
    entry.bit_depth_depth = header.is_float ? 16 : std::clamp(header.bits, 1, 16);
    entry.has_invalid_depth = true;
    entry.depth_quantization =
        variant & 1 ? odibr::DepthQuantization::Linear : odibr::DepthQuantization::Inverse;
    entry.depth_is_distance = header.is_float;
    return entry;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const fs::path& file = odibr::fuzz::scratchFile(ODIBR_FUZZ_EXTENSION);
    if (!odibr::fuzz::writeScratch(file, data, size)) std::abort();
    odibr::ImageHeader header;
    try {
        (void)odibr::readImageFile(file, "depth", [&](const odibr::ImageHeader& h) {
            header = h;
            throw HeaderSeen{};
        });
        return 0;  // the check always stops reading
    } catch (const HeaderSeen&) {
    } catch (const odibr::Error&) {
        return 0;
    }
    if (std::size_t(header.width) * std::size_t(header.height) > kMaxFuzzPixels) return 0;

    const odibr::CameraEntry entry = cameraFor(header, size);
    odibr::Image depth;
    std::size_t invalid = 0;
    try {
        depth = odibr::loadDepth(file, entry, invalid);
    } catch (const odibr::Error&) {
        return 0;
    }
    std::size_t zeros = 0;
    for (const float z : depth.pixels) {
        if (z == 0) {
            ++zeros;
        } else if (!odibr::isValidDepth(z)) {
            std::abort();
        }
    }
    if (zeros != invalid || depth.pixelCount() != std::size_t(header.width) * header.height) {
        std::abort();
    }
    return 0;
}
