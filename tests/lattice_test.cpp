// Covering lattices: the k-coverage guarantee up to the volume's surface, camera counts against
// the lattice density, covering radii, volumes and the k-d tree.

#include <gtest/gtest.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "lattice/periodic_set.h"
#include "odibr/camera_json.h"
#include "odibr/error.h"
#include "odibr/kd_tree.h"
#include "odibr/lattice.h"
#include "test_support.h"

namespace odibr {
namespace {

constexpr LatticeType kLattices[] = {LatticeType::Bcc, LatticeType::Fcc, LatticeType::Hcp,
                                     LatticeType::Hex2d};

Vec3d uniform(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(0, 1);
    const double a = u(rng), b = u(rng), c = u(rng);
    return {a, b, c};
}

// The largest distance to the k-th nearest camera over `count` random points of the volume,
// `count` / 10 random points of its surface, and (boxes) its corners and edges.
double worstKthDistance(const Volume& volume, const std::vector<Vec3d>& cameras, int k,
                        std::size_t count, std::uint64_t seed) {
    const KdTree tree(cameras);
    const double interior = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, count, 4096), 0.0,
        [&](const tbb::blocked_range<std::size_t>& range, double worst) {
            std::mt19937_64 rng(seed + range.begin());
            for (std::size_t i = range.begin(); i < range.end(); ++i) {
                const Vec3d u = uniform(rng);
                worst = std::max(worst, tree.kthDistance(volume.pointAt(u), k));
                if (i % 10 == 0)
                    worst = std::max(worst, tree.kthDistance(volume.surfacePointAt(u), k));
            }
            return worst;
        },
        [](double a, double b) { return std::max(a, b); });
    double worst = interior;
    if (volume.shape == Volume::Shape::Box) {
        const Vec3d h = volume.extent / 2;
        for (int c = 0; c < 8; ++c) {
            for (int axis = 0; axis < 3; ++axis) {
                for (int s = 0; s <= 100; ++s) {
                    Vec3d p((c & 1) ? h.x() : -h.x(), (c & 2) ? h.y() : -h.y(),
                            (c & 4) ? h.z() : -h.z());
                    p[axis] = -h[axis] + 2 * h[axis] * s / 100.0;
                    worst = std::max(worst, tree.kthDistance(volume.centre + p, k));
                }
            }
        }
    }
    return worst;
}

struct Case {
    std::string volume;
    double max_dist;
    int k;
};

void expectCovers(LatticeType lattice, const Case& c, std::size_t samples) {
    const Volume volume = parseVolume(c.volume, Vec3d(0.3, -1.2, 1.7));
    const Covering covering = coverVolume(volume, {lattice, c.max_dist, c.k});
    ASSERT_GE(covering.points.size(), std::size_t(c.k));
    const std::string label = std::string(latticeName(lattice)) + " " + c.volume +
                              " k=" + std::to_string(c.k) + " (" + covering.arrangement + ", " +
                              std::to_string(covering.points.size()) + " cameras)";
    const double worst = worstKthDistance(volume, covering.points, c.k, samples, 12345);
    EXPECT_LE(worst, c.max_dist + 1e-9) << label;
    EXPECT_GT(worst, 0.5 * c.max_dist) << label << ": far denser than needed";
    // Cameras are moved onto the surface unless two would meet there, which only unions of
    // shifted copies (k > 1) run into.
    for (const Vec3d& p : covering.points) {
        ASSERT_LE(volume.distance(p), c.k == 1 ? 1e-9 : c.max_dist) << label;
    }
}

TEST(Covering, EveryPointOfTheVolumeHasKCamerasWithinMaxDist) {
    // A cube, a thin slab, an elongated box, a ball and a flat and a tall cylinder.
    const std::vector<Case> k1 = {{"box:1,1,1", 0.12, 1},         {"box:1.6,1.1,0.07", 0.06, 1},
                                  {"box:0.35,1.3,0.55", 0.07, 1}, {"sphere:0.5", 0.09, 1},
                                  {"cylinder:0.6,0.15", 0.07, 1}, {"cylinder:0.12,1.2", 0.05, 1}};
    const std::vector<Case> k3 = {{"box:0.35,1.3,0.55", 0.12, 3}, {"box:1.6,1.1,0.07", 0.1, 3}};
    // 10^6 points of every volume for every lattice, and 10^5 of its surface.
    for (const LatticeType lattice : kLattices) {
        for (const Case& c : k1) expectCovers(lattice, c, 1000000);
        for (const Case& c : k3) expectCovers(lattice, c, 1000000);
    }
}

TEST(Covering, KCoverageHoldsForEveryK) {
    for (const LatticeType lattice : kLattices) {
        for (int k = 1; k <= 4; ++k) expectCovers(lattice, {"box:0.5,0.4,0.3", 0.1, k}, 100000);
    }
}

TEST(Covering, CountIsTheDensityTimesTheVolumeBesidesTheBoundary) {
    for (const LatticeType lattice : kLattices) {
        const Covering probe = coverVolume(parseVolume("box:1,1,1"), {lattice, 1.0, 1});
        const double edge = 50 * probe.spacing;  // 50 nearest-neighbour spacings wide
        Volume cube;
        cube.extent = Vec3d::Constant(edge);
        const Covering covering = coverVolume(cube, {lattice, 1.0, 1});
        const double expected = covering.density * cube.measure();
        EXPECT_GE(double(covering.points.size()), expected) << latticeName(lattice);
        EXPECT_LE(double(covering.points.size()), 1.1 * expected) << latticeName(lattice);
    }
}

TEST(Covering, DissertationCubeCounts) {
    // 1 m³ with max_dist 5 cm: bcc needs 2795 cameras per m³, fcc 4000.
    const Volume cube = parseVolume("box:1,1,1");
    const Covering bcc = coverVolume(cube, {LatticeType::Bcc, 0.05, 1});
    const Covering fcc = coverVolume(cube, {LatticeType::Fcc, 0.05, 1});
    EXPECT_NEAR(bcc.density, 2795.1, 1.0);
    EXPECT_NEAR(fcc.density, 4000.0, 1.0);
    EXPECT_LT(bcc.points.size(), fcc.points.size());
    EXPECT_EQ(bcc.points.size(), 3456u);
    EXPECT_EQ(fcc.points.size(), 5324u);
}

TEST(Covering, ThinVolumesGetOneHexagonalLayer) {
    const Volume slab = parseVolume("box:2,1,0.02");
    const Covering c = coverVolume(slab, {LatticeType::Hex2d, 0.05, 1});
    for (const Vec3d& p : c.points) EXPECT_NEAR(p.z(), 0.0, 1e-12);
    EXPECT_NE(c.arrangement.find("1 layer"), std::string::npos) << c.arrangement;
    // The layers run across the thinnest side, whichever axis that is.
    const Covering x = coverVolume(parseVolume("box:0.02,2,1"), {LatticeType::Hex2d, 0.05, 1});
    EXPECT_NE(x.arrangement.find("across X"), std::string::npos) << x.arrangement;
}

TEST(Covering, IsDeterministicAndOrdered) {
    const Volume v = parseVolume("sphere:0.4");
    const Covering a = coverVolume(v, {LatticeType::Bcc, 0.1, 2});
    const Covering b = coverVolume(v, {LatticeType::Bcc, 0.1, 2});
    ASSERT_EQ(a.points.size(), b.points.size());
    for (std::size_t i = 0; i < a.points.size(); ++i) ASSERT_EQ(a.points[i], b.points[i]);
    for (std::size_t i = 1; i < a.points.size(); ++i)
        ASSERT_LE(a.points[i - 1].z(), a.points[i].z());
}

TEST(Covering, RejectsBadSettings) {
    const Volume v = parseVolume("box:1,1,1");
    EXPECT_THROW((void)coverVolume(v, {LatticeType::Bcc, 0.0, 1}), Error);
    EXPECT_THROW((void)coverVolume(v, {LatticeType::Bcc, -1.0, 1}), Error);
    EXPECT_THROW((void)coverVolume(v, {LatticeType::Bcc, 0.1, 0}), Error);
    EXPECT_THROW((void)coverVolume(v, {LatticeType::Bcc, 0.1, kMaxCoverage + 1}), Error);
    EXPECT_THROW((void)coverVolume(v, {LatticeType::Bcc, 1e-5, 1}), Error);  // too many cameras
    EXPECT_THROW((void)parseLattice("cubic"), Error);
}

TEST(CoveringRadius, MatchesTheKnownValues) {
    // bcc √5/4 and fcc 1/2 of the cubic cell edge; hcp 1/√2 and hex2d 1/√3 of the spacing.
    const struct {
        LatticeType type;
        double radius;
    } known[] = {{LatticeType::Bcc, std::sqrt(5.0) / 4},
                 {LatticeType::Fcc, 0.5},
                 {LatticeType::Hcp, std::sqrt(0.5)},
                 {LatticeType::Hex2d, 1 / std::sqrt(3.0)}};
    for (const auto& [type, radius] : known) {
        const double bound = coveringRadius(unitSet(type), 1, 1e-9);
        EXPECT_GE(bound, radius - 1e-12) << latticeName(type);
        EXPECT_LE(bound, radius + 1e-8) << latticeName(type);
    }
    // The 2nd nearest point of bcc is never farther than the nearest neighbour distance.
    EXPECT_NEAR(coveringRadius(unitSet(LatticeType::Bcc), 2, 1e-9), std::sqrt(3.0) / 2, 1e-8);
}

TEST(Volume, ParsesAndPrintsSpecs) {
    const Volume box = parseVolume("box:1,2,0.5", Vec3d(1, 2, 3));
    EXPECT_EQ(box.shape, Volume::Shape::Box);
    EXPECT_EQ(box.extent, Vec3d(1, 2, 0.5));
    EXPECT_EQ(volumeSpecText(box), "box:1,2,0.5");
    EXPECT_EQ(volumeSpecText(parseVolume("sphere:0.3")), "sphere:0.3");
    EXPECT_EQ(volumeSpecText(parseVolume("cylinder:0.5,1.5")), "cylinder:0.5,1.5");
    EXPECT_NEAR(parseVolume("cylinder:1,2").measure(), 2 * kPi, 1e-12);
    for (const char* bad : {"box:1,1", "box:1,1,0", "sphere:-1", "cone:1", "sphere:x", "box:1,,1",
                            "", "sphere:1e999", "sphere:nan"}) {
        try {
            (void)parseVolume(bad);
            ADD_FAILURE() << bad;
        } catch (const Error& e) {
            EXPECT_EQ(e.field(), "--volume");
            EXPECT_EQ(e.value(), bad);
        }
    }
}

TEST(Volume, SamplesStayInsideAndOnTheSurface) {
    std::mt19937_64 rng(7);
    for (const char* spec : {"box:1,2,0.5", "sphere:0.7", "cylinder:0.4,1.1"}) {
        const Volume v = parseVolume(spec, Vec3d(-1, 0.5, 2));
        for (int i = 0; i < 2000; ++i) {
            const Vec3d u = uniform(rng);
            EXPECT_LE(v.distance(v.pointAt(u)), 1e-12) << spec;
            const Vec3d s = v.surfacePointAt(u);
            EXPECT_LE(v.distance(s), 1e-12) << spec;
            // On the surface: a step outward along the way from the centre leaves the volume.
            EXPECT_GT(v.distance(s + 1e-6 * (s - v.centre).normalized()), 0.0) << spec;
        }
    }
}

TEST(KdTree, AgreesWithBruteForce) {
    std::mt19937_64 rng(3);
    std::vector<Vec3d> points;
    for (int i = 0; i < 3000; ++i) points.push_back(uniform(rng));
    // Duplicates and points on a grid make ties, which must resolve by index.
    for (int i = 0; i < 50; ++i) points.push_back(points[std::size_t(i) * 7]);
    for (int i = 0; i < 64; ++i) points.push_back(Vec3d(i % 4, i / 4 % 4, i / 16) * 0.25);
    const KdTree tree(points);
    for (int q = 0; q < 500; ++q) {
        const Vec3d query = q % 5 == 0 ? Vec3d(0.25, 0.5, 0.25) : uniform(rng);
        for (const int k : {1, 3, 8}) {
            std::vector<KdTree::Neighbour> brute;
            for (int i = 0; i < int(points.size()); ++i)
                brute.push_back({i, (points[i] - query).norm()});
            std::sort(brute.begin(), brute.end(), [](const auto& a, const auto& b) {
                return a.distance != b.distance ? a.distance < b.distance : a.index < b.index;
            });
            const auto found = tree.nearest(query, k);
            ASSERT_EQ(found.size(), std::size_t(k));
            for (int j = 0; j < k; ++j) {
                EXPECT_EQ(found[j].index, brute[j].index);
                EXPECT_DOUBLE_EQ(found[j].distance, brute[j].distance);
            }
        }
    }
    EXPECT_TRUE(
        std::isinf(KdTree(std::vector<Vec3d>{Vec3d::Zero()}).kthDistance(Vec3d::Ones(), 2)));
}

TEST(LatticeCli, PrintsCountAndStorageAndWritesCameras) {
    const test::ScratchDir dir("lattice");
    const auto r =
        test::runOdibr("lattice --lattice bcc --volume box:1,1,1 --max-dist 0.05 --out " +
                       (dir / "cameras.json").string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("3456 extension cameras"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("estimated storage 50.7 GB"), std::string::npos) << r.out;
    const CameraList list = readCameraList(dir / "cameras.json");
    EXPECT_EQ(list.cameras.size(), 3456u);
    EXPECT_EQ(list.cameras.front().camera.projection, Projection::Equirectangular);

    const auto cube = test::runOdibr(
        "lattice --volume sphere:0.2 --max-dist 0.1 --projection cubemap "
        "--res 256 --center 1,2,3 --out " +
        (dir / "cube.json").string());
    ASSERT_EQ(cube.exit_code, 0) << cube.err;
    const CameraList faces = readCameraList(dir / "cube.json");
    ASSERT_EQ(faces.cameras.size() % 6, 0u);
    EXPECT_EQ(faces.cameras[0].camera.name, "e0000_px");
    EXPECT_EQ(faces.cameras[5].camera.name, "e0000_nz");
    EXPECT_NEAR(faces.cameras[0].camera.fx, 128.0, 1e-9);  // 90° faces
    EXPECT_LE((faces.cameras[0].camera.C - Vec3d(1, 2, 3)).norm(), 0.2 + 1e-9);
}

TEST(LatticeCli, BadInputIsOneLineAndExitTwo) {
    const test::ScratchDir dir("lattice-bad");
    const std::string out = (dir / "cameras.json").string();
    for (const char* args :
         {"--volume box:1,1 --max-dist 0.1", "--volume box:1,1,1 --max-dist 0",
          "--volume box:1,1,1 --max-dist 0.1 --lattice sc",
          "--volume box:1,1,1 --max-dist 0.1 --k 9",
          "--volume box:1,1,1 --max-dist 0.1 --projection fisheye",
          "--volume box:1,1,1 --max-dist 0.1 --projection cubemap --res 64x32"}) {
        const auto r = test::runOdibr(std::string("lattice ") + args + " --out " + out);
        EXPECT_EQ(r.exit_code, 2) << args;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(std::filesystem::exists(out)) << args;
    }
}

}  // namespace
}  // namespace odibr
