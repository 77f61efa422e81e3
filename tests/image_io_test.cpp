// Image files: PNG and OpenEXR through odibr's own codecs (samples, bit depths, channel names
// and OpenImageIO's canonical channel order), another format through the OpenImageIO module,
// and the 8-bit quantization.

#include "odibr/image_io.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <gtest/gtest.h>
#include <half.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "odibr/error.h"
#include "odibr/image.h"
#include "test_support.h"

namespace odibr {
namespace {

// Every sample a distinct level of `levels`, so that a swapped channel or row shows.
Image levelsImage(int w, int h, int c, int levels) {
    Image image(w, h, c);
    for (std::size_t i = 0; i < image.pixels.size(); ++i) {
        image.pixels[i] = float((i * 37) % std::size_t(levels + 1)) / float(levels);
    }
    return image;
}

TEST(ImageIo, PngSamplesComeBackAtEveryBitDepthAndChannelCount) {
    const test::ScratchDir dir("image_io_png");
    const std::vector<std::vector<std::string>> names = {
        {"Y"}, {"Y", "A"}, {"R", "G", "B"}, {"R", "G", "B", "A"}};
    for (const SampleType type : {SampleType::Uint8, SampleType::Uint16}) {
        const int levels = type == SampleType::Uint8 ? 255 : 65535;
        for (int c = 1; c <= 4; ++c) {
            const Image image = levelsImage(7, 5, c, levels);
            const auto file = dir / ("image" + std::to_string(c) + ".png");
            writeImageFile(file, image, type);
            const StoredImage stored = readImageFile(file);
            EXPECT_EQ(stored.bits, type == SampleType::Uint8 ? 8 : 16);
            EXPECT_FALSE(stored.is_float);
            EXPECT_EQ(stored.channel_names, names[c - 1]);
            ASSERT_EQ(stored.image.width, 7);
            ASSERT_EQ(stored.image.height, 5);
            ASSERT_EQ(stored.image.channels, c);
            for (std::size_t i = 0; i < image.pixels.size(); ++i) {
                ASSERT_EQ(std::lround(stored.image.pixels[i] * float(levels)),
                          std::lround(image.pixels[i] * float(levels)))
                    << c << " channels, sample " << i;
            }
        }
    }
}

TEST(ImageIo, ExrFloatsComeBackExactlyInCanonicalChannelOrder) {
    const test::ScratchDir dir("image_io_exr");
    Image image = levelsImage(6, 4, 3, 1000);
    image.pixels[5] = 1e-30f;
    image.pixels[7] = 3.0e38f;
    writeImageFile(dir / "rgb.exr", image, SampleType::Float);
    const StoredImage rgb = readImageFile(dir / "rgb.exr");
    // OpenEXR stores channels sorted by name (B, G, R): read back as R, G, B.
    EXPECT_EQ(rgb.channel_names, (std::vector<std::string>{"R", "G", "B"}));
    EXPECT_TRUE(rgb.is_float);
    EXPECT_EQ(rgb.bits, 32);
    EXPECT_EQ(rgb.image.pixels, image.pixels);

    const Image depth = levelsImage(3, 9, 1, 77);
    writeImageFile(dir / "depth.exr", depth, SampleType::Float);
    const StoredImage grey = readImageFile(dir / "depth.exr");
    EXPECT_EQ(grey.channel_names, (std::vector<std::string>{"Y"}));
    EXPECT_EQ(grey.image.pixels, depth.pixels);
}

TEST(ImageIo, ExrLayersAndHalvesReadAsOpenImageIoPresentsThem) {
    const test::ScratchDir dir("image_io_layers");
    // A renderer's multilayer file: half colour in one layer, float depth and positions in
    // others, and a data window that does not start at 0.
    const int w = 4, h = 3;
    const std::vector<std::string> names = {"View.Combined.A", "View.Combined.B", "View.Combined.G",
                                            "View.Combined.R", "View.Depth.Z",    "View.Position.X",
                                            "View.Position.Y", "View.Position.Z"};
    Imf::Header header(Imath::Box2i({0, 0}, {9, 9}), Imath::Box2i({2, 5}, {2 + w - 1, 5 + h - 1}));
    std::vector<std::vector<float>> planes(names.size(), std::vector<float>(w * h));
    std::vector<std::vector<half>> halves(4, std::vector<half>(w * h));
    Imf::FrameBuffer frame;
    for (std::size_t c = 0; c < names.size(); ++c) {
        for (int p = 0; p < w * h; ++p) planes[c][p] = float(c) + float(p) / 16.0f;
        const bool colour = c < 4;
        header.channels().insert(names[c], Imf::Channel(colour ? Imf::HALF : Imf::FLOAT));
        if (colour) {
            for (int p = 0; p < w * h; ++p) halves[c][p] = half(planes[c][p]);
            frame.insert(names[c], Imf::Slice(Imf::HALF,
                                              reinterpret_cast<char*>(halves[c].data() - 2 - 5 * w),
                                              sizeof(half), sizeof(half) * w));
        } else {
            frame.insert(names[c], Imf::Slice(Imf::FLOAT,
                                              reinterpret_cast<char*>(planes[c].data() - 2 - 5 * w),
                                              sizeof(float), sizeof(float) * w));
        }
    }
    {
        Imf::OutputFile out((dir / "layers.exr").c_str(), header);
        out.setFrameBuffer(frame);
        out.writePixels(h);
    }
    const StoredImage stored = readImageFile(dir / "layers.exr");
    const std::vector<std::string> expected = {
        "View.Combined.R", "View.Combined.G", "View.Combined.B", "View.Combined.A",
        "View.Depth.Z",    "View.Position.X", "View.Position.Y", "View.Position.Z"};
    ASSERT_EQ(stored.channel_names, expected);
    EXPECT_TRUE(stored.is_float);
    EXPECT_EQ(stored.bits, 32);  // half and float together
    ASSERT_EQ(stored.image.width, w);
    ASSERT_EQ(stored.image.height, h);
    for (std::size_t c = 0; c < expected.size(); ++c) {
        const std::size_t source =
            std::size_t(std::find(names.begin(), names.end(), expected[c]) - names.begin());
        for (int p = 0; p < w * h; ++p) {
            ASSERT_EQ(stored.image.pixels[std::size_t(p) * expected.size() + c], planes[source][p])
                << expected[c] << " pixel " << p;
        }
    }
    EXPECT_EQ(channelEndingWith(stored, "Depth.Z"), 4);
}

TEST(ImageIo, OtherFormatsGoThroughOpenImageIo) {
    const test::ScratchDir dir("image_io_tiff");
    const Image image = levelsImage(5, 6, 3, 65535);
    writeImageFile(dir / "image.tif", image, SampleType::Uint16);
    const StoredImage stored = readImageFile(dir / "image.tif");
    EXPECT_EQ(stored.bits, 16);
    EXPECT_EQ(stored.channel_names, (std::vector<std::string>{"R", "G", "B"}));
    ASSERT_EQ(stored.image.pixels.size(), image.pixels.size());
    for (std::size_t i = 0; i < image.pixels.size(); ++i) {
        ASSERT_NEAR(stored.image.pixels[i], image.pixels[i], 0.5 / 65535) << i;
    }
}

TEST(ImageIo, EightBitSamplesAreClampedAndRounded) {
    Image image(6, 1, 1);
    image.pixels = {-1.0f,         0.0f, 0.5f,
                    0.7f / 255.0f, 2.0f, std::numeric_limits<float>::quiet_NaN()};
    EXPECT_EQ(uint8Samples(image), (std::vector<std::uint8_t>{0, 0, 128, 1, 255, 0}));
}

}  // namespace
}  // namespace odibr
