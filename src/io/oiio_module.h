#pragma once
// The interface of libodibr_oiio.so, the module that reads and writes the formats odibr does
// not itself (JPEG, TIFF, HDR, ...) through OpenImageIO. libodibr loads it on first use, from
// its own folder, so that OpenImageIO's shared libraries (a few hundred, ≈ 0.4 CPU-s to load)
// cost only the processes that need them. Plain types only: the module links OpenImageIO and
// nothing of odibr.

#include <functional>
#include <string>
#include <vector>

#include "odibr/image_io.h"

namespace odibr::oiio_module {

constexpr const char* kFileName = "libodibr_oiio.so";

// Reads the first subimage of `file`. `accept(header, flat)` sees the header first and may
// throw. Returns "" or what failed, beginning "cannot read image" or "cannot decode image".
using ReadFunction = std::string (*)(const std::string& file,
                                     const std::function<void(const ImageHeader&, bool)>& accept,
                                     std::vector<std::string>& channel_names,
                                     std::vector<float>& pixels);
constexpr const char* kReadSymbol = "odibr_oiio_read";

// Writes `pixels` (interleaved, [0, 1] for integer `bits` 8 or 16; 32: float) to `temporary`,
// in the format `file`'s extension names. Returns "" or what failed.
using WriteFunction = std::string (*)(const std::string& file, const std::string& temporary,
                                      int width, int height, int channels, int bits,
                                      const float* pixels);
constexpr const char* kWriteSymbol = "odibr_oiio_write";

}  // namespace odibr::oiio_module
