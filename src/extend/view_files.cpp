#include "view_files.h"

#include <OpenImageIO/imageio.h>

#include "odibr/atomic_file.h"
#include "odibr/error.h"
#include "odibr/image_io.h"

namespace odibr {

namespace {

// OpenEXR files otherwise carry the time they were written.
void writeDepthExr(const std::filesystem::path& file, const Image& depth) {
    writeAtomically(file, [&](const std::filesystem::path& temporary) {
        auto output = OIIO::ImageOutput::create(temporary.string());
        if (!output) throw Error(file.string(), "", "", "no writer: " + OIIO::geterror());
        OIIO::ImageSpec spec(depth.width, depth.height, 1, OIIO::TypeDesc::FLOAT);
        spec.channelnames = {"Y"};
        spec.attribute("DateTime", "");  // an empty DateTime is left out
        if (!output->open(temporary.string(), spec) ||
            !output->write_image(OIIO::TypeDesc::FLOAT, depth.pixels.data()) || !output->close()) {
            throw Error(file.string(), "", "", "cannot write image: " + output->geterror());
        }
    });
}

}  // namespace

void writeViewFiles(const std::filesystem::path& dir, const std::string& name, const Film& film) {
    const FilmFiles files = filmFilesOf(name);
    writeImageFile(dir / files.color, srgbEncoded(film.rgb), SampleType::Uint8);
    writeDepthExr(dir / files.depth, film.depth);
    Image mask(film.width(), film.height(), 1);
    for (std::size_t i = 0; i < film.holes.size(); ++i)
        mask.pixels[i] = film.holes[i] ? 1.0f : 0.0f;
    writeImageFile(dir / files.holes, mask, SampleType::Uint8);
}

}  // namespace odibr
