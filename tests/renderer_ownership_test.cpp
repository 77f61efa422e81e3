// A renderer shares ownership of its light field: one made from a temporary light field, whose
// only owner is handed over, renders exactly what a renderer of a light field kept alive
// renders.

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <memory>
#include <vector>

#include "odibr/camera_json.h"
#include "odibr/lightfield.h"
#include "odibr/render.h"

namespace odibr {
namespace {

const std::filesystem::path kSample =
    std::filesystem::path(ODIBR_SOURCE_DIR) / "data" / "classroom_front";

template <typename T>
bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

class RendererOwnership : public ::testing::TestWithParam<Method> {};

TEST_P(RendererOwnership, ATemporaryLightFieldLivesAsLongAsItsRenderer) {
    const Camera view = readCameraList(kSample / "gt" / "cameras.json").cameras.front().camera;
    RenderOptions options;
    options.method = GetParam();

    const auto kept = std::make_shared<const LightField>(loadLightField(kSample));
    const std::unique_ptr<Renderer> reference = makeRenderer(kept, options, {view});
    const std::unique_ptr<Renderer> owner =
        makeRenderer(std::make_shared<const LightField>(loadLightField(kSample)), options, {view});
    // Memory a dangling renderer would read is handed out again and overwritten.
    for (int i = 0; i < 2; ++i) {
        const LightField scratch = loadLightField(kSample);
        ASSERT_EQ(scratch.views.size(), kept->views.size());
    }

    const Film expected = reference->render(view);
    const Film film = owner->render(view);
    ASSERT_EQ(film.width(), view.width);
    EXPECT_LT(film.holeFraction(), 1.0);
    EXPECT_TRUE(sameBytes(film.rgb.pixels, expected.rgb.pixels));
    EXPECT_TRUE(sameBytes(film.depth.pixels, expected.depth.pixels));
    EXPECT_TRUE(sameBytes(film.weight.pixels, expected.weight.pixels));
    EXPECT_TRUE(sameBytes(film.holes, expected.holes));
}

INSTANTIATE_TEST_SUITE_P(BothMethods, RendererOwnership,
                         ::testing::Values(Method::Ray, Method::Warp),
                         [](const ::testing::TestParamInfo<Method>& info) {
                             return info.param == Method::Ray ? "Ray" : "Warp";
                         });

}  // namespace
}  // namespace odibr
