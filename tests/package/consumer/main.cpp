// Renders the first ground-truth view of a light field through the installed library and
// checks the film against the ground truth: exits 0 when holes < 1 % and PSNR > 30 dB, and
// when the library finds Blender's side of `odibr blender` installed beside it in PREFIX.
//   consumer LIGHT_FIELD_DIR PREFIX   (the ground truth in LIGHT_FIELD_DIR/gt)
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>

#include "odibr/blender_capture.h"
#include "odibr/camera_json.h"
#include "odibr/image_io.h"
#include "odibr/lightfield.h"
#include "odibr/metrics.h"
#include "odibr/render.h"

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: %s LIGHT_FIELD_DIR PREFIX\n", argv[0]);
        return 2;
    }
    try {
        const std::filesystem::path dir = argv[1];
        const std::filesystem::path gt = dir / "gt";
        const auto light_field =
            std::make_shared<const odibr::LightField>(odibr::loadLightField(dir));
        const odibr::CameraEntry view = odibr::readCameraList(gt / "cameras.json").cameras.at(0);

        const auto renderer =
            odibr::makeRenderer(light_field, odibr::RenderOptions{}, {view.camera});
        const odibr::Film film = renderer->render(view.camera);

        // As `odibr eval` compares them: 8-bit sRGB codes.
        const odibr::Image reference =
            odibr::srgbEncoded(odibr::loadColor(odibr::colorFileOf(gt, view), view));
        const double psnr = odibr::psnr8(odibr::srgbEncoded(film.rgb), reference);
        const double holes = film.holeFraction();
        std::printf("%s: %dx%d, %zu inputs, holes %.3f %%, PSNR %.2f dB\n",
                    view.camera.name.c_str(), film.width(), film.height(),
                    light_field->views.size(), 100 * holes, psnr);
        const std::filesystem::path script = odibr::installedBlenderScript();
        const std::filesystem::path prefix = std::filesystem::canonical(argv[2]);
        const bool installed =
            std::filesystem::exists(script) &&
            std::filesystem::canonical(script).string().rfind(prefix.string() + "/", 0) == 0;
        std::printf("Blender's side: %s\n", script.c_str());
        return holes < 0.01 && psnr > 30 && installed ? 0 : 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "consumer: %s\n", e.what());
        return 1;
    }
}
