// OpenEXR: the first part's data window read as float samples, its channels in OpenImageIO's
// canonical order (by layer, then R, G, B, ... A, ... Z before other names: "R", "G", "B" for
// colour however the file sorts them); float images written, ZIP-compressed (one channel: RLE).

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfPartType.h>
#include <ImfRgbaFile.h>

#include <strings.h>
#include <algorithm>
#include <array>
#include <cstring>
#include <vector>

#include "image_codecs.h"
#include "odibr/error.h"

namespace odibr::codec {

namespace fs = std::filesystem;

namespace {

struct ChannelOrder {
    std::string name, layer, suffix;
    Imf::Channel channel;
    int special;
};

// Whether a channel of [begin, end) has this suffix (case-insensitive, as OpenImageIO compares).
template <typename It>
bool hasSuffix(It begin, It end, const char* suffix) {
    return std::any_of(begin, end, [&](const ChannelOrder& c) {
        return strcasecmp(c.suffix.c_str(), suffix) == 0;
    });
}

// The rank of a channel's suffix in the canonical order; layers with X and Y or Z (positions,
// normals) keep X, Y, Z together.
int specialRank(const std::string& suffix, bool xyz) {
    static const char* kUsual[] = {"R",    "Red",  "G",  "Green", "B",     "Blue", "Y",
                                   "real", "imag", "A",  "Alpha", "AR",    "RA",   "AG",
                                   "GA",   "AB",   "BA", "Z",     "Depth", "Zback"};
    static const char* kXyz[] = {"R",  "Red", "G",    "Green", "B",  "Blue",  "X",
                                 "Y",  "Z",   "real", "imag",  "A",  "Alpha", "AR",
                                 "RA", "AG",  "GA",   "AB",    "BA", "Depth", "Zback"};
    const auto rank = [&](const auto& names) {
        for (std::size_t i = 0; i < std::size(names); ++i) {
            if (strcasecmp(suffix.c_str(), names[i]) == 0) return int(i);
        }
        return 10000;
    };
    return xyz ? rank(kXyz) : rank(kUsual);
}

std::vector<ChannelOrder> canonicalChannels(const Imf::ChannelList& list) {
    std::vector<ChannelOrder> channels;
    for (auto c = list.begin(); c != list.end(); ++c) {
        const std::string name = c.name();
        const std::size_t dot = name.find_last_of('.');
        ChannelOrder o{name, dot == std::string::npos ? "" : name.substr(0, dot + 1),
                       dot == std::string::npos ? name : name.substr(dot + 1), c.channel(), 0};
        channels.push_back(o);
    }
    std::stable_sort(channels.begin(), channels.end(),
                     [](const auto& a, const auto& b) { return a.layer < b.layer; });
    for (auto begin = channels.begin(); begin != channels.end();) {
        auto end = begin;
        while (end != channels.end() && end->layer == begin->layer) ++end;
        const auto has = [&](const char* s) { return hasSuffix(begin, end, s); };
        const bool xyz = has("X") && (has("Y") || has("Z"));
        for (auto c = begin; c != end; ++c) c->special = specialRank(c->suffix, xyz);
        std::sort(begin, end, [](const ChannelOrder& a, const ChannelOrder& b) {
            return a.special != b.special ? a.special < b.special : a.suffix < b.suffix;
        });
        begin = end;
    }
    return channels;
}

// Y, RY, BY (and A): luminance and chroma, which OpenEXR's RGBA interface turns into RGB(A).
bool isLuminanceChroma(const std::vector<ChannelOrder>& channels) {
    const auto has = [&](const char* s) { return hasSuffix(channels.begin(), channels.end(), s); };
    if (channels.size() < 3 || channels.size() > 4 || !has("Y") || !has("RY") || !has("BY")) {
        return false;
    }
    return channels.size() == 3 || has("A") || has("Alpha");
}

}  // namespace

StoredImage readExr(const fs::path& file, const std::string& field, const Accept& accept) {
    StoredImage stored;
    try {
        Imf::InputFile input(file.c_str());
        const Imf::Header& h = input.header();
        const Imath::Box2i window = h.dataWindow();
        const long long width = (long long)window.max.x - window.min.x + 1;
        const long long height = (long long)window.max.y - window.min.y + 1;
        const std::vector<ChannelOrder> channels = canonicalChannels(h.channels());
        const bool luminance_chroma = isLuminanceChroma(channels);
        bool all_half = true, all_uint = true;
        for (const ChannelOrder& c : channels) {
            all_half = all_half && c.channel.type == Imf::HALF;
            all_uint = all_uint && c.channel.type == Imf::UINT;
            if (!luminance_chroma && (c.channel.xSampling != 1 || c.channel.ySampling != 1)) {
                throw Error(file.string(), field, "",
                            "cannot read image: subsampled channel " + c.name);
            }
        }
        ImageHeader header;
        header.width = width > 0 && width <= 0x7fffffff ? int(width) : 0;
        header.height = height > 0 && height <= 0x7fffffff ? int(height) : 0;
        header.channels = int(channels.size());
        header.is_float = luminance_chroma || !all_uint;
        header.bits = all_half || luminance_chroma ? 16 : 32;
        accept(header, !h.hasType() || !Imf::isDeepData(h.type()));

        stored.bits = header.bits;
        stored.is_float = header.is_float;
        stored.image = Image(header.width, header.height, header.channels);
        float* base = stored.image.pixels.data();
        const std::size_t xstride = sizeof(float) * std::size_t(header.channels);
        const std::size_t ystride = xstride * std::size_t(header.width);
        // OpenEXR addresses the frame buffer by absolute pixel position.
        char* origin = reinterpret_cast<char*>(base) - std::ptrdiff_t(window.min.x) * xstride -
                       std::ptrdiff_t(window.min.y) * ystride;
        if (luminance_chroma) {
            Imf::RgbaInputFile rgba(file.c_str());
            std::vector<Imf::Rgba> pixels(std::size_t(header.width) * header.height);
            rgba.setFrameBuffer(
                pixels.data() - window.min.x - std::ptrdiff_t(window.min.y) * header.width, 1,
                std::size_t(header.width));
            rgba.readPixels(window.min.y, window.max.y);
            stored.channel_names = {"R", "G", "B"};
            if (header.channels == 4) stored.channel_names.push_back("A");
            for (std::size_t p = 0; p < pixels.size(); ++p) {
                const float v[4] = {pixels[p].r, pixels[p].g, pixels[p].b, pixels[p].a};
                for (int c = 0; c < header.channels; ++c) base[p * header.channels + c] = v[c];
            }
            return stored;
        }
        Imf::FrameBuffer frame;
        for (std::size_t c = 0; c < channels.size(); ++c) {
            stored.channel_names.push_back(channels[c].name);
            frame.insert(channels[c].name, Imf::Slice(Imf::FLOAT, origin + c * sizeof(float),
                                                      xstride, ystride, 1, 1, 0.0));
        }
        input.setFrameBuffer(frame);
        input.readPixels(window.min.y, window.max.y);
        // Integer channels as OpenImageIO presents them: scaled to [0, 1].
        for (std::size_t c = 0; c < channels.size(); ++c) {
            if (channels[c].channel.type != Imf::UINT) continue;
            for (std::size_t p = c; p < stored.image.pixels.size(); p += channels.size()) {
                stored.image.pixels[p] = float(double(stored.image.pixels[p]) / 4294967295.0);
            }
        }
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        throw Error(file.string(), field, "", "cannot read image: " + firstLine(e.what()));
    }
    return stored;
}

void writeExr(const fs::path& file, const fs::path& temporary, const Image& image) {
    static const char* kNames[4] = {"R", "G", "B", "A"};
    try {
        Imf::Header header(image.width, image.height);
        // A float depth map's mantissas barely compress: ZIP saved 17 % of a rendered 1024²
        // map's bytes (38 % at 256²) for 8–10 times the CPU of RLE, more than the forward
        // warper spends rendering the view. RLE still folds the runs of flat or quantised depth.
        header.compression() = image.channels == 1 ? Imf::RLE_COMPRESSION : Imf::ZIP_COMPRESSION;
        std::vector<std::string> names;
        for (int c = 0; c < image.channels; ++c) {
            names.push_back(image.channels == 1 ? std::string("Y")
                            : c < 4             ? std::string(kNames[c])
                                                : "channel" + std::to_string(c));
            header.channels().insert(names.back(), Imf::Channel(Imf::FLOAT));
        }
        Imf::FrameBuffer frame;
        const std::size_t xstride = sizeof(float) * std::size_t(image.channels);
        char* base = reinterpret_cast<char*>(const_cast<float*>(image.pixels.data()));
        for (int c = 0; c < image.channels; ++c) {
            frame.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xstride,
                                              xstride * std::size_t(image.width)));
        }
        Imf::OutputFile output(temporary.c_str(), header);
        output.setFrameBuffer(frame);
        output.writePixels(image.height);
    } catch (const std::exception& e) {
        throw Error(file.string(), "", "", "cannot write image: " + firstLine(e.what()));
    }
}

}  // namespace odibr::codec
