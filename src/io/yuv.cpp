#include "odibr/yuv.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>

#include "odibr/atomic_file.h"
#include "odibr/error.h"

namespace odibr {

namespace fs = std::filesystem;

namespace {

std::string formatText(const YuvFormat& f) {
    return std::to_string(f.width) + "x" + std::to_string(f.height) + " " +
           (f.chroma == ChromaFormat::Yuv420 ? "4:2:0" : "4:0:0") + " at " +
           std::to_string(f.bits) + " bits";
}

std::size_t planeSamples(const YuvFormat& f) {
    return std::size_t(f.width) * f.height;
}
std::size_t chromaSamples(const YuvFormat& f) {
    return f.chroma == ChromaFormat::Yuv420 ? std::size_t(f.chromaWidth()) * f.chromaHeight() : 0;
}

// Luma weights of the matrix; chroma is (B' − Y') / (2 (1 − kb)) and (R' − Y') / (2 (1 − kr)).
struct Weights {
    double kr, kb;
};
Weights weightsOf(YuvMatrix matrix) {
    return matrix == YuvMatrix::Bt709 ? Weights{0.2126, 0.0722} : Weights{0.299, 0.114};
}

// Code = offset + scale · value, for luma (value in [0, 1]) and chroma ([−½, ½]).
struct Scaling {
    double luma_offset, luma_scale, chroma_offset, chroma_scale, max_code;
};
Scaling scalingOf(int bits, YuvRange range) {
    const double max_code = double((1u << bits) - 1);
    if (range == YuvRange::Full) return {0, max_code, double(1u << (bits - 1)), max_code, max_code};
    const double step = std::ldexp(1.0, bits - 8);  // the 8-bit levels at this depth
    return {16 * step, 219 * step, 128 * step, 224 * step, max_code};
}

std::uint16_t codeOf(double value, double max_code) {
    return std::uint16_t(std::lround(std::clamp(value, 0.0, max_code)));
}

}  // namespace

bool isYuvFile(const fs::path& file) {
    std::string extension = file.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return extension == ".yuv";
}

std::string yuvFileName(const std::string& base, const YuvFormat& f) {
    return base + "_" + std::to_string(f.width) + "x" + std::to_string(f.height) + "_yuv" +
           (f.chroma == ChromaFormat::Yuv420 ? "420" : "400") + "p" +
           (f.bits > 8 ? std::to_string(f.bits) + "le" : std::string()) + ".yuv";
}

std::size_t YuvFormat::frameBytes() const {
    return (planeSamples(*this) + 2 * chromaSamples(*this)) * bytesPerSample();
}

std::size_t yuvFrameCount(const fs::path& file, const YuvFormat& format) {
    std::error_code error;
    const std::uintmax_t size = fs::file_size(file, error);
    if (error) throw Error(file.string(), "", "", "cannot read file: " + error.message());
    const std::size_t frame = format.frameBytes();
    if (size == 0 || size % frame != 0) {
        throw Error(file.string(), "size", std::to_string(size) + " bytes",
                    "expected a whole number of frames of " + std::to_string(frame) +
                        " bytes each (" + formatText(format) + ")");
    }
    return std::size_t(size / frame);
}

YuvFrame readYuvFrame(const fs::path& file, const YuvFormat& format, std::size_t index) {
    const std::size_t frames = yuvFrameCount(file, format);
    if (index >= frames) {
        throw Error(file.string(), "frame", std::to_string(index),
                    "the file holds " + std::to_string(frames) + " frames");
    }
    std::ifstream in(file, std::ios::binary);
    const std::size_t bytes = format.frameBytes();
    std::vector<unsigned char> raw(bytes);
    in.seekg(std::streamoff(index * bytes));
    in.read(reinterpret_cast<char*>(raw.data()), std::streamsize(bytes));
    if (!in) throw Error(file.string(), "frame", std::to_string(index), "cannot read it");

    const std::size_t width = format.bytesPerSample();
    const unsigned max_code = (1u << format.bits) - 1;
    std::size_t at = 0;
    const auto plane = [&](std::size_t samples, const char* name) {
        std::vector<std::uint16_t> out(samples);
        for (std::size_t i = 0; i < samples; ++i, at += width) {
            const unsigned code =
                width == 1 ? raw[at] : unsigned(raw[at]) | unsigned(raw[at + 1]) << 8;
            if (code > max_code) {
                throw Error(file.string(),
                            std::string("frame ") + std::to_string(index) + " " + name +
                                " sample " + std::to_string(i),
                            std::to_string(code),
                            "exceeds the " + std::to_string(format.bits) + "-bit range");
            }
            out[i] = std::uint16_t(code);
        }
        return out;
    };
    YuvFrame frame{format, plane(planeSamples(format), "Y"), {}, {}};
    frame.u = plane(chromaSamples(format), "U");
    frame.v = plane(chromaSamples(format), "V");
    return frame;
}

namespace {

void writeFrame(std::ofstream& out, const YuvFrame& frame) {
    const std::size_t width = frame.format.bytesPerSample();
    std::vector<unsigned char> raw;
    raw.reserve(frame.format.frameBytes());
    for (const auto* plane : {&frame.y, &frame.u, &frame.v}) {
        for (const std::uint16_t code : *plane) {
            raw.push_back(static_cast<unsigned char>(code & 0xFF));
            if (width == 2) raw.push_back(static_cast<unsigned char>(code >> 8));
        }
    }
    out.write(reinterpret_cast<const char*>(raw.data()), std::streamsize(raw.size()));
}

}  // namespace

void writeYuvFile(const fs::path& file, const std::vector<YuvFrame>& frames) {
    YuvWriter writer(file);
    for (const YuvFrame& frame : frames) writer.append(frame);
    writer.commit();
}

YuvWriter::YuvWriter(fs::path file)
    : m_file(std::move(file)),
      m_temporary(temporaryFor(m_file)),
      m_out(m_temporary, std::ios::binary) {
    if (!m_out) throw Error(m_file.string(), "", "", "cannot write file");
}

YuvWriter::~YuvWriter() {
    if (m_committed) return;
    m_out.close();
    std::error_code ignored;
    fs::remove(m_temporary, ignored);
}

void YuvWriter::append(const YuvFrame& frame) {
    writeFrame(m_out, frame);
    if (!m_out) throw Error(m_file.string(), "", "", "cannot write file");
}

void YuvWriter::commit() {
    m_out.close();
    if (!m_out) throw Error(m_file.string(), "", "", "cannot write file");
    fs::rename(m_temporary, m_file);
    m_committed = true;
}

Image yuvToRgb(const YuvFrame& frame, const YuvColour& colour) {
    const YuvFormat& f = frame.format;
    const Weights w = weightsOf(colour.matrix);
    const Scaling s = scalingOf(f.bits, colour.range);
    const bool has_chroma = f.chroma == ChromaFormat::Yuv420;
    Image rgb(f.width, f.height, 3);
    for (int y = 0; y < f.height; ++y) {
        for (int x = 0; x < f.width; ++x) {
            const std::size_t p = std::size_t(y) * f.width + x;
            const std::size_t c = std::size_t(y / 2) * f.chromaWidth() + x / 2;
            const double luma = (frame.y[p] - s.luma_offset) / s.luma_scale;
            const double cb = has_chroma ? (frame.u[c] - s.chroma_offset) / s.chroma_scale : 0.0;
            const double cr = has_chroma ? (frame.v[c] - s.chroma_offset) / s.chroma_scale : 0.0;
            const double r = luma + 2 * (1 - w.kr) * cr;
            const double b = luma + 2 * (1 - w.kb) * cb;
            const double g = (luma - w.kr * r - w.kb * b) / (1 - w.kr - w.kb);
            rgb.at(x, y, 0) = float(r), rgb.at(x, y, 1) = float(g), rgb.at(x, y, 2) = float(b);
        }
    }
    return rgb;
}

YuvFrame rgbToYuv(const Image& rgb, int bits, const YuvColour& colour) {
    YuvFormat f{rgb.width, rgb.height, bits, ChromaFormat::Yuv420};
    const Weights w = weightsOf(colour.matrix);
    const Scaling s = scalingOf(bits, colour.range);
    YuvFrame frame{f, std::vector<std::uint16_t>(planeSamples(f)),
                   std::vector<std::uint16_t>(chromaSamples(f)),
                   std::vector<std::uint16_t>(chromaSamples(f))};
    std::vector<double> cb_sum(chromaSamples(f), 0.0), cr_sum(chromaSamples(f), 0.0);
    std::vector<int> count(chromaSamples(f), 0);
    for (int y = 0; y < f.height; ++y) {
        for (int x = 0; x < f.width; ++x) {
            const double r = rgb.at(x, y, 0), g = rgb.at(x, y, 1), b = rgb.at(x, y, 2);
            const double luma = w.kr * r + (1 - w.kr - w.kb) * g + w.kb * b;
            frame.y[std::size_t(y) * f.width + x] =
                codeOf(s.luma_offset + s.luma_scale * luma, s.max_code);
            const std::size_t c = std::size_t(y / 2) * f.chromaWidth() + x / 2;
            cb_sum[c] += (b - luma) / (2 * (1 - w.kb));
            cr_sum[c] += (r - luma) / (2 * (1 - w.kr));
            ++count[c];
        }
    }
    for (std::size_t c = 0; c < count.size(); ++c) {
        frame.u[c] = codeOf(s.chroma_offset + s.chroma_scale * cb_sum[c] / count[c], s.max_code);
        frame.v[c] = codeOf(s.chroma_offset + s.chroma_scale * cr_sum[c] / count[c], s.max_code);
    }
    return frame;
}

Image depthFromYuv(const YuvFrame& frame, double near, double far, bool zero_is_invalid,
                   DepthQuantization quantization) {
    const YuvFormat& f = frame.format;
    Image depth(f.width, f.height, 1);
    for (std::size_t p = 0; p < frame.y.size(); ++p) {
        const std::uint16_t code = frame.y[p];
        depth.pixels[p] = zero_is_invalid && code == 0
                              ? 0.0f
                              : float(dequantizeDepth(code, f.bits, near, far, quantization));
    }
    return depth;
}

YuvFrame depthToYuv(const Image& depth, int bits, ChromaFormat chroma, double near, double far,
                    bool zero_is_invalid, DepthQuantization quantization) {
    const YuvFormat f{depth.width, depth.height, bits, chroma};
    YuvFrame frame{f, std::vector<std::uint16_t>(planeSamples(f)),
                   std::vector<std::uint16_t>(chromaSamples(f), std::uint16_t(1u << (bits - 1))),
                   std::vector<std::uint16_t>(chromaSamples(f), std::uint16_t(1u << (bits - 1)))};
    for (std::size_t p = 0; p < frame.y.size(); ++p) {
        frame.y[p] = std::uint16_t(
            depthCode(depth.pixels[p], bits, near, far, quantization, zero_is_invalid));
    }
    return frame;
}

}  // namespace odibr
