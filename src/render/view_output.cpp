#include "view_output.h"

#include "odibr/atomic_file.h"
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

}  // namespace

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
      m_depth(m_views.size()) {}

ViewOutput::~ViewOutput() = default;

std::string ViewOutput::filmName(std::size_t frame, const std::string& view) const {
    if (m_layout.yuv) return "";
    return m_layout.frames > 0 ? view + frameFileName(kFilmFramePattern, frame) : view;
}

void ViewOutput::write(std::size_t frame, std::size_t index, const Camera& view, const Film& film) {
    if (!m_layout.yuv) {
        writeFilm(m_out, filmName(frame, view.name), film);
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
                                      range.depth_near, range.depth_far));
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
