// PNG through libpng: 1–16-bit grey, grey + alpha, RGB, RGBA and palette images read as float
// samples in [0, 1] (palettes and transparency expanded, as OpenImageIO presents them); 8- and
// 16-bit images of 1 to 4 channels written.

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <vector>

#include "image_codecs.h"
#include "odibr/error.h"

namespace odibr::codec {

namespace fs = std::filesystem;

namespace {

// libpng reports errors through a callback that must not return: it jumps back to the setjmp
// of the function that called libpng, which then returns false. No object with a destructor
// lives in those functions' frames.
struct PngState {
    std::FILE* file = nullptr;
    png_structp png = nullptr;
    png_infop info = nullptr;
    bool writing = false;
    char message[256] = "";

    ~PngState() {
        if (png && writing) png_destroy_write_struct(&png, info ? &info : nullptr);
        if (png && !writing) png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
        if (file) std::fclose(file);
    }
};

[[noreturn]] void onError(png_structp png, png_const_charp message) {
    auto* state = static_cast<PngState*>(png_get_error_ptr(png));
    std::snprintf(state->message, sizeof state->message, "%s", message ? message : "libpng error");
    png_longjmp(png, 1);
}

void onWarning(png_structp, png_const_charp) {}

struct PngLayout {
    png_uint_32 width = 0, height = 0;
    int bits = 0;      // per sample, as stored
    int channels = 0;  // after expansion
    int sample_bytes = 1;
    std::size_t row_bytes = 0;
};

// The header, with the transformations that expand palettes, low bit depths and transparency
// set up; false with state.message where libpng fails.
bool readLayout(PngState& state, PngLayout& layout) {
    if (setjmp(png_jmpbuf(state.png))) return false;
    png_init_io(state.png, state.file);
    png_read_info(state.png, state.info);
    int bits = 0, colour = 0;
    png_get_IHDR(state.png, state.info, &layout.width, &layout.height, &bits, &colour, nullptr,
                 nullptr, nullptr);
    layout.bits = colour == PNG_COLOR_TYPE_PALETTE ? 8 : bits;
    if (colour == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(state.png);
    if (colour == PNG_COLOR_TYPE_GRAY && bits < 8) png_set_expand_gray_1_2_4_to_8(state.png);
    if (png_get_valid(state.png, state.info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(state.png);
    if (bits == 16) png_set_swap(state.png);  // samples in the machine's byte order
    png_set_interlace_handling(state.png);
    png_read_update_info(state.png, state.info);
    layout.channels = png_get_channels(state.png, state.info);
    layout.sample_bytes = bits == 16 ? 2 : 1;
    layout.row_bytes = png_get_rowbytes(state.png, state.info);
    return true;
}

bool readRows(PngState& state, png_bytep* rows) {
    if (setjmp(png_jmpbuf(state.png))) return false;
    png_read_image(state.png, rows);
    return true;
}

constexpr int kPngCompressionLevel = 2;

bool writeRows(PngState& state, const PngLayout& layout, png_bytep* rows) {
    if (setjmp(png_jmpbuf(state.png))) return false;
    static const int kColourTypes[5] = {0, PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA,
                                        PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_RGB_ALPHA};
    png_init_io(state.png, state.file);
    png_set_IHDR(state.png, state.info, layout.width, layout.height, layout.bits,
                 kColourTypes[layout.channels], PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    // zlib's level 6 (libpng's default) took 3–5 times level 2's CPU for files 9–21 % smaller
    // (a rendered 1024² view: 99 against 35 ms; 256²: 22 against 5 ms); renders write two a view.
    png_set_compression_level(state.png, kPngCompressionLevel);
    png_write_info(state.png, state.info);
    if (layout.bits == 16) png_set_swap(state.png);
    png_write_image(state.png, rows);
    png_write_end(state.png, nullptr);
    return true;
}

std::vector<std::string> channelNames(int channels) {
    switch (channels) {
        case 1:
            return {"Y"};
        case 2:
            return {"Y", "A"};
        case 3:
            return {"R", "G", "B"};
        default:
            return {"R", "G", "B", "A"};
    }
}

}  // namespace

StoredImage readPng(const fs::path& file, const std::string& field, const Accept& accept) {
    const auto fail = [&](const std::string& what, const char* message) {
        throw Error(file.string(), field, "", what + ": " + (*message ? message : "libpng error"));
    };
    PngState state;
    state.file = std::fopen(file.c_str(), "rb");
    if (!state.file)
        throw Error(file.string(), field, "", std::string("cannot open: ") + std::strerror(errno));
    state.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, onError, onWarning);
    if (state.png) state.info = png_create_info_struct(state.png);
    if (!state.info) throw Error(file.string(), field, "", "cannot read image: out of memory");
    // Sizes are checked by `accept`, before anything of that size is allocated.
    png_set_user_limits(state.png, 0x7fffffff, 0x7fffffff);
    PngLayout layout;
    if (!readLayout(state, layout)) fail("cannot read image", state.message);

    ImageHeader header;
    header.width = int(layout.width);
    header.height = int(layout.height);
    header.channels = layout.channels;
    header.bits = layout.bits;
    header.is_float = false;
    accept(header, true);

    std::vector<unsigned char> data(layout.row_bytes * layout.height);
    std::vector<png_bytep> rows(layout.height);
    for (png_uint_32 y = 0; y < layout.height; ++y) rows[y] = &data[y * layout.row_bytes];
    if (!readRows(state, rows.data())) fail("cannot decode image", state.message);

    StoredImage stored;
    stored.bits = layout.bits;
    stored.is_float = false;
    stored.channel_names = channelNames(layout.channels);
    stored.image = Image(header.width, header.height, header.channels);
    std::vector<float>& out = stored.image.pixels;
    if (layout.sample_bytes == 2) {
        constexpr float kScale = 1.0f / 65535.0f;
        for (std::size_t i = 0; i < out.size(); ++i) {
            std::uint16_t v;
            std::memcpy(&v, &data[2 * i], 2);
            out[i] = float(v) * kScale;
        }
    } else {
        constexpr float kScale = 1.0f / 255.0f;
        for (std::size_t i = 0; i < out.size(); ++i) out[i] = float(data[i]) * kScale;
    }
    return stored;
}

void writePng(const fs::path& file, const fs::path& temporary, const Image& image,
              SampleType type) {
    if (image.channels < 1 || image.channels > 4) {
        throw Error(file.string(), "channels", std::to_string(image.channels),
                    "a PNG holds 1 to 4 channels");
    }
    PngLayout layout;
    layout.width = png_uint_32(image.width);
    layout.height = png_uint_32(image.height);
    layout.channels = image.channels;
    layout.bits = type == SampleType::Uint16 ? 16 : 8;
    layout.sample_bytes = layout.bits / 8;
    layout.row_bytes = std::size_t(image.width) * image.channels * layout.sample_bytes;
    std::vector<unsigned char> data(layout.row_bytes * layout.height);
    const float max = layout.bits == 16 ? 65535.0f : 255.0f;
    for (std::size_t i = 0; i < image.pixels.size(); ++i) {
        const unsigned v = quantizedSample(image.pixels[i], max);
        if (layout.bits == 16) {
            const std::uint16_t sample = std::uint16_t(v);
            std::memcpy(&data[2 * i], &sample, 2);
        } else {
            data[i] = static_cast<unsigned char>(v);
        }
    }
    std::vector<png_bytep> rows(layout.height);
    for (png_uint_32 y = 0; y < layout.height; ++y) rows[y] = &data[y * layout.row_bytes];

    PngState state;
    state.writing = true;
    state.file = std::fopen(temporary.c_str(), "wb");
    if (!state.file) {
        throw Error(file.string(), "", "",
                    std::string("cannot write image: ") + std::strerror(errno));
    }
    state.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, onError, onWarning);
    if (state.png) state.info = png_create_info_struct(state.png);
    if (!state.info) throw Error(file.string(), "", "", "cannot write image: out of memory");
    const bool written = writeRows(state, layout, rows.data());
    const bool flushed = std::fflush(state.file) == 0 && !std::ferror(state.file);
    if (!written || !flushed) {
        throw Error(
            file.string(), "", "",
            std::string("cannot write image: ") + (written ? std::strerror(errno) : state.message));
    }
}

}  // namespace odibr::codec
