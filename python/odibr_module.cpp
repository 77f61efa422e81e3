// The odibr Python module: light fields, cameras, rendering and metrics of the library, with
// images as numpy arrays.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include <tbb/global_control.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "odibr/camera_convert.h"
#include "odibr/camera_json.h"
#include "odibr/depth_codec.h"
#include "odibr/error.h"
#include "odibr/film.h"
#include "odibr/image.h"
#include "odibr/image_io.h"
#include "odibr/inpaint.h"
#include "odibr/lightfield.h"
#include "odibr/metrics.h"
#include "odibr/preprocess.h"
#include "odibr/render.h"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace odibr {
namespace {

// ---- numpy arrays ----------------------------------------------------------------------------

// An array that takes over the buffer of `values`: the capsule frees it with the array.
template <typename T>
py::array ownedArray(std::vector<T>&& values, std::vector<py::ssize_t> shape,
                     const py::dtype& dtype) {
    auto owned = std::make_unique<std::vector<T>>(std::move(values));
    const void* data = owned->data();
    py::capsule owner(owned.get(), [](void* p) { delete static_cast<std::vector<T>*>(p); });
    owned.release();
    return py::array(dtype, std::move(shape), data, owner);
}

std::vector<py::ssize_t> imageShape(const Image& image) {
    if (image.channels == 1) return {image.height, image.width};
    return {image.height, image.width, image.channels};
}

py::array floatArray(Image&& image) {
    const auto shape = imageShape(image);
    return ownedArray(std::move(image.pixels), shape, py::dtype::of<float>());
}

// A read-only view of an image that `owner` keeps alive.
py::array imageView(const Image& image, py::handle owner) {
    py::array view(py::dtype::of<float>(), imageShape(image), image.pixels.data(), owner);
    py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
    return view;
}

// An H×W×channels (H×W for one channel) array as an image: uint8 codes through `decode` when
// given, any other dtype as float values.
Image imageOf(const py::array& array, int channels, const std::string& field,
              float (*decode)(std::uint8_t) = nullptr) {
    const bool grey = channels == 1;
    const bool shaped = array.ndim() == (grey ? 2 : 3) && (grey || array.shape(2) == channels);
    if (!shaped) {
        throw Error("", field, "ndim " + std::to_string(array.ndim()),
                    grey ? "expected an H×W array"
                         : "expected an H×W×" + std::to_string(channels) + " array");
    }
    Image image(int(array.shape(1)), int(array.shape(0)), channels);
    if (decode && py::isinstance<py::array_t<std::uint8_t>>(array)) {
        const auto codes = py::array_t<std::uint8_t, py::array::c_style>::ensure(array);
        const std::uint8_t* data = codes.data();
        for (std::size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = decode(data[i]);
    } else {
        const auto values = py::array_t<float, py::array::c_style | py::array::forcecast>(array);
        std::copy(values.data(), values.data() + image.pixels.size(), image.pixels.begin());
    }
    return image;
}

float unitCode(std::uint8_t code) {
    return float(code) * (1.0f / 255.0f);
}

// Decoded as loadColor decodes an 8-bit file.
float linearOfCode(std::uint8_t code) {
    return srgbToLinear(unitCode(code));
}

std::vector<std::uint8_t> maskOf(const py::array& array, int width, int height,
                                 const std::string& field) {
    if (array.ndim() != 2 || array.shape(0) != height || array.shape(1) != width) {
        throw Error("", field, "", "expected an H×W mask of the image's size");
    }
    const auto mask = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>(array);
    return {mask.data(), mask.data() + mask.size()};
}

// ---- cameras ---------------------------------------------------------------------------------

bool sameEntry(const CameraEntry& a, const CameraEntry& b) {
    const Camera &p = a.camera, &q = b.camera;
    const Distortion &d = p.distortion, &e = q.distortion;
    return p.name == q.name && p.projection == q.projection && p.width == q.width &&
           p.height == q.height && p.fx == q.fx && p.fy == q.fy && p.cx == q.cx && p.cy == q.cy &&
           d.k1 == e.k1 && d.k2 == e.k2 && d.p1 == e.p1 && d.p2 == e.p2 && d.k3 == e.k3 &&
           p.hor_min_deg == q.hor_min_deg && p.hor_max_deg == q.hor_max_deg &&
           p.ver_min_deg == q.ver_min_deg && p.ver_max_deg == q.ver_max_deg && p.R_wc == q.R_wc &&
           p.C == q.C && p.depth_near == q.depth_near && p.depth_far == q.depth_far &&
           a.color_file == b.color_file && a.depth_file == b.depth_file &&
           a.bit_depth_color == b.bit_depth_color && a.bit_depth_depth == b.bit_depth_depth &&
           a.has_invalid_depth == b.has_invalid_depth &&
           a.depth_quantization == b.depth_quantization &&
           a.depth_is_distance == b.depth_is_distance;
}

void bindCamera(py::module_& m) {
    using Pair = std::pair<double, double>;
    py::class_<CameraEntry>(m, "Camera",
                            "A camera of an MPEG cameras.json: intrinsics, pose (OpenCV axes: x "
                            "right, y down, z forward) and the entry's file settings.")
        .def(py::init<>())
        .def_property(
            "name", [](const CameraEntry& e) { return e.camera.name; },
            [](CameraEntry& e, const std::string& v) { e.camera.name = v; })
        .def_property(
            "projection",
            [](const CameraEntry& e) {
                return e.camera.projection == Projection::Perspective ? "perspective"
                                                                      : "equirectangular";
            },
            [](CameraEntry& e, const std::string& v) {
                if (v != "perspective" && v != "equirectangular")
                    throw Error("", "projection", v, "expected perspective or equirectangular");
                e.camera.projection =
                    v == "perspective" ? Projection::Perspective : Projection::Equirectangular;
            })
        .def_property(
            "width", [](const CameraEntry& e) { return e.camera.width; },
            [](CameraEntry& e, int v) { e.camera.width = v; })
        .def_property(
            "height", [](const CameraEntry& e) { return e.camera.height; },
            [](CameraEntry& e, int v) { e.camera.height = v; })
        .def_property(
            "fx", [](const CameraEntry& e) { return e.camera.fx; },
            [](CameraEntry& e, double v) { e.camera.fx = v; })
        .def_property(
            "fy", [](const CameraEntry& e) { return e.camera.fy; },
            [](CameraEntry& e, double v) { e.camera.fy = v; })
        .def_property(
            "cx", [](const CameraEntry& e) { return e.camera.cx; },
            [](CameraEntry& e, double v) { e.camera.cx = v; }, "principal point, pixels")
        .def_property(
            "cy", [](const CameraEntry& e) { return e.camera.cy; },
            [](CameraEntry& e, double v) { e.camera.cy = v; })
        .def_property(
            "distortion",
            [](const CameraEntry& e) {
                const Distortion& d = e.camera.distortion;
                return std::vector<double>{d.k1, d.k2, d.p1, d.p2, d.k3};
            },
            [](CameraEntry& e, const std::array<double, 5>& d) {
                e.camera.distortion = {d[0], d[1], d[2], d[3], d[4]};
            },
            "[k1, k2, p1, p2, k3]")
        .def_property(
            "hor_range",
            [](const CameraEntry& e) { return Pair(e.camera.hor_min_deg, e.camera.hor_max_deg); },
            [](CameraEntry& e, const Pair& v) {
                e.camera.hor_min_deg = v.first;
                e.camera.hor_max_deg = v.second;
            },
            "equirectangular longitude range, degrees")
        .def_property(
            "ver_range",
            [](const CameraEntry& e) { return Pair(e.camera.ver_min_deg, e.camera.ver_max_deg); },
            [](CameraEntry& e, const Pair& v) {
                e.camera.ver_min_deg = v.first;
                e.camera.ver_max_deg = v.second;
            })
        .def_property(
            "position", [](const CameraEntry& e) { return e.camera.C; },
            [](CameraEntry& e, const Vec3d& v) { e.camera.C = v; }, "camera centre, metres")
        .def_property(
            "rotation", [](const CameraEntry& e) { return e.camera.R_wc; },
            [](CameraEntry& e, const Mat3d& v) { e.camera.R_wc = v; },
            "world-from-camera rotation (columns: the camera's x, y, z axes in world)")
        .def_property(
            "ypr",
            [](const CameraEntry& e) {
                const YawPitchRoll a = mpegAnglesOf(e.camera.R_wc);
                return std::vector<double>{a.yaw_deg, a.pitch_deg, a.roll_deg};
            },
            [](CameraEntry& e, const std::array<double, 3>& a) {
                e.camera.R_wc = worldFromCameraFromMpeg({a[0], a[1], a[2]});
            },
            "MPEG Rotation [yaw, pitch, roll], degrees")
        .def_property(
            "depth_range",
            [](const CameraEntry& e) { return Pair(e.camera.depth_near, e.camera.depth_far); },
            [](CameraEntry& e, const Pair& v) {
                e.camera.depth_near = v.first;
                e.camera.depth_far = v.second;
            })
        .def_readwrite("color_file", &CameraEntry::color_file)
        .def_readwrite("depth_file", &CameraEntry::depth_file)
        .def_readwrite("bit_depth_color", &CameraEntry::bit_depth_color)
        .def_readwrite("bit_depth_depth", &CameraEntry::bit_depth_depth)
        .def_readwrite("has_invalid_depth", &CameraEntry::has_invalid_depth)
        .def_property(
            "depth_quantization",
            [](const CameraEntry& e) {
                return e.depth_quantization == DepthQuantization::Linear ? "linear" : "inverse";
            },
            [](CameraEntry& e, const std::string& v) {
                if (v != "inverse" && v != "linear")
                    throw Error("", "depth_quantization", v, "expected inverse or linear");
                e.depth_quantization =
                    v == "linear" ? DepthQuantization::Linear : DepthQuantization::Inverse;
            })
        .def_readwrite("depth_is_distance", &CameraEntry::depth_is_distance)
        .def_static(
            "perspective",
            [](const std::string& name, int width, int height, const Eigen::Matrix3d& K,
               const Eigen::Matrix4d& world_from_camera) {
                CameraEntry e;
                Camera& c = e.camera;
                c.name = name;
                c.width = width, c.height = height;
                c.fx = K(0, 0), c.fy = K(1, 1), c.cx = K(0, 2), c.cy = K(1, 2);
                c.R_wc = world_from_camera.topLeftCorner<3, 3>();
                c.C = world_from_camera.topRightCorner<3, 1>();
                return e;
            },
            py::arg("name"), py::arg("width"), py::arg("height"), py::arg("K"),
            py::arg("world_from_camera"),
            "A perspective camera in OpenCV's conventions: K the 3×3 intrinsics (pixels, the "
            "principal point in continuous pixel coordinates from the top-left corner), "
            "world_from_camera the 4×4 pose (camera axes x right, y down, z forward).")
        .def_static(
            "perspective_mpeg",
            [](const std::string& name, int width, int height, const Pair& focal,
               const Pair& principal_point, const Vec3d& position,
               const std::array<double, 3>& rotation) {
                CameraEntry e;
                Camera& c = e.camera;
                c.name = name;
                c.width = width, c.height = height;
                c.fx = focal.first, c.fy = focal.second;
                c.cx = principal_point.first, c.cy = principal_point.second;
                c.R_wc = worldFromCameraFromMpeg({rotation[0], rotation[1], rotation[2]});
                c.C = position;
                return e;
            },
            py::arg("name"), py::arg("width"), py::arg("height"), py::arg("focal"),
            py::arg("principal_point"), py::arg("position"), py::arg("rotation"),
            "A perspective camera as an MPEG cameras.json gives it: Focal, Principle_point, "
            "Position (X forward, Y left, Z up) and Rotation [yaw, pitch, roll] in degrees.")
        .def("__eq__", &sameEntry)
        .def("__copy__", [](const CameraEntry& e) { return e; })
        .def("__deepcopy__", [](const CameraEntry& e, const py::dict&) { return e; })
        .def("__repr__", [](const CameraEntry& e) {
            const Camera& c = e.camera;
            return "<odibr.Camera '" + c.name + "' " +
                   (c.projection == Projection::Perspective ? "perspective " : "equirectangular ") +
                   std::to_string(c.width) + "x" + std::to_string(c.height) + ">";
        });
}

// ---- light fields ----------------------------------------------------------------------------

// Python's light field: immutable, shared with the renderers made from it.
struct LightFieldHandle {
    std::shared_ptr<const LightField> light_field;
};

// One input view, its images read-only views of the light field's own.
struct ViewHandle {
    std::shared_ptr<const LightField> light_field;
    std::size_t index;

    [[nodiscard]] const View& view() const { return light_field->views[index]; }
};

// Keeps the light field alive for as long as an array views its images.
py::capsule ownerOf(const std::shared_ptr<const LightField>& light_field) {
    auto owned = std::make_unique<std::shared_ptr<const LightField>>(light_field);
    py::capsule owner(owned.get(),
                      [](void* p) { delete static_cast<std::shared_ptr<const LightField>*>(p); });
    owned.release();
    return owner;
}

LightFieldHandle fromArrays(const std::vector<py::tuple>& views, const std::string& content_name) {
    auto light_field = std::make_shared<LightField>();
    light_field->content_name = content_name;
    for (std::size_t i = 0; i < views.size(); ++i) {
        const std::string field = "views[" + std::to_string(i) + "]";
        if (views[i].size() != 3) throw Error("", field, "", "expected (camera, rgb, depth)");
        View view;
        view.entry = views[i][0].cast<CameraEntry>();
        const Camera& camera = view.camera();
        view.color = imageOf(views[i][1].cast<py::array>(), 3, field + " rgb", linearOfCode);
        view.depth = imageOf(views[i][2].cast<py::array>(), 1, field + " depth");
        for (const Image* image : {&view.color, &view.depth}) {
            if (image->width != camera.width || image->height != camera.height) {
                throw Error(
                    "", field, std::to_string(image->width) + "x" + std::to_string(image->height),
                    "image size differs from camera '" + camera.name + "' (" +
                        std::to_string(camera.width) + "x" + std::to_string(camera.height) + ")");
            }
        }
        // As loadDepth does: an untrusted depth produces no sample.
        for (float& z : view.depth.pixels) {
            if (!isValidDepth(z)) {
                z = 0;
                ++view.invalid_depth;
            }
        }
        light_field->views.push_back(std::move(view));
    }
    return {std::move(light_field)};
}

void bindLightField(py::module_& m) {
    py::class_<ViewHandle>(m, "View", "An input view of a light field.")
        .def_property_readonly("camera", [](const ViewHandle& v) { return v.view().entry; })
        .def_property_readonly(
            "color",
            [](const ViewHandle& v) { return imageView(v.view().color, ownerOf(v.light_field)); },
            "linear RGB, H×W×3 float32 (read-only)")
        .def_property_readonly(
            "depth",
            [](const ViewHandle& v) { return imageView(v.view().depth, ownerOf(v.light_field)); },
            "metres, H×W float32, 0 where invalid (read-only)")
        .def_property_readonly("invalid_depth",
                               [](const ViewHandle& v) { return v.view().invalid_depth; });

    py::class_<LightFieldHandle>(m, "LightField", "Input cameras with their colour and depth.")
        .def_static("from_arrays", &fromArrays, py::arg("views"), py::arg("content_name") = "",
                    "A light field from (camera, rgb, depth) tuples: rgb H×W×3, uint8 sRGB codes "
                    "(decoded as an 8-bit file is) or float linear RGB; depth H×W metres, "
                    "0 where invalid.")
        .def_property_readonly(
            "content_name", [](const LightFieldHandle& h) { return h.light_field->content_name; })
        .def_property_readonly("cameras",
                               [](const LightFieldHandle& h) {
                                   std::vector<CameraEntry> entries;
                                   for (const View& v : h.light_field->views)
                                       entries.push_back(v.entry);
                                   return entries;
                               })
        .def_property_readonly("views",
                               [](const LightFieldHandle& h) {
                                   std::vector<ViewHandle> views;
                                   for (std::size_t i = 0; i < h.light_field->views.size(); ++i)
                                       views.push_back({h.light_field, i});
                                   return views;
                               })
        .def("__len__", [](const LightFieldHandle& h) { return h.light_field->views.size(); });

    m.def(
        "load_light_field",
        [](const fs::path& dir, const std::vector<std::string>& inputs, std::size_t frame) {
            py::gil_scoped_release release;
            return LightFieldHandle{
                std::make_shared<LightField>(loadLightField(dir, inputs, frame))};
        },
        py::arg("path"), py::arg("inputs") = std::vector<std::string>{}, py::arg("frame") = 0,
        "Loads a light field from a folder holding cameras.json (or that file's path); "
        "`inputs` names the cameras to keep (default: all); `frame` picks the frame of a video "
        "light field (raw YUV files or image sequences).");
}

// ---- rendering -------------------------------------------------------------------------------

template <typename T>
T parsed(std::optional<T> value, const std::string& field, const std::string& name,
         const std::string& expected) {
    if (!value) throw Error("", field, name, "expected " + expected);
    return *value;
}

double radiusOf(const py::object& radius) {
    if (radius.is_none()) return 0;
    if (py::isinstance<py::str>(radius)) {
        const auto text = radius.cast<std::string>();
        if (text != "auto") throw Error("", "radius", text, "expected \"auto\" or metres");
        return 0;
    }
    return radius.cast<double>();
}

// A limit on TBB's workers while it lives; none for 0.
std::unique_ptr<tbb::global_control> threadLimit(int threads) {
    if (threads <= 0) return nullptr;
    return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                 std::size_t(threads));
}

py::dict statsOf(const RenderStats& s) {
    py::dict d;
    d["rays"] = s.rays;
    d["camera_rays"] = s.camera_rays;
    d["bvh_queries"] = s.bvh_queries;
    d["gathered"] = s.gathered;
    d["scene_builds"] = s.scene_builds;
    d["surfels"] = s.surfels;
    d["scene_bytes_peak"] = s.scene_bytes_peak;
    d["build_seconds"] = s.build_seconds;
    return d;
}

class PyRenderer {
  public:
    PyRenderer(const LightFieldHandle& handle, const RenderOptions& options,
               const std::vector<CameraEntry>& views)
        : m_light_field(handle.light_field), m_options(options) {
        validate(m_options);
        const auto limit = threadLimit(m_options.threads);
        m_light_field = inputsFor(std::move(m_light_field), m_options);
        // One radius for all the views given, as `odibr render` chooses it for its views file.
        if (!views.empty()) {
            const std::vector<Camera> cameras = camerasOf(views);
            makeFor(cameras, radiusFor(*m_light_field, cameras, m_options.blend).radius);
            m_renderer->prepare(cameras);
        } else if (m_options.blend.window.radius > 0) {
            makeFor({}, m_options.blend.window.radius);
        }
        m_per_view = !m_renderer;
    }

    // The view inpainted as the options say; called without the GIL.
    Film render(const Camera& view) {
        const std::lock_guard<std::mutex> lock(m_mutex);
        const auto limit = threadLimit(m_options.threads);
        if (m_per_view) {
            const double radius = radiusFor(*m_light_field, {view}, m_options.blend).radius;
            if (!m_renderer || radius != m_radius) makeFor({view}, radius);
        }
        Film film = m_renderer->render(view);
        if (m_options.inpaint == Inpaint::Depth) fillHoles(film);
        return film;
    }

    // Views rendered with one radius, chosen for all of them (unless one was given).
    std::vector<Film> renderViews(const std::vector<Camera>& views) {
        const std::lock_guard<std::mutex> lock(m_mutex);
        const auto limit = threadLimit(m_options.threads);
        if (m_per_view) {
            const double radius = radiusFor(*m_light_field, views, m_options.blend).radius;
            if (!m_renderer || radius != m_radius) makeFor(views, radius);
            m_renderer->prepare(views);
        }
        std::vector<Film> films;
        for (const Camera& view : views) {
            films.push_back(m_renderer->render(view));
            if (m_options.inpaint == Inpaint::Depth) fillHoles(films.back());
        }
        return films;
    }

    [[nodiscard]] std::optional<double> radius() const {
        const std::lock_guard<std::mutex> lock(m_mutex);
        return m_renderer ? std::optional<double>(m_radius) : std::nullopt;
    }
    [[nodiscard]] RenderStats stats() const {
        const std::lock_guard<std::mutex> lock(m_mutex);
        return m_renderer ? m_renderer->stats() : RenderStats{};
    }
    [[nodiscard]] const RenderOptions& options() const { return m_options; }

  private:
    void makeFor(const std::vector<Camera>& views, double radius) {
        RenderOptions chosen = m_options;
        chosen.blend.window.radius = radius;
        m_renderer = makeRenderer(m_light_field, chosen, views);
        m_radius = radius;
    }

    std::shared_ptr<const LightField> m_light_field;
    RenderOptions m_options;
    bool m_per_view = false;
    std::unique_ptr<Renderer> m_renderer;
    double m_radius = 0;
    mutable std::mutex m_mutex;
};

py::tuple filmArrays(Film&& film) {
    const int w = film.width(), h = film.height();
    std::vector<std::uint8_t> rgb = uint8Samples(srgbEncoded(film.rgb));
    return py::make_tuple(ownedArray(std::move(rgb), {h, w, 3}, py::dtype::of<std::uint8_t>()),
                          floatArray(std::move(film.depth)),
                          ownedArray(std::move(film.holes), {h, w}, py::dtype::of<bool>()));
}

constexpr const char* kRendererDoc =
    R"(Renders virtual views of a light field, as `odibr render` does.

method: "ray" (surfels) or "warp" (forward warping); falloff: "gaussian" or "linear";
radius: None or "auto" to choose the disk radius, else metres; zband: relative depth band
that blends with the nearest sample; edge_samples: n x n colour rays on depth edges (ray); edge_subdivision: the depth-edge band as
s x s sub-pixels (ray, 1 = pixel scale); exact: trace every active camera of a ray instead of
taking the others' hits from their depth maps where the strongest agree (ray, the reference);
rounding: "hybrid", "nearest" or "four" (warp); inpaint: "depth" (the default: holes filled,
still marked) or "none"; fix_edges:
recolour input pixels across depth edges first; depth_repair: "auto" (soft depth edges of
the inputs repaired where found), "on" or "off"; threads: worker threads (0 = all cores);
max_memory: surfel-scene budget in bytes (None = the default share of memory);
view_dependent: "auto" (a parallax layer where screening finds view-dependent pixels), "on" or
"off"; layers: a folder `odibr analyze` wrote, to use instead of analysing.

views: the cameras that will be rendered. The auto radius is chosen once for all of them,
as `odibr render` chooses it for the cameras of its --views file, so that a render of one of
them equals the command line's. Without views, each render() uses the auto radius chosen
for that camera alone.)";

void bindRenderer(py::module_& m) {
    py::class_<PyRenderer>(m, "Renderer", kRendererDoc)
        .def(py::init([](const LightFieldHandle& light_field, const std::string& method,
                         const std::string& falloff, const py::object& radius, float zband,
                         int edge_samples, int edge_subdivision, bool exact,
                         const std::string& rounding, const std::string& inpaint, bool fix_edges,
                         int threads, std::optional<std::size_t> max_memory,
                         const std::vector<CameraEntry>& views, const std::string& view_dependent,
                         const std::optional<fs::path>& layers, const std::string& depth_repair) {
                 RenderOptions o;
                 o.method = parsed(methodFromName(method), "method", method, "ray or warp");
                 o.blend.window.falloff =
                     parsed(falloffFromName(falloff), "falloff", falloff, "gaussian or linear");
                 o.blend.window.radius = radiusOf(radius);
                 o.blend.zband = zband;
                 o.edge_samples_per_axis = edge_samples;
                 o.edge_subdivision = edge_subdivision;
                 o.exact = exact;
                 o.rounding = parsed(roundingFromName(rounding), "rounding", rounding,
                                     "hybrid, nearest or four");
                 o.inpaint = parsed(inpaintFromName(inpaint), "inpaint", inpaint, "none or depth");
                 o.fix_edges = fix_edges;
                 o.depth_repair.mode = parsed(depthRepairFromName(depth_repair), "depth_repair",
                                              depth_repair, "auto, on or off");
                 o.threads = threads;
                 o.max_memory_bytes = max_memory.value_or(0);
                 o.view_dependent = parsed(viewDependentFromName(view_dependent), "view_dependent",
                                           view_dependent, "auto, on or off");
                 if (layers) o.layers = *layers;
                 py::gil_scoped_release release;
                 return std::make_unique<PyRenderer>(light_field, o, views);
             }),
             py::arg("light_field"), py::kw_only(),
             py::arg("method") = methodName(RenderOptions{}.method),
             py::arg("falloff") = falloffName(RenderOptions{}.blend.window.falloff),
             py::arg("radius") = py::none(), py::arg("zband") = RenderOptions{}.blend.zband,
             py::arg("edge_samples") = RenderOptions{}.edge_samples_per_axis,
             py::arg("edge_subdivision") = RenderOptions{}.edge_subdivision,
             py::arg("exact") = RenderOptions{}.exact,
             py::arg("rounding") = roundingName(RenderOptions{}.rounding),
             py::arg("inpaint") = inpaintName(RenderOptions{}.inpaint),
             py::arg("fix_edges") = RenderOptions{}.fix_edges,
             py::arg("threads") = RenderOptions{}.threads, py::arg("max_memory") = py::none(),
             py::arg("views") = std::vector<CameraEntry>{},
             py::arg("view_dependent") = viewDependentName(RenderOptions{}.view_dependent),
             py::arg("layers") = py::none(),
             py::arg("depth_repair") = depthRepairName(RenderOptions{}.depth_repair.mode))
        .def(
            "render",
            [](PyRenderer& r, const CameraEntry& view) {
                Film film;
                {
                    py::gil_scoped_release release;
                    film = r.render(view.camera);
                }
                return filmArrays(std::move(film));
            },
            py::arg("camera"),
            "Renders one view: (rgb H×W×3 uint8 sRGB as the PNG `odibr render` writes, depth "
            "H×W float32 metres, holes H×W bool). Holes are filled (inpaint=\"depth\", the "
            "default) or black with depth 0 (inpaint=\"none\"); the mask marks them either way.")
        .def(
            "render_views",
            [](PyRenderer& r, const std::vector<CameraEntry>& views) {
                std::vector<Film> films;
                {
                    py::gil_scoped_release release;
                    films = r.renderViews(camerasOf(views));
                }
                py::list out;
                for (Film& film : films) out.append(filmArrays(std::move(film)));
                return out;
            },
            py::arg("cameras"),
            "Renders several views, as render() does each, with one auto radius chosen for all "
            "of them (as `odibr render` chooses it for its views file): a list of (rgb, depth, "
            "holes).")
        .def_property_readonly("radius", &PyRenderer::radius,
                               "the disk radius in metres (None until chosen per view)")
        .def_property_readonly("method",
                               [](const PyRenderer& r) { return methodName(r.options().method); })
        .def_property_readonly("stats", [](const PyRenderer& r) { return statsOf(r.stats()); });
}

// ---- files and metrics -----------------------------------------------------------------------

void bindFilesAndMetrics(py::module_& m) {
    m.def(
        "read_cameras", [](const fs::path& file) { return readCameraList(file).cameras; },
        py::arg("path"), "The cameras of an MPEG cameras.json.");
    m.def(
        "cubemap_faces", [](const CameraEntry& view) { return cubemapFacesOf({view}); },
        py::arg("camera"),
        "The six 90° faces of a view (<Name>_px, _nx, _py, _ny, _pz, _nz) at its angular "
        "resolution, as `odibr render --cubemap` renders them.");
    m.def(
        "write_cameras",
        [](const fs::path& file, const std::vector<CameraEntry>& cameras,
           const std::string& content_name) {
            writeCameraList(file, {content_name, cameras});
            return file;
        },
        py::arg("path"), py::arg("cameras"), py::arg("content_name") = "",
        "Writes cameras as an MPEG cameras.json and returns its path. read_cameras reads "
        "back equal cameras, rotations included when they come from MPEG angles (a file, or "
        "ypr); a rotation set as some other matrix comes back to rounding.");
    m.def(
        "read_image",
        [](const fs::path& file) {
            StoredImage stored = readImageFile(file);
            return floatArray(std::move(stored.image));
        },
        py::arg("path"),
        "An image file's samples as float32, H×W or H×W×C: integer samples scaled to [0, 1] "
        "(no colour decoding), float samples as stored.");
    m.def(
        "evaluate",
        [](const py::array& prediction, const py::array& reference,
           const std::optional<py::array>& holes) {
            const Image pred = imageOf(prediction, 3, "prediction", unitCode);
            const Image ref = imageOf(reference, 3, "reference", unitCode);
            if (pred.width != ref.width || pred.height != ref.height) {
                throw Error("", "prediction",
                            std::to_string(pred.width) + "x" + std::to_string(pred.height),
                            "size differs from the reference's");
            }
            std::vector<std::uint8_t> excluded;
            if (holes) excluded = maskOf(*holes, pred.width, pred.height, "holes");
            double psnr = 0, psnr_valid = 0, structural = 0;
            {
                py::gil_scoped_release release;
                psnr = psnr8(pred, ref);
                if (holes) psnr_valid = psnr8(pred, ref, excluded);
                structural = ssim8(pred, ref);
            }
            py::dict result;
            result["psnr"] = psnr;
            if (holes) result["psnr_valid"] = psnr_valid;
            result["ssim"] = structural;
            return result;
        },
        py::arg("prediction"), py::arg("reference"), py::arg("holes") = py::none(),
        "Metrics of an H×W×3 sRGB image against a reference (uint8 codes or [0, 1] floats): "
        "psnr (capped at 100 dB for identical images), psnr_valid (without the pixels where "
        "`holes` is true) and ssim, as `odibr eval` reports them.");
}

}  // namespace
}  // namespace odibr

PYBIND11_MODULE(odibr, m) {
    m.doc() = "odibr: depth-image-based rendering of light fields.";
    // One line that names the file, field and value at fault.
    py::register_exception<odibr::Error>(m, "Error", PyExc_ValueError);
    odibr::bindCamera(m);
    odibr::bindLightField(m);
    odibr::bindRenderer(m);
    odibr::bindFilesAndMetrics(m);
}
