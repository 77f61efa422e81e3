// libodibr_oiio.so: OpenImageIO's readers and writers behind src/io/oiio_module.h.

#include <OpenImageIO/imageio.h>

#include <type_traits>

#include "io/image_codecs.h"
#include "io/oiio_module.h"

using odibr::codec::firstLine;

extern "C" {

std::string odibr_oiio_read(const std::string& file,
                            const std::function<void(const odibr::ImageHeader&, bool)>& accept,
                            std::vector<std::string>& channel_names, std::vector<float>& pixels) {
    auto input = OIIO::ImageInput::open(file);
    if (!input) return "cannot read image: " + firstLine(OIIO::geterror());
    const OIIO::ImageSpec& spec = input->spec();
    odibr::ImageHeader header;
    header.width = spec.width;
    header.height = spec.height;
    header.channels = spec.nchannels;
    header.is_float = spec.format.basetype == OIIO::TypeDesc::FLOAT ||
                      spec.format.basetype == OIIO::TypeDesc::HALF ||
                      spec.format.basetype == OIIO::TypeDesc::DOUBLE;
    header.bits = spec.get_int_attribute("oiio:BitsPerSample", int(spec.format.size() * 8));
    accept(header, spec.depth == 1 && !spec.deep);
    channel_names = spec.channelnames;
    pixels.resize(std::size_t(spec.width) * std::size_t(spec.height) * std::size_t(spec.nchannels));
    if (!input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data())) {
        return "cannot decode image: " + firstLine(input->geterror());
    }
    return "";
}

std::string odibr_oiio_write(const std::string& file, const std::string& temporary, int width,
                             int height, int channels, int bits, const float* pixels) {
    auto output = OIIO::ImageOutput::create(file);
    if (!output) return "no writer: " + firstLine(OIIO::geterror());
    const OIIO::TypeDesc format = bits == 8    ? OIIO::TypeDesc::UINT8
                                  : bits == 16 ? OIIO::TypeDesc::UINT16
                                               : OIIO::TypeDesc::FLOAT;
    OIIO::ImageSpec spec(width, height, channels, format);
    if (channels == 1 && bits == 32) spec.channelnames = {"Y"};
    // No time stamp, so that the same image always gives the same bytes.
    spec.attribute("DateTime", "");
    if (!output->open(temporary, spec) || !output->write_image(OIIO::TypeDesc::FLOAT, pixels) ||
        !output->close()) {
        return "cannot write image: " + firstLine(output->geterror());
    }
    return "";
}
}

static_assert(std::is_same_v<decltype(&odibr_oiio_read), odibr::oiio_module::ReadFunction>);
static_assert(std::is_same_v<decltype(&odibr_oiio_write), odibr::oiio_module::WriteFunction>);
