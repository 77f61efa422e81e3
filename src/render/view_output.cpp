#include "view_output.h"

#include <map>

#include "odibr/atomic_file.h"
#include "odibr/error.h"
#include "odibr/image_io.h"
#include "odibr/lightfield.h"

namespace odibr {

namespace fs = std::filesystem;

namespace {

// The name of a view's YUV colour (or depth) file, in MPEG's convention.
std::string yuvOutputName(const Camera& view, const CameraEntry& like, bool colour) {
    return yuvFileName(
        view.name + (colour ? "_texture" : "_depth"),
        {view.width, view.height, colour ? like.bit_depth_color : like.bit_depth_depth,
         ChromaFormat::Yuv420});
}

// The name of a view's frame without extension: <Name>, or <Name>_f0000 … for video.
std::string frameName(const OutputLayout& layout, std::size_t frame, const std::string& view) {
    return layout.frames > 0 ? view + frameFileName(kFilmFramePattern, frame) : view;
}

std::string diskPatternFile(const OutputLayout& layout, std::size_t frame,
                            const std::string& view) {
    return frameName(layout, frame, view) + "_disks.png";
}

// The files of one view, over all its frames.
std::vector<std::string> filesOfView(const Camera& view, const OutputLayout& layout) {
    std::vector<std::string> files;
    const CameraEntry& like = layout.yuv_like;
    if (layout.yuv) {
        files = {yuvOutputName(view, like, true), yuvOutputName(view, like, false)};
    }
    const std::size_t frames = std::max<std::size_t>(layout.frames, 1);
    for (std::size_t k = 0; k < frames; ++k) {
        if (!layout.yuv) {
            const FilmFiles film = filmFilesOf(frameName(layout, k, view.name));
            files.insert(files.end(), {film.color, film.depth, film.holes});
        }
        if (layout.disk_pattern) files.push_back(diskPatternFile(layout, k, view.name));
    }
    return files;
}

}  // namespace

void requireDistinctOutputFiles(const std::vector<CameraEntry>& views, const OutputLayout& layout) {
    std::map<std::string, const std::string*> owner;
    for (const CameraEntry& entry : views) {
        for (const std::string& file : filesOfView(entry.camera, layout)) {
            const auto [at, inserted] = owner.emplace(file, &entry.camera.name);
            if (inserted) continue;
            throw Error("", "views", "'" + *at->second + "' and '" + entry.camera.name + "'",
                        "both views would write " + file + "; rename one");
        }
    }
}

CameraList outputCameraList(const std::vector<CameraEntry>& views, const OutputLayout& layout) {
    CameraList list;
    list.content_name = "odibr render of " + layout.content_name;
    list.frames = int(layout.frames > 0 ? layout.frames : 1);
    const CameraEntry& like = layout.yuv_like;
    for (CameraEntry entry : views) {
        if (layout.yuv) {
            entry.color_file = yuvOutputName(entry.camera, like, true);
            entry.depth_file = yuvOutputName(entry.camera, like, false);
            entry.bit_depth_color = like.bit_depth_color;
            entry.bit_depth_depth = like.bit_depth_depth;
            entry.depth_chroma = ChromaFormat::Yuv420;
            entry.yuv = like.yuv;
            entry.has_invalid_depth = true;
        } else {
            const FilmFiles files =
                filmFilesOf(entry.camera.name + (layout.frames > 0 ? kFilmFramePattern : ""));
            entry.color_file = files.color;
            entry.depth_file = files.depth;
            entry.bit_depth_color = 8;
        }
        list.cameras.push_back(entry);
    }
    return list;
}

OutputLayout outputLayoutOf(const FolderRender& request, const LightField& light_field) {
    OutputLayout layout;
    layout.frames = request.frames.count;
    layout.yuv = request.yuv_output;
    layout.disk_pattern = request.disk_pattern;
    if (!light_field.views.empty()) layout.yuv_like = light_field.views.front().entry;
    layout.content_name = light_field.content_name;
    return layout;
}

ViewOutput::ViewOutput(fs::path out, std::vector<CameraEntry> views, OutputLayout layout)
    : ViewOutput(out, views, layout, cameraListText(outputCameraList(views, layout))) {}

ViewOutput::ViewOutput(fs::path out, std::vector<CameraEntry> views, OutputLayout layout,
                       std::string cameras_json)
    : m_out(std::move(out)),
      m_views(std::move(views)),
      m_layout(std::move(layout)),
      m_cameras_json(std::move(cameras_json)),
      m_colour(m_views.size()),
      m_depth(m_views.size()) {
    requireDistinctOutputFiles(m_views, m_layout);
}

ViewOutput::~ViewOutput() = default;

void ViewOutput::write(std::size_t frame, std::size_t index, const Camera& view, const Film& film) {
    if (!m_layout.yuv) {
        const std::string name = frameName(m_layout, frame, view.name);
        const FilmFiles files = filmFilesOf(name);
        for (const std::string& file : {files.color, files.depth, files.holes}) {
            m_written.push_back(m_out / file);
        }
        writeFilm(m_out, name, film);
        return;
    }
    const CameraEntry& like = m_layout.yuv_like;
    if (!m_colour[index]) {
        m_colour[index] = std::make_unique<YuvWriter>(m_out / yuvOutputName(view, like, true));
        m_depth[index] = std::make_unique<YuvWriter>(m_out / yuvOutputName(view, like, false));
    }
    Image encoded = film.rgb;
    for (float& v : encoded.pixels) v = linearToSrgb(v);
    m_colour[index]->append(rgbToYuv(encoded, like.bit_depth_color, like.yuv));
    // Inverse depth over the view's Depth_range, else the inputs'.
    const bool declared = view.depth_near > 0 && view.depth_far > view.depth_near;
    const Camera& range = declared ? view : like.camera;
    m_depth[index]->append(depthToYuv(film.depth, like.bit_depth_depth, ChromaFormat::Yuv420,
                                      range.depth_near, range.depth_far, true));
}

void ViewOutput::writeDiskPattern(std::size_t frame, const Camera& view, const Image& pattern) {
    const fs::path file = m_out / diskPatternFile(m_layout, frame, view.name);
    m_written.push_back(file);
    writeImageFile(file, pattern, SampleType::Uint8);
}

void ViewOutput::discard() {
    std::error_code ignored;
    for (const fs::path& file : m_written) fs::remove(file, ignored);
    m_written.clear();
    // Uncommitted YUV files are temporaries, removed with their writers.
    for (auto* files : {&m_colour, &m_depth}) {
        for (auto& file : *files) file.reset();
    }
}

void ViewOutput::commit() {
    for (auto* files : {&m_colour, &m_depth}) {
        for (auto& file : *files) {
            if (file) file->commit();
        }
    }
    writeTextAtomically(m_out / "cameras.json", m_cameras_json);
}

}  // namespace odibr
