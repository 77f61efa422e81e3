#pragma once
// Raw planar YUV video files as MPEG's immersive-video sequences ship them: one file per camera
// holding every frame back to back, each frame the full-resolution Y plane followed, in 4:2:0,
// by the U and V planes at half the width and height (rounded up). Samples are bytes at 8 bits
// and little-endian 16-bit words above. Colour converts with a BT.709 or BT.601 matrix in
// limited (studio) or full range; a depth file's Y plane is MPEG normalized inverse depth at its
// bit depth (depth_codec.h), its chroma planes, if any, are ignored and written at mid-grey.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "odibr/depth_codec.h"
#include "odibr/image.h"

namespace odibr {

enum class ChromaFormat { Yuv420, Yuv400 };
enum class YuvMatrix { Bt709, Bt601 };
enum class YuvRange { Limited, Full };

struct YuvFormat {
    int width = 0;
    int height = 0;
    int bits = 8;  // 1 to 16; above 8 each sample takes two bytes
    ChromaFormat chroma = ChromaFormat::Yuv420;

    [[nodiscard]] int chromaWidth() const { return (width + 1) / 2; }
    [[nodiscard]] int chromaHeight() const { return (height + 1) / 2; }
    [[nodiscard]] std::size_t bytesPerSample() const { return bits > 8 ? 2 : 1; }
    [[nodiscard]] std::size_t frameBytes() const;
};

// Whether a file is raw YUV video (by its extension, .yuv in any case).
[[nodiscard]] bool isYuvFile(const std::filesystem::path& file);

// MPEG's file name for such a file: <base>_<W>x<H>_yuv420p10le.yuv (yuv400, p without "le"
// at 8 bits).
[[nodiscard]] std::string yuvFileName(const std::string& base, const YuvFormat& format);

// One frame's planes as codes; u and v are empty in 4:0:0.
struct YuvFrame {
    YuvFormat format;
    std::vector<std::uint16_t> y, u, v;
};

// The number of frames in a file, which must hold a whole number of frames of the format (at
// least one); odibr::Error names the file, the size expected and the size found otherwise.
[[nodiscard]] std::size_t yuvFrameCount(const std::filesystem::path& file, const YuvFormat& format);
// Frame `index` (from 0), read at its offset without reading the others. Throws odibr::Error
// when the file is not a whole number of frames, the frame is past its end or a code exceeds
// the bit depth.
[[nodiscard]] YuvFrame readYuvFrame(const std::filesystem::path& file, const YuvFormat& format,
                                    std::size_t index);
// The frames, in order, as one file written atomically.
void writeYuvFile(const std::filesystem::path& file, const std::vector<YuvFrame>& frames);

// Frames appended one at a time to a temporary file that becomes `file` on commit() (and is
// removed if it never does), so that a long sequence need not be held in memory.
class YuvWriter {
  public:
    explicit YuvWriter(std::filesystem::path file);
    ~YuvWriter();
    YuvWriter(const YuvWriter&) = delete;
    YuvWriter& operator=(const YuvWriter&) = delete;
    void append(const YuvFrame& frame);
    void commit();

  private:
    std::filesystem::path m_file, m_temporary;
    std::ofstream m_out;
    bool m_committed = false;
};

struct YuvColour {
    YuvMatrix matrix = YuvMatrix::Bt709;
    YuvRange range = YuvRange::Limited;
};

// Gamma-encoded R'G'B' (3 channels, [0, 1] nominal, not clamped) of a 4:2:0 frame, each chroma
// sample applied to its 2 × 2 pixels.
[[nodiscard]] Image yuvToRgb(const YuvFrame& frame, const YuvColour& colour);
// The 4:2:0 frame of gamma-encoded R'G'B' values: Y per pixel, U and V from the mean of each
// 2 × 2 block, rounded to the nearest code and clamped to the code range. The inverse of
// yuvToRgb on its own output.
[[nodiscard]] YuvFrame rgbToYuv(const Image& rgb, int bits, const YuvColour& colour);

// Depth in metres (0 where the code is 0 and `zero_is_invalid`) from a frame's Y plane.
[[nodiscard]] Image depthFromYuv(const YuvFrame& frame, double near, double far,
                                 bool zero_is_invalid,
                                 DepthQuantization quantization = DepthQuantization::Inverse);
// The frame of a depth map (metres) in the given chroma format: invalid depth takes code 0,
// which valid depth then never takes when `zero_is_invalid` (depthCode).
[[nodiscard]] YuvFrame depthToYuv(const Image& depth, int bits, ChromaFormat chroma, double near,
                                  double far, bool zero_is_invalid,
                                  DepthQuantization quantization = DepthQuantization::Inverse);

}  // namespace odibr
