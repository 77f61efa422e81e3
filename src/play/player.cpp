#include <algorithm>
#include <chrono>
#include <list>
#include <map>

#include "odibr/error.h"
#include "odibr/kd_tree.h"
#include "odibr/play.h"
#include "odibr/render.h"

namespace odibr {

namespace fs = std::filesystem;

namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Extension cameras that share a centre (the faces of a cubemap) are one position.
struct Position {
    Vec3d centre;
    std::vector<int> cameras;  // indices into the camera list
};

std::vector<Position> positionsOf(const CameraList& list) {
    std::vector<Position> positions;
    std::map<std::array<double, 3>, int> index;
    for (int i = 0; i < int(list.cameras.size()); ++i) {
        const Vec3d& c = list.cameras[i].camera.C;
        const auto [it, added] =
            index.emplace(std::array<double, 3>{c.x(), c.y(), c.z()}, int(positions.size()));
        if (added) positions.push_back({c, {}});
        positions[it->second].cameras.push_back(i);
    }
    return positions;
}

// Median distance from a position to its nearest neighbour, by k-d tree (the rig helper is
// quadratic in the camera count).
double medianSpacing(const KdTree& tree) {
    std::vector<double> nearest;
    for (int i = 0; i < int(tree.size()); ++i) {
        const auto n = tree.nearest(tree.point(i), 2);
        if (n.size() == 2) nearest.push_back(n[1].distance);
    }
    if (nearest.empty()) return 0;
    std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
    return nearest[nearest.size() / 2];
}

}  // namespace

struct Player::Impl {
    fs::path dir;
    CameraList list;
    PlaySettings settings;
    std::vector<Position> positions;
    KdTree tree;

    // Loaded views per position; the least recently used are dropped beyond the capacity.
    std::map<int, std::vector<View>> cache;
    std::list<int> recent;
    std::size_t capacity;

    // The renderer of the current selection, over views moved out of the cache.
    std::vector<int> selection;
    std::vector<std::size_t> counts;  // views per selected position, in order
    std::shared_ptr<LightField> frame = std::make_shared<LightField>();
    std::unique_ptr<Renderer> renderer;

    Impl(const fs::path& path, PlaySettings s) : dir(path), settings(s) {
        if (settings.k < 1) throw Error("", "k", std::to_string(settings.k), "expected >= 1");
        list = readCameraList(cameraFileOf(path));
        if (!fs::is_directory(dir)) dir = dir.parent_path();
        positions = positionsOf(list);
        std::vector<Vec3d> centres;
        for (const Position& p : positions) centres.push_back(p.centre);
        tree = KdTree(centres);
        capacity = std::size_t(2 * settings.k + 2);
        if (!(settings.blend.window.radius > 0)) {
            const double spacing = medianSpacing(tree);
            settings.blend.window.radius =
                baseRadiusFactor(settings.blend.window.falloff) * spacing;
            if (!(settings.blend.window.radius > 0)) {
                throw Error(path.string(), "window.radius", "auto",
                            "a single extension position has no spacing; give a radius");
            }
        }
    }

    std::vector<View> load(int position) const {
        std::vector<View> views;
        for (const int i : positions[position].cameras) {
            View v;
            v.entry = list.cameras[i];
            v.color = loadColor(colorFileOf(dir, v.entry), v.entry);
            v.depth = loadDepth(depthFileOf(dir, v.entry), v.entry, v.invalid_depth);
            if (v.camera().projection == Projection::Equirectangular) {
                for (View& face : cubeFacesOf(v)) views.push_back(std::move(face));
            } else {
                views.push_back(std::move(v));
            }
        }
        return views;
    }

    // Moves the selection's views back into the cache.
    void release() {
        renderer.reset();
        std::size_t next = 0;
        for (std::size_t s = 0; s < selection.size(); ++s) {
            std::vector<View>& views = cache[selection[s]];
            for (std::size_t j = 0; j < counts[s]; ++j)
                views.push_back(std::move(frame->views[next++]));
        }
        frame->views.clear();
        selection.clear();
        counts.clear();
    }

    void select(const std::vector<int>& wanted) {
        release();
        for (const int p : wanted) {
            if (!cache.count(p)) cache[p] = load(p);
            recent.remove(p);
            recent.push_front(p);
            std::vector<View>& views = cache[p];
            counts.push_back(views.size());
            for (View& v : views) frame->views.push_back(std::move(v));
            views.clear();
        }
        selection = wanted;
        while (recent.size() > capacity) {
            cache.erase(recent.back());
            recent.pop_back();
        }
        frame->dir = dir;
        frame->content_name = list.content_name;
        RenderOptions options;
        options.method = settings.forward_warp ? Method::Warp : Method::Ray;
        options.blend = settings.blend;
        // The extension views already show reflections where they belong; a parallax analysis
        // of every new selection of nearest views would cost each frame more than it renders.
        options.view_dependent = ViewDependent::Off;
        renderer = makeRenderer(frame, options, {});
    }
};

Player::Player(const fs::path& extended_light_field, PlaySettings settings)
    : m_impl(std::make_unique<Impl>(extended_light_field, settings)) {}

Player::~Player() = default;

std::size_t Player::extensionCameras() const {
    return m_impl->positions.size();
}

double Player::radius() const {
    return m_impl->settings.blend.window.radius;
}

Film Player::render(const Camera& view, FrameStats* stats) {
    Impl& impl = *m_impl;
    const auto start = std::chrono::steady_clock::now();
    std::vector<int> wanted;
    for (const KdTree::Neighbour& n : impl.tree.nearest(view.C, impl.settings.k)) {
        wanted.push_back(n.index);
    }
    std::sort(wanted.begin(), wanted.end());
    const bool reused = wanted == impl.selection;
    if (!reused) impl.select(wanted);
    const double load = secondsSince(start);
    const auto render_start = std::chrono::steady_clock::now();
    Film film = impl.renderer->render(view);
    if (stats) {
        stats->reused = reused;
        stats->load_seconds = load;
        stats->render_seconds = secondsSince(render_start);
        stats->cameras.clear();
        for (const int p : wanted) {
            for (const int i : impl.positions[p].cameras) {
                stats->cameras.push_back(impl.list.cameras[i].camera.name);
            }
        }
    }
    return film;
}

}  // namespace odibr
