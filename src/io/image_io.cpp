#include "odibr/image_io.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>

#include "odibr/atomic_file.h"
#include "odibr/error.h"

namespace odibr {

namespace fs = std::filesystem;

StoredImage readImageFile(const fs::path& file) {
    if (!fs::is_regular_file(file)) throw Error(file.string(), "", "", "file not found");
    auto input = OIIO::ImageInput::open(file.string());
    if (!input) throw Error(file.string(), "", "", "cannot read image: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = input->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.depth != 1) {
        throw Error(file.string(), "size",
                    std::to_string(spec.width) + "x" + std::to_string(spec.height),
                    "not a 2-D image");
    }
    if (std::size_t(spec.width) * spec.height > kMaxImagePixels) {
        throw Error(file.string(), "size",
                    std::to_string(spec.width) + "x" + std::to_string(spec.height),
                    "image too large");
    }
    StoredImage stored;
    stored.is_float = spec.format.basetype == OIIO::TypeDesc::FLOAT ||
                      spec.format.basetype == OIIO::TypeDesc::HALF ||
                      spec.format.basetype == OIIO::TypeDesc::DOUBLE;
    stored.bits = spec.get_int_attribute("oiio:BitsPerSample", int(spec.format.size() * 8));
    stored.image = Image(spec.width, spec.height, spec.nchannels);
    if (!input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT,
                           stored.image.pixels.data())) {
        throw Error(file.string(), "", "", "cannot decode image: " + input->geterror());
    }
    return stored;
}

void writeImageFile(const fs::path& file, const Image& image, SampleType type) {
    writeAtomically(file, [&](const fs::path& temporary) {
        auto output = OIIO::ImageOutput::create(temporary.string());
        if (!output) throw Error(file.string(), "", "", "no writer: " + OIIO::geterror());
        const OIIO::TypeDesc format = type == SampleType::Uint8    ? OIIO::TypeDesc::UINT8
                                      : type == SampleType::Uint16 ? OIIO::TypeDesc::UINT16
                                                                   : OIIO::TypeDesc::FLOAT;
        OIIO::ImageSpec spec(image.width, image.height, image.channels, format);
        if (image.channels == 1 && type == SampleType::Float) spec.channelnames = {"Y"};
        if (!output->open(temporary.string(), spec) ||
            !output->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data()) ||
            !output->close()) {
            throw Error(file.string(), "", "", "cannot write image: " + output->geterror());
        }
    });
}

Image srgbDecoded(const Image& encoded) {
    Image linear = encoded;
    std::transform(linear.pixels.begin(), linear.pixels.end(), linear.pixels.begin(),
                   [](float v) { return srgbToLinear(v); });
    return linear;
}

Image srgbEncoded(const Image& linear) {
    Image encoded = linear;
    std::transform(encoded.pixels.begin(), encoded.pixels.end(), encoded.pixels.begin(),
                   [](float v) { return linearToSrgb(v); });
    return encoded;
}

}  // namespace odibr
