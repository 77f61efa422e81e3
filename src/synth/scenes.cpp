// The built-in scenes (described in synth.h). Room and objects leave a 0.4 m rig at the
// origin room to spare; texture periods grow with distance so that every object shows detail
// at a few pixels' scale in a typical view.

#include <cmath>

#include "odibr/error.h"
#include "odibr/synth.h"

namespace odibr {
namespace {

using Pattern = Texture::Pattern;

Texture texture(Pattern pattern, const Vec3d& a, const Vec3d& b, double period,
                const Vec3d& across = Vec3d::UnitX(), int octaves = 1) {
    Texture t;
    t.pattern = pattern;
    t.a = a;
    t.b = b;
    t.period = period;
    t.across = across.normalized();
    t.octaves = octaves;
    return t;
}

Texture checker(const Vec3d& a, const Vec3d& b, double period) {
    return texture(Pattern::Checker, a, b, period);
}
Texture stripes(const Vec3d& a, const Vec3d& b, double period, const Vec3d& across) {
    return texture(Pattern::Stripes, a, b, period, across);
}
Texture noise(const Vec3d& a, const Vec3d& b, double period, int octaves) {
    return texture(Pattern::Noise, a, b, period, Vec3d::UnitX(), octaves);
}

// The rectangle at coordinate `at` of `axis`, spanning [lo, hi] in the next two axes (cyclic).
Quad axisQuad(int axis, double at, const Vec2d& lo, const Vec2d& hi) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    Quad q;
    q.corner = Vec3d::Zero();
    q.corner[axis] = at, q.corner[a] = lo.x(), q.corner[b] = lo.y();
    q.edge_u = (hi.x() - lo.x()) * Vec3d::Unit(a);
    q.edge_v = (hi.y() - lo.y()) * Vec3d::Unit(b);
    return q;
}

Box boxAround(const Vec3d& centre, const Vec3d& size) {
    return {centre - size / 2, centre + size / 2};
}

void add(SynthScene& scene, std::string name, Shape shape, Texture tex, double mirror = 0) {
    scene.objects.push_back({std::move(name), std::move(shape), Material{std::move(tex), mirror}});
}

SynthScene planeScene() {
    SynthScene s;
    s.name = "plane";
    // Smooth noise only: a surface that resampling can reproduce closely.
    add(s, "wall", axisQuad(0, 2.0, {-8, -8}, {8, 8}),
        noise({0.12, 0.18, 0.35}, {0.95, 0.85, 0.55}, 0.6, 3));
    return s;
}

SynthScene roomScene() {
    SynthScene s;
    s.name = "room";
    // Walls at x −4 and 5, y ±3.5, z ±1.5, each 1 cm oversized so that no ray slips through
    // a corner seam.
    const double e = 0.01;
    const Vec2d xy_lo(-4 - e, -3.5 - e), xy_hi(5 + e, 3.5 + e);
    const Vec2d yz_lo(-3.5 - e, -1.5 - e), yz_hi(3.5 + e, 1.5 + e);
    const Vec2d zx_lo(-1.5 - e, -4 - e), zx_hi(1.5 + e, 5 + e);
    add(s, "floor", axisQuad(2, -1.5, xy_lo, xy_hi),
        checker({0.75, 0.72, 0.65}, {0.18, 0.16, 0.15}, 0.5));
    add(s, "ceiling", axisQuad(2, 1.5, xy_lo, xy_hi),
        noise({0.6, 0.6, 0.62}, {0.9, 0.9, 0.88}, 1.0, 2));
    add(s, "front wall", axisQuad(0, 5.0, yz_lo, yz_hi),
        stripes({0.8, 0.3, 0.2}, {0.9, 0.85, 0.7}, 0.25, Vec3d::UnitY()));
    add(s, "back wall", axisQuad(0, -4.0, yz_lo, yz_hi),
        noise({0.1, 0.3, 0.15}, {0.7, 0.85, 0.5}, 0.3, 4));
    add(s, "left wall", axisQuad(1, 3.5, zx_lo, zx_hi),
        stripes({0.2, 0.25, 0.6}, {0.85, 0.85, 0.9}, 0.1, Vec3d::UnitZ()));
    add(s, "right wall", axisQuad(1, -3.5, zx_lo, zx_hi),
        checker({0.85, 0.8, 0.3}, {0.3, 0.2, 0.5}, 0.2));

    add(s, "near sphere", Sphere{{0.0, -0.9, -0.5}, 0.2},
        noise({0.9, 0.2, 0.1}, {0.95, 0.9, 0.3}, 0.05, 2));
    add(s, "ball", Sphere{{1.2, 0.6, -0.3}, 0.3}, checker({0.9, 0.9, 0.9}, {0.1, 0.3, 0.7}, 0.1));
    add(s, "big ball", Sphere{{-1.2, -1.8, 0.4}, 0.5},
        stripes({0.2, 0.6, 0.3}, {0.9, 0.9, 0.6}, 0.08, Vec3d::UnitZ()));
    add(s, "crate", boxAround({2.0, -1.2, -1.0}, {0.8, 0.8, 1.0}),
        noise({0.35, 0.2, 0.1}, {0.8, 0.6, 0.35}, 0.1, 2));
    add(s, "cabinet", boxAround({-2.5, 1.6, -0.9}, {1.0, 1.2, 1.2}),
        stripes({0.7, 0.7, 0.75}, {0.25, 0.25, 0.3}, 0.05, {1, 1, 0}));
    add(s, "shelf", boxAround({3.85, 2.0, -0.65}, {0.7, 1.0, 1.7}),
        checker({0.6, 0.4, 0.2}, {0.9, 0.75, 0.5}, 0.3));
    add(s, "drum", Cylinder{{0.6, 2.2, -1.5}, 0.35, 2.0},
        stripes({0.9, 0.5, 0.1}, {0.3, 0.1, 0.05}, 0.15, Vec3d::UnitZ()));
    // Just short of the ceiling: a cap flush with it would tie with the ceiling.
    add(s, "pillar", Cylinder{{-3.2, -2.6, -1.5}, 0.3, 2.99},
        checker({0.85, 0.85, 0.85}, {0.35, 0.35, 0.4}, 0.15));
    return s;
}

SynthScene mirrorScene() {
    SynthScene s = roomScene();
    s.name = "mirror";
    // Vertical, 2.6 m wide and 2.0 m tall, centred 3 m ahead and turned 20° about Z; its
    // front faces the origin. Clear of the shelf, behind the crate and the ball. Seen at an
    // angle and partly behind the ball, it still fills half of every facing gt view.
    const double yaw = radians(20);
    const Vec3d centre(3.0, -0.2, 0.0), across(std::sin(yaw), -std::cos(yaw), 0);
    const Vec3d up = Vec3d::UnitZ(), back(std::cos(yaw), std::sin(yaw), 0);
    auto rectangle = [&](double width, double height, const Vec3d& at) {
        return Quad{at - width / 2 * across - height / 2 * up, width * across, height * up};
    };
    add(s, "mirror", rectangle(2.6, 2.0, centre), Texture{}, 0.9);
    // The frame, 10 cm on each side: a board just behind the mirror, so that no ray slips
    // between the two and the mirror's edge is the frame's inner edge. A detector must tell
    // its texture from a reflection.
    add(s, "mirror frame", rectangle(2.8, 2.2, centre + 0.0015 * back),
        noise({0.3, 0.16, 0.07}, {0.85, 0.6, 0.35}, 0.04, 3));
    s.focus = centre;
    return s;
}

SynthScene deepScene() {
    SynthScene s;
    s.name = "deep";
    const Vec3d red(0.8, 0.2, 0.15), cream(0.95, 0.9, 0.75), blue(0.15, 0.3, 0.8);
    const Vec3d green(0.2, 0.7, 0.3), grey(0.5, 0.5, 0.5);
    // Surfaces 0.5 m from the centre: 0.1 m ahead of the cameras of a 0.4 m rig there.
    add(s, "near front", Sphere{{0.55, 0, 0}, 0.05}, checker(red, cream, 0.01));
    add(s, "near left", Sphere{{0, 0.55, 0}, 0.05}, checker(blue, cream, 0.01));
    add(s, "near top", Sphere{{0, 0, 0.55}, 0.05}, checker(green, cream, 0.01));
    add(s, "near bottom", Sphere{{0, 0, -0.55}, 0.05}, checker(grey, cream, 0.01));
    add(s, "box 2 m", boxAround({-1.5, -1.3, 0}, Vec3d::Constant(0.6)), checker(blue, cream, 0.1));
    add(s, "ball 10 m", Sphere{{-9.5, 3.0, 1.0}, 1.5}, stripes(red, cream, 0.3, Vec3d::UnitZ()));
    add(s, "tower 50 m", Cylinder{{5, -50, -20}, 6, 40}, checker(green, cream, 2.0));
    add(s, "block 200 m", boxAround({150, 130, 0}, Vec3d::Constant(60)), checker(red, grey, 8.0));
    add(s, "sky", Sphere{Vec3d::Zero(), 1000}, noise({0.25, 0.4, 0.8}, cream, 150, 4));
    return s;
}

}  // namespace

std::vector<std::string> sceneNames() {
    return {"plane", "room", "mirror", "deep"};
}

SynthScene makeScene(const std::string& name) {
    if (name == "plane") return planeScene();
    if (name == "room") return roomScene();
    if (name == "mirror") return mirrorScene();
    if (name == "deep") return deepScene();
    throw Error("", "scene", name, "unknown scene; expected plane, room, mirror or deep");
}

}  // namespace odibr
