// The view-dependent step of the pipeline: which inputs get a parallax layer, from a folder
// the user names, the cache, or screening and analysis, with the analysis cached for the next
// render.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iomanip>
#include <sstream>

#include "odibr/error.h"
#include "odibr/render.h"

namespace odibr {

namespace fs = std::filesystem;

namespace {

// Bump when the analysis changes what it finds, so that old cache entries are not reused.
constexpr std::uint64_t kAnalysisVersion = 2;

// FNV-1a over 64-bit words: a content key, not a cryptographic hash.
class ContentHash {
  public:
    void add(const void* data, std::size_t bytes) {
        if (bytes == 0) return mix(0);
        const auto* p = static_cast<const unsigned char*>(data);
        std::size_t i = 0;
        for (; i + 8 <= bytes; i += 8) {
            std::uint64_t word;
            std::memcpy(&word, p + i, 8);
            mix(word);
        }
        std::uint64_t tail = 0;
        if (bytes > i) std::memcpy(&tail, p + i, bytes - i);
        mix(tail ^ (std::uint64_t(bytes) << 56));
    }
    void add(double v) { add(&v, sizeof v); }
    void add(const std::string& s) { add(s.data(), s.size()); }
    void add(const Image& image) {
        add(double(image.width)), add(double(image.height)), add(double(image.channels));
        add(image.pixels.data(), image.pixels.size() * sizeof(float));
    }
    [[nodiscard]] std::string hex() const {
        std::ostringstream out;
        out << std::hex << std::setw(16) << std::setfill('0') << m_state;
        return out.str();
    }

  private:
    void mix(std::uint64_t word) {
        m_state ^= word;
        m_state *= 0x100000001b3ULL;
    }
    std::uint64_t m_state = 0xcbf29ce484222325ULL;
};

// The key of an analysis: the inputs' cameras and pixels and the analysis settings.
std::string analysisKey(const LightField& lf, const AnalysisSettings& s) {
    ContentHash h;
    h.add(double(kAnalysisVersion));
    for (double v : {double(s.neighbours), s.max_axis_angle_deg, double(s.depth_steps),
                     s.near_factor, s.min_texture, s.max_best_cost, s.min_cost_gain,
                     s.min_depth_ratio, s.max_outlier, s.min_region_px, s.grow_px, s.shrink_px})
        h.add(v);
    for (const View& v : lf.views) {
        const Camera& c = v.camera();
        h.add(c.name);
        h.add(double(int(c.projection))), h.add(double(c.width)), h.add(double(c.height));
        for (double x : {c.fx, c.fy, c.cx, c.cy, c.hor_min_deg, c.hor_max_deg, c.ver_min_deg,
                         c.ver_max_deg, c.depth_near, c.depth_far, c.distortion.k1, c.distortion.k2,
                         c.distortion.p1, c.distortion.p2, c.distortion.k3})
            h.add(x);
        h.add(c.R_wc.data(), 9 * sizeof(double));
        h.add(c.C.data(), 3 * sizeof(double));
        h.add(v.color);
        h.add(v.depth);
    }
    return h.hex();
}

// How many nearest cameras count as a camera's neighbourhood in screening.
constexpr int kScreeningNeighbourhood = 4;

std::vector<int> nearestCameras(const std::vector<Camera>& cameras, int camera, int count) {
    std::vector<std::pair<double, int>> by_distance;
    for (int i = 0; i < int(cameras.size()); ++i) {
        if (i != camera) by_distance.emplace_back((cameras[i].C - cameras[camera].C).norm(), i);
    }
    std::sort(by_distance.begin(), by_distance.end());
    std::vector<int> out;
    for (int i = 0; i < count && i < int(by_distance.size()); ++i)
        out.push_back(by_distance[i].second);
    return out;
}

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::vector<double> flaggedShares(const std::vector<ParallaxLayer>& layers) {
    std::vector<double> shares;
    for (const ParallaxLayer& l : layers) {
        shares.push_back(l.empty() ? 0.0 : double(l.flaggedPixels()) / double(l.flag.pixelCount()));
    }
    return shares;
}

}  // namespace

fs::path defaultLayerCache() {
    if (const char* dir = std::getenv("ODIBR_CACHE_DIR"); dir && *dir) return dir;
    if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
        return fs::path(xdg) / "odibr";
    if (const char* home = std::getenv("HOME"); home && *home)
        return fs::path(home) / ".cache" / "odibr";
    return {};
}

std::vector<ParallaxLayer> parallaxLayersFor(const LightField& light_field,
                                             const RenderOptions& options,
                                             ViewDependentReport* report) {
    ViewDependentReport local;
    ViewDependentReport& r = report ? *report : local;
    r = ViewDependentReport{};
    r.mode = options.view_dependent;
    std::vector<ParallaxLayer> layers(light_field.views.size());
    if (!options.layers.empty()) {
        layers = readParallaxLayers(options.layers, light_field);
        r.source = "layers";
        r.flagged = flaggedShares(layers);
        return layers;
    }
    if (options.view_dependent == ViewDependent::Off) {
        r.source = "off";
        r.flagged.assign(light_field.views.size(), 0.0);
        return layers;
    }
    const fs::path cache_root = !options.cache_layers         ? fs::path()
                                : options.layer_cache.empty() ? defaultLayerCache()
                                                              : options.layer_cache;
    fs::path entry;
    if (!cache_root.empty()) {
        entry = cache_root / ("layers-" + analysisKey(light_field, options.analysis) +
                              (options.view_dependent == ViewDependent::On ? "-all" : "-screened"));
        if (fs::exists(entry / "layers.json")) {
            try {
                layers = readParallaxLayers(entry, light_field);
                r.source = "cache";
                r.flagged = flaggedShares(layers);
                return layers;
            } catch (const Error&) {
                // A damaged entry is analysed again and rewritten.
            }
        }
    }

    std::vector<int> cameras;
    if (options.view_dependent == ViewDependent::Auto) {
        const auto start = std::chrono::steady_clock::now();
        const std::vector<double> shares = screenViews(light_field, options.analysis);
        // A camera beside one that screening flags is analysed on weaker evidence: a mirror
        // one camera sees, its neighbours mostly see too.
        const std::vector<Camera> all = light_field.cameras();
        for (std::size_t c = 0; c < shares.size(); ++c) {
            r.screened.push_back(int(c));
            bool beside_flagged = false;
            for (int n : nearestCameras(all, int(c), kScreeningNeighbourhood)) {
                beside_flagged = beside_flagged || shares[n] >= kScreeningThreshold;
            }
            if (shares[c] >= kScreeningThreshold ||
                (beside_flagged && shares[c] >= kScreeningThreshold / 4))
                cameras.push_back(int(c));
        }
        r.screening_seconds = secondsSince(start);
    } else {
        for (std::size_t c = 0; c < light_field.views.size(); ++c) cameras.push_back(int(c));
    }
    if (!cameras.empty()) {
        const auto start = std::chrono::steady_clock::now();
        layers = analyzeViews(light_field, cameras, options.analysis);
        r.analysis_seconds = secondsSince(start);
    }
    r.analysed = cameras;
    r.source = "analysis";
    r.flagged = flaggedShares(layers);
    if (!entry.empty()) {
        try {
            writeParallaxLayers(entry, light_field, layers);
        } catch (const std::exception&) {
            // A cache that cannot be written only costs the next render the analysis again.
        }
    }
    return layers;
}

}  // namespace odibr
