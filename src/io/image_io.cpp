#include "odibr/image_io.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <vector>

#include "image_codecs.h"
#include "odibr/atomic_file.h"
#include "odibr/error.h"

namespace odibr {

namespace fs = std::filesystem;

namespace {

std::string sizeText(long long width, long long height) {
    return std::to_string(width) + "x" + std::to_string(height);
}

std::uint32_t crc32Update(std::uint32_t crc, const unsigned char* data, std::size_t size) {
    static const auto table = [] {
        std::array<std::uint32_t, 256> t{};
        for (std::uint32_t n = 0; n < 256; ++n) {
            std::uint32_t c = n;
            for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xedb88320u ^ (c >> 1) : c >> 1;
            t[n] = c;
        }
        return t;
    }();
    for (std::size_t i = 0; i < size; ++i) crc = table[(crc ^ data[i]) & 0xffu] ^ (crc >> 8);
    return crc;
}

enum class Format { Png, Exr, Other };

// The format a file's first 8 bytes announce; `in` is left just past them.
Format formatOf(std::istream& in) {
    static const unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    static const unsigned char kExrMagic[4] = {0x76, 0x2f, 0x31, 0x01};
    unsigned char head[8];
    if (!in.read(reinterpret_cast<char*>(head), 8)) return Format::Other;
    if (std::memcmp(head, kPngSignature, 8) == 0) return Format::Png;
    if (std::memcmp(head, kExrMagic, 4) == 0) return Format::Exr;
    return Format::Other;
}

// The chunk structure of a PNG (lengths, CRCs, IHDR first, IEND last) is checked first,
// streaming, without allocating what the file declares, so that a truncated or corrupt file is
// refused with what is wrong with it. `in` stands just past the signature.
void checkPngChunks(std::istream& in, const fs::path& file, const std::string& field) {
    unsigned char head[8];
    const auto bigEndian = [](const unsigned char* b) {
        return std::uint32_t(b[0]) << 24 | std::uint32_t(b[1]) << 16 | std::uint32_t(b[2]) << 8 |
               std::uint32_t(b[3]);
    };
    std::vector<unsigned char> buffer(1 << 16);
    for (bool first = true;; first = false) {
        if (!in.read(reinterpret_cast<char*>(head), 8)) {
            throw Error(file.string(), field, "", "truncated PNG (no IEND chunk)");
        }
        const std::uint32_t length = bigEndian(head);
        const std::string type(reinterpret_cast<const char*>(head + 4), 4);
        if (length > 0x7fffffffu || (first && type != "IHDR")) {
            throw Error(file.string(), field, "", "corrupt PNG (bad chunk " + type + ")");
        }
        std::uint32_t crc = crc32Update(0xffffffffu, head + 4, 4);
        for (std::uint32_t left = length; left > 0;) {
            const std::uint32_t n = std::min<std::uint32_t>(left, std::uint32_t(buffer.size()));
            if (!in.read(reinterpret_cast<char*>(buffer.data()), n)) {
                throw Error(file.string(), field, "", "truncated PNG (in chunk " + type + ")");
            }
            crc = crc32Update(crc, buffer.data(), n);
            left -= n;
        }
        if (!in.read(reinterpret_cast<char*>(head), 4)) {
            throw Error(file.string(), field, "", "truncated PNG (in chunk " + type + ")");
        }
        if (bigEndian(head) != (crc ^ 0xffffffffu)) {
            throw Error(file.string(), field, "",
                        "corrupt PNG (CRC mismatch in chunk " + type + ")");
        }
        if (type == "IEND") return;
    }
}

// OpenEXR allocates every header attribute at the size the file declares before reading it,
// so a few bytes declaring a huge attribute cost gigabytes. The attributes of an EXR file's
// first header are therefore checked against the bytes the file holds. Anything that does not
// parse as such a header is left to the reader. `in` stands just past the magic number and
// version.
void checkExrHeader(std::istream& in, std::uintmax_t file_size, const fs::path& file,
                    const std::string& field) {
    const auto readName = [&](std::string& name) {
        name.clear();
        for (char c; in.get(c);) {
            if (c == '\0') return true;
            if (name.size() >= 255) return false;
            name += c;
        }
        return false;
    };
    std::string name, type;
    while (readName(name) && !name.empty() && readName(type)) {
        unsigned char b[4];
        if (!in.read(reinterpret_cast<char*>(b), 4)) return;
        const std::uint32_t size = std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 |
                                   std::uint32_t(b[2]) << 16 | std::uint32_t(b[3]) << 24;
        const auto here = in.tellg();
        if (here < 0) return;
        if (size > file_size - std::uintmax_t(here)) {
            throw Error(file.string(), field, "",
                        "corrupt EXR (attribute " + name + " declares " + std::to_string(size) +
                            " bytes past the end of the file)");
        }
        in.seekg(std::streamoff(size), std::ios::cur);
    }
}

}  // namespace

StoredImage readImageFile(const fs::path& file, const std::string& field,
                          const ImageHeaderCheck& check) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
        throw Error(file.string(), field, "",
                    fs::exists(file, ec) ? "not a regular file" : "file not found");
    }
    const std::uintmax_t file_size = fs::file_size(file, ec);  // uintmax_t(-1) on error
    if (file_size == 0) throw Error(file.string(), field, "", "empty file");
    const codec::Accept accept = [&](const ImageHeader& header, bool flat) {
        const std::string size = sizeText(header.width, header.height);
        if (header.width <= 0 || header.height <= 0 || header.channels <= 0 || !flat) {
            throw Error(file.string(), field.empty() ? "size" : field + " size", size,
                        "not a flat 2-D image");
        }
        const std::size_t pixels = std::size_t(header.width) * std::size_t(header.height);
        if (pixels > kMaxImagePixels || pixels * std::size_t(header.channels) > kMaxImageSamples) {
            throw Error(file.string(), field.empty() ? "size" : field + " size",
                        size + "x" + std::to_string(header.channels), "image too large");
        }
        if (check) check(header);
    };
    // One stream for the signature and the structural checks; the codecs open their own.
    std::ifstream in(file, std::ios::binary);
    switch (formatOf(in)) {
        case Format::Png:
            checkPngChunks(in, file, field);
            return codec::readPng(file, field, accept);
        case Format::Exr:
            checkExrHeader(in, file_size, file, field);
            return codec::readExr(file, field, accept);
        case Format::Other:
            break;
    }
    return codec::readWithOiio(file, field, accept);
}

int channelEndingWith(const StoredImage& stored, const std::string& suffix) {
    for (std::size_t c = 0; c < stored.channel_names.size(); ++c) {
        const std::string& name = stored.channel_names[c];
        if (name.size() >= suffix.size() &&
            name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
            return int(c);
        }
    }
    return -1;
}

void writeImageFile(const fs::path& file, const Image& image, SampleType type) {
    std::string extension = file.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    writeAtomically(file, [&](const fs::path& temporary) {
        if (extension == ".png" && type != SampleType::Float) {
            codec::writePng(file, temporary, image, type);
        } else if (extension == ".exr" && type == SampleType::Float) {
            codec::writeExr(file, temporary, image);
        } else {
            codec::writeWithOiio(file, temporary, image, type);
        }
    });
}

std::vector<std::uint8_t> uint8Samples(const Image& image) {
    std::vector<std::uint8_t> samples(image.pixels.size());
    for (std::size_t i = 0; i < samples.size(); ++i) {
        samples[i] = std::uint8_t(codec::quantizedSample(image.pixels[i], 255.0f));
    }
    return samples;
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
