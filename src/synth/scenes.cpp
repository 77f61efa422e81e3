// The built-in scenes (described in synth.h). Room and objects leave a 0.4 m rig at the
// origin room to spare; texture periods grow with distance so that every object shows detail
// at a few pixels' scale in a typical view.

#include <cmath>
#include <sstream>
#include <vector>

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

// Thin structures: rods and wires of 0.5–3 px in the views the scene is made for, 256 px wide
// with a 100° field of view. The diameter that spans `px` pixels at planar depth `depth` in
// such a view's centre:
double thinDiameter(double px, double depth) {
    const double focal_px = 128 / std::tan(radians(50));
    return px * depth / focal_px;
}

std::string number(double value) {
    std::ostringstream text;
    text << value;
    return text.str();
}

struct RodSpec {
    double depth, lateral, px;  // along the heading, to its left, width in the view
    Vec3d colour;
};
struct WireSpec {
    double depth, height, half_span, px;
    Vec3d colour;
};
// One quarter of the room: a view along `forward` from the origin sees its rods and wire, each
// within 35° of its axis, and the neighbouring views see none of them.
struct Heading {
    std::string name;
    Vec3d forward;
    std::vector<RodSpec> rods;
    WireSpec wire;
};

SynthScene thinScene() {
    SynthScene s;
    s.name = "thin";
    // Shade = albedo: a pixel's colour mixes a rod's single colour with what lies behind it in
    // proportion to the rod's coverage of the pixel.
    s.ambient = 1;
    const double floor = -1.5, ceiling = 1.5, e = 0.01;
    const double front = 5, back = -4.8, left = 5.5, right = -4.6;
    // Muted backgrounds, each wall at its own distance and with its own pattern.
    const Vec2d xy_lo(back - e, right - e), xy_hi(front + e, left + e);
    const Vec2d yz_lo(right - e, floor - e), yz_hi(left + e, ceiling + e);
    const Vec2d zx_lo(floor - e, back - e), zx_hi(ceiling + e, front + e);
    add(s, "floor", axisQuad(2, floor, xy_lo, xy_hi),
        checker({0.45, 0.42, 0.4}, {0.25, 0.24, 0.23}, 0.5));
    add(s, "ceiling", axisQuad(2, ceiling, xy_lo, xy_hi),
        noise({0.6, 0.6, 0.6}, {0.8, 0.8, 0.8}, 1.0, 2));
    // Vertical stripes behind vertical rods: silhouettes against texture edges.
    add(s, "front wall", axisQuad(0, front, yz_lo, yz_hi),
        stripes({0.35, 0.35, 0.38}, {0.7, 0.68, 0.62}, 0.3, Vec3d::UnitY()));
    add(s, "back wall", axisQuad(0, back, yz_lo, yz_hi),
        checker({0.3, 0.3, 0.3}, {0.65, 0.65, 0.6}, 0.25));
    add(s, "left wall", axisQuad(1, left, zx_lo, zx_hi),
        noise({0.25, 0.27, 0.3}, {0.75, 0.73, 0.7}, 0.2, 3));
    add(s, "right wall", axisQuad(1, right, zx_lo, zx_hi),
        stripes({0.4, 0.38, 0.35}, {0.72, 0.72, 0.75}, 0.15, Vec3d::UnitZ()));
    // Near screens behind some rods: backgrounds 0.6 m behind them that end along the rod.
    add(s, "front screen", axisQuad(0, 1.6, {0.3, -0.8}, {1.0, 0.8}),
        noise({0.3, 0.3, 0.3}, {0.7, 0.7, 0.7}, 0.05, 2));
    add(s, "right screen", axisQuad(1, -2.6, {-0.8, -0.45}, {0.8, 0.6}),
        checker({0.35, 0.35, 0.4}, {0.7, 0.7, 0.65}, 0.08));

    // Saturated colours, far from every background's.
    const Vec3d red(0.85, 0.05, 0.05), green(0.05, 0.7, 0.1), blue(0.1, 0.15, 0.9);
    const Vec3d yellow(0.9, 0.8, 0.05), magenta(0.8, 0.05, 0.75), cyan(0.05, 0.75, 0.8);
    const Vec3d orange(0.95, 0.4, 0.02);
    // Every depth has rods from 0.5 to 3 px over the four headings.
    const std::vector<Heading> headings = {
        {"front",
         Vec3d::UnitX(),
         {{1, -0.55, 0.5, red},
          {1, 0.45, 2, cyan},
          {2, -0.3, 1, yellow},
          {2, -1.4, 3, blue},
          {4, 0.2, 1.5, magenta},
          {4, -1.6, 0.75, green}},
         {2, 0.45, 1.4, 1, orange}},
        {"left",
         Vec3d::UnitY(),
         {{1, 0.3, 1, magenta},
          {1, -0.5, 3, yellow},
          {2, 0.9, 0.5, green},
          {2, -0.2, 1.5, red},
          {4, -1.5, 2, cyan},
          {4, 0.6, 1, blue}},
         {1, -0.3, 0.7, 1.5, orange}},
        {"back",
         -Vec3d::UnitX(),
         {{1, 0.0, 0.75, green},
          {1, 0.6, 1.5, blue},
          {2, 0.3, 2, magenta},
          {2, -0.9, 0.75, red},
          {4, -0.6, 3, yellow},
          {4, 1.4, 0.5, cyan}},
         {4, 0.8, 2.8, 2, orange}},
        {"right",
         -Vec3d::UnitY(),
         {{1, -0.35, 0.5, cyan},
          {1, 0.5, 1.25, red},
          {2, 0.0, 2.5, green},
          {2, -1.1, 1.25, magenta},
          {4, 1.8, 1, yellow},
          {4, -1.9, 2.5, blue}},
         {2, 0.7, 1.4, 0.75, orange}},
    };
    const auto constant = [](const Vec3d& colour) {
        return texture(Pattern::Constant, colour, colour, 1);
    };
    for (const Heading& h : headings) {
        const Vec3d lateral = Vec3d::UnitZ().cross(h.forward);
        for (const RodSpec& rod : h.rods) {
            const Vec3d foot =
                rod.depth * h.forward + rod.lateral * lateral + floor * Vec3d::UnitZ();
            // Just short of the ceiling: a cap flush with it would tie with the ceiling.
            add(s, "rod " + h.name + " " + number(rod.depth) + " m " + number(rod.px) + " px",
                Cylinder{foot, thinDiameter(rod.px, rod.depth) / 2, ceiling - floor - e},
                constant(rod.colour));
        }
        const WireSpec& w = h.wire;
        const double thickness = thinDiameter(w.px, w.depth);
        const Vec3d size = thickness * (h.forward.cwiseAbs() + Vec3d::UnitZ()) +
                           2 * w.half_span * lateral.cwiseAbs();
        add(s, "rod " + h.name + " wire " + number(w.depth) + " m " + number(w.px) + " px",
            boxAround(w.depth * h.forward + w.height * Vec3d::UnitZ(), size), constant(w.colour));
    }
    return s;
}

// The room with two objects on periodic paths, placed from the frame number alone so that any
// frame can be rendered by itself.
SynthScene movingScene(std::size_t frame) {
    SynthScene s = roomScene();
    s.name = "moving";
    constexpr int kPeriod = 24;
    const double phase = 2 * kPi * double(frame % kPeriod) / kPeriod;
    // Clear of the ball below it, the crate and the shelf; seen by every view facing +X.
    const Vec3d ball = Vec3d(2.5, 0, 0.3) + Vec3d(std::cos(phase), std::sin(phase), 0);
    Texture ball_texture = checker({0.55, 0.15, 0.6}, {0.95, 0.9, 0.8}, 0.1);
    ball_texture.origin = ball;
    add(s, "moving ball", Sphere{ball, 0.4}, ball_texture);
    // Sunk 1 cm into the floor: a bottom face flush with it would tie with the floor.
    const Vec3d cube(4.3, -0.25 + 1.25 * std::sin(phase), -1.21);
    Texture cube_texture = noise({0.1, 0.45, 0.5}, {0.9, 0.95, 0.6}, 0.08, 2);
    cube_texture.origin = cube;
    add(s, "sliding cube", boxAround(cube, Vec3d::Constant(0.6)), cube_texture);
    return s;
}

}  // namespace

std::vector<std::string> sceneNames() {
    return {"plane", "room", "mirror", "deep", "thin", "moving"};
}

SynthScene makeScene(const std::string& name, std::size_t frame) {
    if (name == "plane") return planeScene();
    if (name == "room") return roomScene();
    if (name == "mirror") return mirrorScene();
    if (name == "deep") return deepScene();
    if (name == "thin") return thinScene();
    if (name == "moving") return movingScene(frame);
    throw Error("", "scene", name,
                "unknown scene; expected plane, room, mirror, deep, thin or moving");
}

}  // namespace odibr
