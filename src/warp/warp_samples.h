#pragma once
// The forward warper's samples: where the pixels of one input camera land in a view, at what
// depth and with what blending weight (blend.h: disk window × detail; a splatted pixel is its
// own colour sample, so its edge confidence is 1). Pinhole inputs and views without lens
// distortion, the common case, take a float path with what does not depend on the pixel
// evaluated once; other cameras go through Camera's general (double) projections.

#include <cstdint>
#include <vector>

#include "odibr/disk_window.h"
#include "odibr/lightfield.h"

namespace odibr {

struct WarpSample {
    // Left uninitialised by default: the warper's sample buffers are sized before they are
    // filled.
    WarpSample() {}  // not = default, which would zero them on resize
    WarpSample(float x_, float y_, float depth_, float weight_, std::uint32_t pixel_)
        : x(x_), y(y_), depth(depth_), weight(weight_), pixel(pixel_) {}

    float x, y;           // continuous pixel position in the view
    float depth;          // the view's depth-map value of the point
    float weight;         // window × detail
    std::uint32_t pixel;  // the input pixel (row-major index)
};

class SourceWarp {
  public:
    SourceWarp(const View& input, const Camera& view, const DiskWindow& window);

    // Appends the samples of input row y that carry weight and land within the view's image
    // and its one-pixel rim (points just in front of the view's image plane project arbitrarily
    // far, beyond any int).
    void appendRow(int y, std::vector<WarpSample>& out) const;

    [[nodiscard]] const View& input() const { return m_input; }

  private:
    void appendRowPinhole(int y, std::vector<WarpSample>& out) const;
    void appendRowGeneral(int y, std::vector<WarpSample>& out) const;
    // The disk window's weight at ρ² (DiskWindow::weightOfSquared; the Gaussian without a
    // square root).
    [[nodiscard]] float windowWeight(float rho2) const;
    template <typename Scalar>
    [[nodiscard]] bool inViewRim(Scalar x, Scalar y) const {
        return x > -1 && y > -1 && x < m_view.width + 1 && y < m_view.height + 1;
    }

    const View& m_input;
    const Camera& m_view;
    DiskWindow m_window;
    bool m_pinhole;  // both cameras perspective without distortion: the float path

    // Double, for the general path.
    Eigen::Matrix3d m_view_from_input;  // rotation input camera frame → view frame
    Vec3d m_input_in_view;              // input centre in the view frame
    Vec3d m_view_in_input;              // view centre in the input frame
    Vec3d m_disk_axis;                  // the input's window axis in its own frame

    // Float, for the pinhole path.
    Eigen::Matrix3f m_rotation;
    Vec3f m_translation, m_view_centre, m_axis;
    float m_axis_offset;            // dot(view centre, axis), in the input frame
    std::vector<float> m_column_x;  // normalised x of each input column's centre
    float m_focal_ratio;            // (fx fy) of the input over the view's
    float m_radius_squared, m_gaussian_exponent;
};

}  // namespace odibr
