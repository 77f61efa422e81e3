#pragma once
// Edge pre-processing of input colour (dissertation §4.4). Around depth edges an input pixel
// often carries the colour of one side and the depth of the other; once unprojected, such
// pixels paint the foreground's colour onto the background behind it (a halo around the
// disocclusion) or the background's onto the foreground's rim. For every pair of 4-neighbours
// across a depth edge, each pixel of the pair is compared with the next pixel on its own side
// and with the other side (the pixel beyond the one across the edge, where it lies on that
// surface): a pixel whose colour is closer to the other side's takes the background's colour
// (a foreground pixel the other side's, a background pixel its own side's), since a
// background-coloured error is the least visible one. Only colour changes; decisions read
// the original colours, so the result does not depend on order or threads.

#include <cstddef>

#include "odibr/blend.h"
#include "odibr/lightfield.h"

namespace odibr {

struct EdgeFixSettings {
    // Neighbours whose depths differ by more than this fraction lie on different surfaces
    // (the surfels' rule).
    float edge_threshold = kSameSurfaceThreshold;
};

struct EdgeFixStats {
    std::size_t edge_pixels = 0;  // pixels with a 4-neighbour across a depth edge
    std::size_t foreground_fixed = 0;
    std::size_t background_fixed = 0;

    [[nodiscard]] std::size_t fixed() const { return foreground_fixed + background_fixed; }
    EdgeFixStats& operator+=(const EdgeFixStats& other);
};

// Recolours the mis-coloured edge pixels of one view's linear colour image.
EdgeFixStats fixDepthEdges(View& view, const EdgeFixSettings& settings = {});
// ... of every view of a light field.
EdgeFixStats fixDepthEdges(LightField& light_field, const EdgeFixSettings& settings = {});

}  // namespace odibr
