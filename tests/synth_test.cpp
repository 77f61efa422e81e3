// The synthetic truth source: exact depth, consistent geometry across views, mirrors,
// equirectangular views and the light fields it writes.

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <variant>

#include <tbb/parallel_for.h>

#include "odibr/camera_json.h"
#include "odibr/error.h"
#include "odibr/image_io.h"
#include "odibr/lightfield.h"
#include "odibr/rig.h"
#include "odibr/synth.h"
#include "test_support.h"

namespace odibr {
namespace {

Camera perspective(int w, int h, double fov_deg, const Vec3d& centre, const Vec3d& axis) {
    CameraSettings s;
    s.width = w, s.height = h, s.fov_deg = fov_deg;
    return makeCamera(s, "view", centre, rotationLookingAlong(axis));
}

Camera equirect(int w, int h, const Vec3d& centre) {
    CameraSettings s;
    s.projection = Projection::Equirectangular;
    s.width = w, s.height = h;
    return makeCamera(s, "erp", centre, rotationLookingAlong(Vec3d::UnitX()));
}

// One large plane at x = d facing the origin, nothing else.
SynthScene planeAt(double d) {
    SynthScene s;
    Texture t;
    t.pattern = Texture::Pattern::Checker;
    t.a = Vec3d(0.9, 0.8, 0.7), t.b = Vec3d(0.1, 0.2, 0.3), t.period = 0.1;
    s.objects.push_back({"plane", Quad{{d, 500, -500}, {0, -1000, 0}, {0, 0, 1000}}, {t, 0}});
    return s;
}

TEST(Synth, PlaneDepthIsExactAtEveryPixel) {
    const double d = 2.5;
    const SynthScene scene = planeAt(d);
    Image color, depth;
    renderView(scene, perspective(64, 48, 100, Vec3d::Zero(), Vec3d::UnitX()), 2, color, depth);
    for (float z : depth.pixels) ASSERT_NEAR(z, d, 1e-6 * d);

    // A tilted, displaced camera: planar depth from the pinhole model written out here, with
    // the ray through the pixel centre (col + 0.5, row + 0.5).
    const Vec3d axis = Vec3d(1, 0.35, -0.2).normalized();
    const Camera cam = perspective(40, 30, 70, Vec3d(0.3, -0.2, 0.1), axis);
    renderView(scene, cam, 1, color, depth);
    for (int row = 0; row < cam.height; ++row) {
        for (int col = 0; col < cam.width; ++col) {
            const Vec3d ray = cam.R_wc * Vec3d((col + 0.5 - cam.width / 2.0) / cam.fx,
                                               (row + 0.5 - cam.height / 2.0) / cam.fy, 1);
            const double expected = (d - cam.C.x()) / ray.x();  // ray has camera z = 1
            ASSERT_NEAR(depth.at(col, row), expected, 1e-6 * expected) << col << "," << row;
        }
    }
}

TEST(Synth, EquirectangularDepthIsDistance) {
    const double d = 1.5;
    const Camera cam = equirect(72, 36, Vec3d::Zero());
    Image color, depth;
    renderView(planeAt(d), cam, 1, color, depth);
    int hits = 0;
    for (int row = 0; row < cam.height; ++row) {
        for (int col = 0; col < cam.width; ++col) {
            // MPEG ERP: longitude 180° → −180° left to right, latitude 90° → −90° top down;
            // world X forward, Y left, Z up.
            const double lon = radians(180 - (col + 0.5) * 360.0 / cam.width);
            const double lat = radians(90 - (row + 0.5) * 180.0 / cam.height);
            const Vec3d dir(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon),
                            std::sin(lat));
            const float z = depth.at(col, row);
            if (dir.x() <= 0) {
                EXPECT_EQ(z, 0.0f) << col << "," << row;
                EXPECT_EQ(color.at(col, row, 0), 0.0f);
            } else if (d / dir.x() * std::max(std::abs(dir.y()), std::abs(dir.z())) < 500) {
                EXPECT_NEAR(z, d / dir.x(), 1e-6 * d / dir.x()) << col << "," << row;
                ++hits;
            }
        }
    }
    EXPECT_GT(hits, cam.width * cam.height / 3);
}

TEST(Synth, ReprojectionLandsOnTheSameSurfacePoint) {
    const SynthScene room = makeScene("room");
    const Camera a = perspective(48, 48, 90, Vec3d(0.1, 0.05, 0.0), Vec3d(1, 0.2, -0.1));
    const Camera b = perspective(48, 48, 90, Vec3d(-0.15, 0.2, 0.1), Vec3d(1, -0.1, 0.05));
    Image color, depth;
    renderView(room, a, 1, color, depth);
    int landed = 0, same = 0;
    for (int row = 0; row < a.height; ++row) {
        for (int col = 0; col < a.width; ++col) {
            const Vec3d p = a.unproject({col + 0.5, row + 0.5}, depth.at(col, row));
            const auto in_b = b.project(p);
            if (!in_b) continue;
            ++landed;
            const Vec3d dir = b.rayDirection(in_b->pixel);
            const auto hit = room.intersect(b.C, dir);
            ASSERT_TRUE(hit);  // a closed room
            // Visible from b: b's ray through that pixel ends on p, at the projected depth.
            if ((b.C + hit->t * dir - p).norm() < 1e-5 * in_b->depth) {
                ++same;
                EXPECT_NEAR(hit->t * dir.dot(b.axis()), in_b->depth, 1e-5 * in_b->depth);
            }
        }
    }
    EXPECT_GT(landed, a.width * a.height / 2);
    EXPECT_GT(same, landed * 9 / 10);  // the rest is occluded from b
}

TEST(Synth, MirrorDepthIsTheMirrorAndColourTheReflection) {
    // A textured plane 1 m behind the camera and a mirror 1 m ahead. The camera sees, through
    // the mirror, what its reflection (mirrored about the mirror plane, looking back) sees of
    // the plane without the mirror, scaled by the reflectance.
    SynthScene without = planeAt(-1.0);
    SynthScene with = without;
    with.objects.push_back(
        {"mirror", Quad{{1, 500, -500}, {0, -1000, 0}, {0, 0, 1000}}, {{}, 0.8}});
    const Camera cam = perspective(40, 30, 80, Vec3d(0, 0.1, 0.05), Vec3d(1, 0.1, 0.15));
    Camera reflected = cam;
    const Mat3d flip = Vec3d(-1, 1, 1).asDiagonal();
    reflected.C = Vec3d(2 - cam.C.x(), cam.C.y(), cam.C.z());
    reflected.R_wc = flip * cam.R_wc;

    Image color, depth, expected_color, far_depth;
    renderView(with, cam, 1, color, depth);
    renderView(without, reflected, 1, expected_color, far_depth);
    for (int row = 0; row < cam.height; ++row) {
        for (int col = 0; col < cam.width; ++col) {
            const Vec3d ray =
                cam.R_wc * Vec3d((col + 0.5 - cam.cx) / cam.fx, (row + 0.5 - cam.cy) / cam.fy, 1);
            ASSERT_NEAR(depth.at(col, row), 1.0 / ray.x(), 1e-6 / ray.x());
            for (int c = 0; c < 3; ++c) {
                ASSERT_NEAR(color.at(col, row, c), 0.8f * expected_color.at(col, row, c), 1e-5);
            }
        }
    }
    // The checker shows through: both of its colours appear.
    float lo = 1, hi = 0;
    for (int i = 0; i < cam.width * cam.height; ++i) {
        lo = std::min(lo, color.pixels[3 * i]), hi = std::max(hi, color.pixels[3 * i]);
    }
    EXPECT_GT(hi - lo, 0.15f);
}

TEST(Synth, MirrorSceneShowsTheRoomInTheMirror) {
    // Straight ahead from the origin: the mirror plane through (3, −0.2, 0) with normal
    // (cos 20°, sin 20°, 0) lies 3 − 0.2·tan 20° away. Odd size: a pixel centre on the axis.
    const Camera cam = perspective(33, 33, 40, Vec3d::Zero(), Vec3d::UnitX());
    Image with_mirror, depth, room_color, room_depth;
    renderView(makeScene("mirror"), cam, 1, with_mirror, depth);
    renderView(makeScene("room"), cam, 1, room_color, room_depth);
    const double expected = 3 - 0.2 * std::tan(radians(20));
    EXPECT_NEAR(depth.at(16, 16), expected, 1e-6 * expected);
    EXPECT_NEAR(room_depth.at(16, 16), 5.0, 5e-6);  // the front wall behind it
    double difference = 0;
    for (std::size_t i = 0; i < room_color.pixels.size(); ++i) {
        difference += std::abs(with_mirror.pixels[i] - room_color.pixels[i]);
    }
    EXPECT_GT(difference / room_color.pixels.size(), 0.05);
    for (float v : with_mirror.pixels) EXPECT_GT(v + 1e-6f, 0.0f);
}

TEST(Synth, MirrorTruthUnfoldsTheReflectedPath) {
    // Walls at x = −2 (behind the camera) and x = 3, and a mirror rectangle in the plane x = 1.
    // A ray from C along d meets the mirror after (1 − C.x)/d.x and the wall behind 3/d.x
    // later; past the mirror it meets the wall ahead after (3 − C.x)/d.x.
    SynthScene scene = planeAt(-2.0);
    scene.objects.push_back({"ahead", Quad{{3, 500, -500}, {0, -1000, 0}, {0, 0, 1000}}, {}});
    const Quad mirror{{1, 0.3, -0.2}, {0, -0.7, 0}, {0, 0, 0.55}};
    scene.objects.push_back({"mirror", mirror, {{}, 0.9}});
    const Vec3d C(0.2, 0.05, -0.02);
    const Camera cam = perspective(40, 30, 80, C, Vec3d(1, 0.1, 0.05));
    Image virtual_depth, mask, color, depth;
    renderMirrorTruth(scene, cam, virtual_depth, mask);
    renderView(scene, cam, 1, color, depth);

    // The mirror's corners projected into the image, in order around it.
    std::vector<Vec2d> corners;
    for (const Vec3d& p : {mirror.corner, Vec3d(mirror.corner + mirror.edge_u),
                           Vec3d(mirror.corner + mirror.edge_u + mirror.edge_v),
                           Vec3d(mirror.corner + mirror.edge_v)}) {
        corners.push_back(cam.project(p)->pixel);
    }
    auto cross = [](const Vec2d& a, const Vec2d& b) { return a.x() * b.y() - a.y() * b.x(); };
    const double winding = cross(corners[1] - corners[0], corners[2] - corners[1]) > 0 ? 1 : -1;
    int inside_count = 0, outside_count = 0;
    for (int row = 0; row < cam.height; ++row) {
        for (int col = 0; col < cam.width; ++col) {
            const Vec2d px(col + 0.5, row + 0.5);
            // Signed pixel distance inside the nearest edge's line (negative outside).
            double inside = 1e9;
            for (int k = 0; k < 4; ++k) {
                const Vec2d a = corners[k], edge = corners[(k + 1) % 4] - a;
                inside = std::min(inside, winding * cross(edge, px - a) / edge.norm());
            }
            if (std::abs(inside) < 1e-3) continue;  // on an edge: either answer is right
            const Vec3d d = cam.rayDirection(px);
            const double along = d.dot(cam.axis());
            if (inside > 0) {
                ++inside_count;
                ASSERT_EQ(mask.at(col, row), 1.0f) << col << "," << row;
                const double expected = (4 - C.x()) / d.x() * along;
                ASSERT_NEAR(virtual_depth.at(col, row), expected, 1e-6 * expected);
                ASSERT_NEAR(depth.at(col, row), (1 - C.x()) / d.x() * along, 1e-6);
            } else {
                ++outside_count;
                ASSERT_EQ(mask.at(col, row), 0.0f) << col << "," << row;
                ASSERT_EQ(virtual_depth.at(col, row), depth.at(col, row));
                const double expected = (3 - C.x()) / d.x() * along;
                ASSERT_NEAR(virtual_depth.at(col, row), expected, 1e-6 * expected);
            }
        }
    }
    EXPECT_GT(inside_count, 100);
    EXPECT_GT(outside_count, 100);

    // Equirectangular: the unfolded distance, (4 − C.x)/d.x on the mirror.
    const Camera erp = equirect(72, 36, C);
    renderMirrorTruth(scene, erp, virtual_depth, mask);
    renderView(scene, erp, 1, color, depth);
    int on_mirror = 0;
    for (int row = 0; row < erp.height; ++row) {
        for (int col = 0; col < erp.width; ++col) {
            const Vec3d d = erp.rayDirection({col + 0.5, row + 0.5});
            const Vec3d at_mirror = C + (1 - C.x()) / d.x() * d;
            const bool hits = d.x() > 0 && at_mirror.y() > -0.4 && at_mirror.y() < 0.3 &&
                              at_mirror.z() > -0.2 && at_mirror.z() < 0.35;
            ASSERT_EQ(mask.at(col, row), hits ? 1.0f : 0.0f) << col << "," << row;
            if (hits) {
                ++on_mirror;
                EXPECT_NEAR(virtual_depth.at(col, row), (4 - C.x()) / d.x(), 1e-5);
            } else {
                EXPECT_EQ(virtual_depth.at(col, row), depth.at(col, row));
            }
        }
    }
    EXPECT_GT(on_mirror, 10);
}

TEST(Synth, MirrorSceneFacingViewsSeeMostlyMirrorInAFrame) {
    const SynthScene scene = makeScene("mirror");
    ASSERT_TRUE(scene.focus);
    // The development set's settings: 103 × 69 facing views.
    CameraSettings s;
    s.width = s.height = 256, s.fov_deg = 110;
    const auto rig = makeRig(parseRigSpec("icosphere:2:0.4"), s);
    for (const Camera& view : gtViews("facing", rig, s, scene.focus)) {
        Image virtual_depth, mask;
        renderMirrorTruth(scene, view, virtual_depth, mask);
        double mirror = 0;
        for (float m : mask.pixels) mirror += m;
        EXPECT_GT(mirror / mask.pixels.size(), 0.5) << view.name;
    }
    // Rays from the centre to 5 cm inside and outside the mirror's right edge (1.3 m from its
    // centre): the mirror reflects; the frame, 1.5 mm behind it, is Lambertian.
    const Vec3d across(std::sin(radians(20)), -std::cos(radians(20)), 0);
    const auto inside = scene.trace(Vec3d::Zero(), (*scene.focus + 1.25 * across).normalized());
    EXPECT_EQ(inside.mirrors, 1);
    const Vec3d dir = (*scene.focus + 1.35 * across).normalized();
    const auto frame = scene.trace(Vec3d::Zero(), dir);
    EXPECT_EQ(frame.mirrors, 0);
    ASSERT_TRUE(frame.surface);
    EXPECT_EQ(frame.surface->name, "mirror frame");
    const Vec3d back(std::cos(radians(20)), std::sin(radians(20)), 0);  // the mirror's normal
    EXPECT_NEAR(frame.length, (back.dot(*scene.focus) + 0.0015) / back.dot(dir), 1e-9);
}

TEST(Synth, EquirectangularRoomIsClosedAndBounded) {
    const Camera cam = equirect(65, 33, Vec3d::Zero());  // odd: a pixel centre on (0°, 0°)
    Image color, depth;
    renderView(makeScene("room"), cam, 2, color, depth);
    const double diagonal = Vec3d(5, 3.5, 1.5).norm();
    for (float z : depth.pixels) {
        ASSERT_GT(z, 0.5f);
        ASSERT_LT(z, diagonal);
    }
    for (float v : color.pixels) {
        ASSERT_GE(v, 0.0f);
        ASSERT_LE(v, 1.0f);
    }
    EXPECT_NEAR(depth.at(32, 16), 5.0, 5e-6);  // front wall straight ahead
    // The right wall (y = −3.5) near longitude −90°.
    const double lon = radians(180 - 48.5 * 360 / 65);
    EXPECT_NEAR(depth.at(48, 16), 3.5 / -std::sin(lon), 5e-6);
}

TEST(Synth, DeepSceneSpansTenCentimetresToAKilometre) {
    const SynthScene deep = makeScene("deep");
    Image color, depth;
    // The top camera of a 0.4 m icosphere looks up at a sphere 0.1 m away.
    renderView(deep, perspective(33, 33, 60, Vec3d(0, 0, 0.4), Vec3d::UnitZ()), 1, color, depth);
    EXPECT_NEAR(depth.at(16, 16), 0.1, 1e-7);
    renderView(deep, perspective(33, 33, 60, Vec3d::Zero(), -Vec3d::UnitX()), 1, color, depth);
    EXPECT_NEAR(depth.at(16, 16), 1000.0, 1e-3);
}

// The middle of a rod of the thin scene: a vertical cylinder or a wire (a box).
Vec3d middleOfRod(const Shape& shape) {
    if (const auto* cylinder = std::get_if<Cylinder>(&shape)) {
        return cylinder->base + cylinder->height / 2 * Vec3d::UnitZ();
    }
    const Box& wire = std::get<Box>(shape);
    return (wire.lo + wire.hi) / 2;
}

// Every rig camera that looks towards a rod of the thin scene (its middle within 45° of the
// camera's axis) sees some of it: no rod hides behind another object from a whole direction.
TEST(Synth, ThinSceneRodsAreSeenByTheRigCamerasFacingThem) {
    const SynthScene thin = makeScene("thin");
    CameraSettings settings;
    settings.width = settings.height = 128;
    settings.fov_deg = 100;
    const std::vector<Camera> rig = makeRig(parseRigSpec("icosphere:2:0.4"), settings);
    // A 4 × 4 grid of rays per pixel: the thinnest rods, about 0.25 px wide here, meet some.
    std::vector<std::set<const SynthObject*>> seen(rig.size());
    tbb::parallel_for(std::size_t(0), rig.size(), [&](std::size_t c) {
        for (int row = 0; row < settings.height; ++row) {
            for (int col = 0; col < settings.width; ++col) {
                for (int k = 0; k < 16; ++k) {
                    const Vec2d px(col + (k % 4 + 0.5) / 4, row + (k / 4 + 0.5) / 4);
                    const auto hit = thin.intersect(rig[c].C, rig[c].rayDirection(px));
                    if (hit) seen[c].insert(hit->object);
                }
            }
        }
    });
    int rods = 0;
    for (const SynthObject& object : thin.objects) {
        if (object.name.rfind("rod ", 0) != 0) continue;
        ++rods;
        const Vec3d middle = middleOfRod(object.shape);
        int facing = 0;
        for (std::size_t c = 0; c < rig.size(); ++c) {
            const Vec3d towards = (middle - rig[c].C).normalized();
            if (towards.dot(rig[c].axis()) < std::cos(radians(45))) continue;
            ++facing;
            EXPECT_TRUE(seen[c].count(&object)) << object.name << " from " << rig[c].name;
        }
        EXPECT_GE(facing, 1) << object.name;
    }
    EXPECT_GT(rods, 0);
}

TEST(Synth, RenderingIsDeterministicAndSamplesAverage) {
    const SynthScene room = makeScene("room");
    const Camera cam = perspective(24, 20, 90, Vec3d::Zero(), Vec3d(1, 1, 0));
    Image c1, d1, c2, d2, centre, centre_depth;
    renderView(room, cam, 3, c1, d1);
    renderView(room, cam, 3, c2, d2);
    EXPECT_EQ(c1.pixels, c2.pixels);
    EXPECT_EQ(d1.pixels, d2.pixels);
    renderView(room, cam, 1, centre, centre_depth);
    EXPECT_EQ(centre_depth.pixels, d1.pixels);  // depth never depends on the colour samples
    const Vec3d expected = room.radiance(cam.C, cam.rayDirection({5.5, 7.5}));
    for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(centre.at(5, 7, c), float(expected[c]));
    EXPECT_THROW(renderView(room, cam, 0, c1, d1), Error);
}

TEST(Synth, TexturesAreBoundedAndPatterned) {
    Texture t;
    t.a = Vec3d(0.1, 0.2, 0.3), t.b = Vec3d(0.9, 0.8, 0.7), t.period = 0.5, t.octaves = 3;
    for (auto pattern :
         {Texture::Pattern::Checker, Texture::Pattern::Stripes, Texture::Pattern::Noise}) {
        t.pattern = pattern;
        double lo = 1, hi = 0;
        for (int i = 0; i < 1000; ++i) {
            const Vec3d p(0.013 * i, std::sin(0.1 * i), 0.007 * i - 3);
            const double v = albedoAt(t, p).x();
            lo = std::min(lo, v), hi = std::max(hi, v);
        }
        EXPECT_GE(lo, 0.1 - 1e-12);
        EXPECT_LE(hi, 0.9 + 1e-12);
        EXPECT_GT(hi - lo, 0.4);
    }
}

TEST(Synth, ShapesIntersectAnalytically) {
    const Vec3d o = Vec3d::Zero(), x = Vec3d::UnitX();
    auto hit = intersect(Sphere{{3, 0, 0}, 1}, o, x);
    ASSERT_TRUE(hit);
    EXPECT_DOUBLE_EQ(hit->t, 2);
    EXPECT_EQ(hit->normal, -x);
    hit = intersect(Sphere{{0, 0, 0}, 10}, o, x);  // from inside
    ASSERT_TRUE(hit);
    EXPECT_DOUBLE_EQ(hit->t, 10);
    hit = intersect(Box{{2, -1, -1}, {4, 1, 1}}, o, x);
    ASSERT_TRUE(hit);
    EXPECT_DOUBLE_EQ(hit->t, 2);
    EXPECT_EQ(hit->normal, -x);
    hit = intersect(Box{{-1, -1, -1}, {4, 1, 1}}, o, x);  // from inside
    ASSERT_TRUE(hit);
    EXPECT_DOUBLE_EQ(hit->t, 4);
    hit = intersect(Cylinder{{3, 0, -1}, 0.5, 2}, o, x);
    ASSERT_TRUE(hit);
    EXPECT_DOUBLE_EQ(hit->t, 2.5);
    hit = intersect(Cylinder{{0, 0, 2}, 0.5, 2}, o, Vec3d::UnitZ());  // bottom cap
    ASSERT_TRUE(hit);
    EXPECT_DOUBLE_EQ(hit->t, 2);
    EXPECT_EQ(hit->normal, -Vec3d::UnitZ());
    EXPECT_FALSE(intersect(Cylinder{{3, 0, 1}, 0.5, 2}, o, x));
    EXPECT_FALSE(intersect(Quad{{2, 1, -1}, {0, 1, 0}, {0, 0, 2}}, o, x));  // beside the ray
    EXPECT_FALSE(intersect(Sphere{{-3, 0, 0}, 1}, o, x));                   // behind
}

TEST(Synth, GroundTruthViews) {
    CameraSettings s;
    s.width = s.height = 8;
    const auto rig = makeRig(parseRigSpec("icosphere:2:0.4"), s);
    const auto views = gtViews("default", rig, s);
    ASSERT_EQ(views.size(), 16u);
    EXPECT_EQ(views[0].name, "A_front");
    EXPECT_LT((views[1].axis() - Vec3d::UnitY()).norm(), 1e-12);  // A_left
    for (int i = 4; i < 16; ++i) {
        const double fraction = 0.25 * (1 + (i - 4) / 4);
        EXPECT_NEAR(views[i].C.norm(), fraction * 0.4, 1e-12) << views[i].name;
        EXPECT_NEAR(views[i].C.z(), 0.0, 1e-15);
        EXPECT_LT((views[i].axis() - Vec3d::UnitX()).norm(), 1e-12);
    }
    EXPECT_EQ(views[4].name, "ring25_az045");
    EXPECT_EQ(gtViews("centre", rig, s).size(), 4u);
    EXPECT_EQ(gtViews("none", rig, s).size(), 0u);
    EXPECT_EQ(gtViews("centre+icosphere:1:0.1", rig, s).size(), 16u);
    EXPECT_THROW((void)gtViews("centre+default", rig, s), Error);  // A_front twice
    EXPECT_THROW((void)gtViews("sideways", rig, s), Error);
    EXPECT_THROW((void)gtViews("missing.json", rig, s), Error);
    EXPECT_THROW((void)gtViews("facing", rig, s), Error);  // no focus

    const Vec3d focus(3, -0.2, 0);
    const auto with_focus = gtViews("default", rig, s, focus);
    ASSERT_EQ(with_focus.size(), 22u);
    EXPECT_EQ(with_focus[16].name, "F0_centre");
    EXPECT_EQ(with_focus[21].name, "F5_forward");
}

TEST(Synth, FacingViewsLookAtTheFocusWithTheRigsDetail) {
    CameraSettings s;
    s.width = s.height = 256, s.fov_deg = 110;
    const auto rig = makeRig(parseRigSpec("icosphere:2:0.4"), s);
    const Vec3d focus(3, -0.2, 0);
    const auto views = gtViews("facing", rig, s, focus);
    ASSERT_EQ(views.size(), 6u);
    // 2·fx·tan 30° with fx = 128 / tan 55°: 103.5 pixels wide, rounded to 103.
    const double fx = 128 / std::tan(radians(55));
    for (const Camera& v : views) {
        EXPECT_EQ(v.width, 103) << v.name;
        EXPECT_EQ(v.height, 69) << v.name;
        EXPECT_NEAR(v.fx, fx, 1e-9 * fx) << v.name;
        const auto at = v.project(focus);
        ASSERT_TRUE(at);
        EXPECT_LT((at->pixel - Vec2d(51.5, 34.5)).norm(), 1e-9) << v.name;
    }
    // Offsets in the centre view's frame: x right, y down, z along its axis.
    const Camera& centre = views[0];
    EXPECT_LT(centre.C.norm(), 1e-15);
    const std::pair<const char*, Vec3d> offsets[] = {{"F1_left", {-0.24, 0, 0}},
                                                     {"F2_right", {0.24, 0, 0}},
                                                     {"F3_up", {0, -0.24, 0}},
                                                     {"F4_down", {0, 0.24, 0}},
                                                     {"F5_forward", {0, 0, 0.24}}};
    for (int i = 1; i < 6; ++i) {
        EXPECT_EQ(views[i].name, offsets[i - 1].first);
        const Vec3d local = centre.R_wc.transpose() * (views[i].C - centre.C);
        EXPECT_LT((local - offsets[i - 1].second).norm(), 1e-12) << views[i].name;
    }
    // From equirectangular settings: their pixels per radian, W / 2π.
    s.projection = Projection::Equirectangular;
    s.width = 512, s.height = 256;
    const Camera from_erp = gtViews("facing", rig, s, focus)[0];
    EXPECT_EQ(from_erp.projection, Projection::Perspective);
    EXPECT_NEAR(from_erp.fx, 512 / (2 * kPi), 1e-9);
    EXPECT_EQ(from_erp.width, 94);
    // A focus inside the offsets has no facing views.
    EXPECT_THROW((void)gtViews("facing", rig, s, Vec3d(0.1, 0, 0)), Error);
}

TEST(Synth, SceneNames) {
    for (const std::string& name : sceneNames()) EXPECT_FALSE(makeScene(name).objects.empty());
    EXPECT_THROW((void)makeScene("kitchen"), Error);
}

TEST(Synth, WritesALightFieldThatLoadsBack) {
    const test::ScratchDir dir("synth-lf");
    CameraSettings s;
    s.width = s.height = 16;
    const auto rig = makeRig(parseRigSpec("icosphere:1:0.3"), s);
    const auto gt = gtViews("centre", rig, s);
    const SynthScene room = makeScene("room");
    const auto stats = writeSyntheticLightField(room, rig, gt, 2, dir.path());
    EXPECT_EQ(stats.rig.views, 12u);
    EXPECT_EQ(stats.gt.views, 4u);

    const LightField lf = loadLightField(dir.path());
    ASSERT_EQ(lf.views.size(), 12u);
    float lo = 1e9f, hi = 0;
    for (const View& v : lf.views) {
        EXPECT_EQ(v.invalid_depth, 0u);
        EXPECT_EQ(v.entry.color_file, v.camera().name + "_color.png");
        for (float z : v.depth.pixels) lo = std::min(lo, z), hi = std::max(hi, z);
    }
    EXPECT_DOUBLE_EQ(lf.views[0].camera().depth_near, lo);
    EXPECT_DOUBLE_EQ(lf.views[0].camera().depth_far, hi);
    EXPECT_DOUBLE_EQ(stats.rig.depth_near, lo);

    // Depth is stored exactly; colour to 8-bit sRGB precision.
    Image color, depth;
    renderView(room, lf.views[3].camera(), 2, color, depth);
    EXPECT_EQ(lf.views[3].depth.pixels, depth.pixels);
    const Image stored = srgbEncoded(lf.views[3].color), rendered = srgbEncoded(color);
    for (std::size_t i = 0; i < stored.pixels.size(); ++i) {
        ASSERT_NEAR(stored.pixels[i], rendered.pixels[i], 0.5 / 255 + 1e-6);
    }
    EXPECT_EQ(loadLightField(dir / "gt").views.size(), 4u);
}

TEST(Synth, WritesTruthLayersOnRequest) {
    const test::ScratchDir dir("synth-truth");
    const SynthScene scene = makeScene("mirror");
    const Camera cam = perspective(24, 16, 60, Vec3d::Zero(), *scene.focus);
    (void)writeSyntheticViews(scene, {cam}, 1, dir / "plain", "plain");
    EXPECT_FALSE(std::filesystem::exists(dir / "plain" / "view_mirror.png"));
    (void)writeSyntheticViews(scene, {cam}, 1, dir / "truth", "truth", true);
    Image virtual_depth, mask;
    renderMirrorTruth(scene, cam, virtual_depth, mask);
    EXPECT_EQ(readImageFile(dir / "truth" / "view_virtual_depth.exr").image.pixels,
              virtual_depth.pixels);
    EXPECT_EQ(readImageFile(dir / "truth" / "view_mirror.png").image.pixels, mask.pixels);
    double mirror = 0;
    for (float m : mask.pixels) mirror += m;
    EXPECT_GT(mirror, 0);
    EXPECT_LT(mirror, mask.pixels.size());
}

TEST(Synth, NothingVisibleIsAnError) {
    const test::ScratchDir dir("synth-empty");
    const auto cams = std::vector<Camera>{perspective(8, 8, 60, Vec3d::Zero(), -Vec3d::UnitX())};
    EXPECT_THROW((void)writeSyntheticViews(planeAt(2), cams, 1, dir.path(), "empty"), Error);
    EXPECT_FALSE(std::filesystem::exists(dir / "cameras.json"));
}

TEST(Synth, CameraNamesMustBeFileNames) {
    const test::ScratchDir dir("synth-names");
    for (const std::string name : {"../escape", "a/b", "..", ""}) {
        auto cam = perspective(8, 8, 60, Vec3d::Zero(), Vec3d::UnitX());
        cam.name = name;
        EXPECT_THROW((void)writeSyntheticViews(planeAt(2), {cam}, 1, dir / "lf", "names"), Error)
            << name;
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "escape_color.png"));
}

TEST(SynthCli, WritesRigAndGroundTruth) {
    const test::ScratchDir dir("synth-cli");
    const auto ok = test::runOdibr(
        "synth --scene plane --rig plane:2:2:0.1 --res 24x16 "
        "--samples 2 --gt centre --truth-layers --out " +
        (dir / "lf").string());
    ASSERT_EQ(ok.exit_code, 0) << ok.err;
    const LightField lf = loadLightField(dir / "lf");
    ASSERT_EQ(lf.views.size(), 4u);
    EXPECT_EQ(lf.views[0].color.width, 24);
    EXPECT_EQ(loadLightField(dir / "lf" / "gt").views.size(), 4u);
    EXPECT_TRUE(std::filesystem::exists(dir / "lf" / "gt" / "A_front_virtual_depth.exr"));
    EXPECT_TRUE(std::filesystem::exists(dir / "lf" / "gt" / "A_front_mirror.png"));
    EXPECT_FALSE(std::filesystem::exists(dir / "lf" / "v000_mirror.png"));  // gt views only

    const auto bad = test::runOdibr("synth --scene kitchen --rig icosphere:1:0.3 --res 8 --out " +
                                    (dir / "bad").string());
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.err.find("kitchen"), std::string::npos) << bad.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "bad"));
    const auto bad_rig = test::runOdibr("synth --scene room --rig icosphere:2 --res 8 --out " +
                                        (dir / "bad").string());
    EXPECT_EQ(bad_rig.exit_code, 2);
    EXPECT_NE(bad_rig.err.find("--rig"), std::string::npos) << bad_rig.err;
}

}  // namespace
}  // namespace odibr
