#pragma once
// The output folder of a render: each view's film, frame by frame, written as it comes (film
// files <Name>.png … or <Name>_f0000.png … for video, or appended to the view's raw YUV files),
// then cameras.json naming them. One writer for a render in one process and for the merge of
// a render done in parts, so that both write the same bytes.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "odibr/camera_json.h"
#include "odibr/film.h"
#include "odibr/render.h"
#include "odibr/yuv.h"

namespace odibr {

struct OutputLayout {
    std::size_t frames = 0;     // video frames per view; 0: a still render
    bool yuv = false;           // raw YUV files (4:2:0 colour and depth, frames appended)
    bool disk_pattern = false;  // also <Name>_disks.png (<Name>_f0000_disks.png …) per frame
    // The input whose YUV conventions (bit depths, colour conversion, depth range) the YUV
    // output takes.
    CameraEntry yuv_like;
    std::string content_name;  // of the rendered light field
};

// Every file the folder holds for each view (all frames), named; refused (naming both views and
// the file) when two views would write the same file.
void requireDistinctOutputFiles(const std::vector<CameraEntry>& views, const OutputLayout& layout);

class ViewOutput {
  public:
    // Refuses views whose files collide (requireDistinctOutputFiles) before anything is written.
    ViewOutput(std::filesystem::path out, std::vector<CameraEntry> views, OutputLayout layout);
    // The same with cameras.json given as its text (outputCameraList's, kept as written, since
    // camera parameters read back from text need not be the same to the last bit).
    ViewOutput(std::filesystem::path out, std::vector<CameraEntry> views, OutputLayout layout,
               std::string cameras_json);
    ~ViewOutput();
    ViewOutput(const ViewOutput&) = delete;
    ViewOutput& operator=(const ViewOutput&) = delete;

    // Frame `frame` (from 0) of view `index`, rendered through `view` (the view as moved for
    // that frame); a YUV view's frames must come in order.
    void write(std::size_t frame, std::size_t index, const Camera& view, const Film& film);
    // The disk pattern of a view's frame (layout.disk_pattern).
    void writeDiskPattern(std::size_t frame, const Camera& view, const Image& pattern);
    // Completes the YUV files and writes cameras.json.
    void commit();
    // Removes every file written so far (a render that failed part-way leaves none of them).
    void discard();

  private:
    std::filesystem::path m_out;
    std::vector<CameraEntry> m_views;
    OutputLayout m_layout;
    std::string m_cameras_json;
    std::vector<std::unique_ptr<YuvWriter>> m_colour, m_depth;
    std::vector<std::filesystem::path> m_written;
};

// The layout `odibr render` writes for a request: its frames and format, YUV like the first
// input.
[[nodiscard]] OutputLayout outputLayoutOf(const FolderRender& request,
                                          const LightField& light_field);

// The cameras.json of such a folder: the views with their output files and formats.
[[nodiscard]] CameraList outputCameraList(const std::vector<CameraEntry>& views,
                                          const OutputLayout& layout);

}  // namespace odibr
