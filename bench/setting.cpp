#include "setting.h"

#include <cstdio>
#include <optional>

#include "odibr/error.h"
#include "options.h"

namespace odibr::bench {

using cli::parseFalloff;
using cli::parseRounding;

namespace {

double parsePositive(const std::string& text, const std::string& field, const std::string& whole) {
    const std::optional<double> value = cli::positiveNumber(text);
    if (!value) throw Error("", field, whole, "'" + text + "' is not a positive number");
    return *value;
}

std::string shortNumber(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
}

}  // namespace

std::string Setting::radiusText() const {
    if (radius_factor > 0) return shortNumber(radius_factor) + "x";
    if (radius_metres > 0) return shortNumber(radius_metres);
    return "auto";
}

std::string Setting::text() const {
    std::string t = method + ":" + falloffName(falloff) + ":" + radiusText();
    if (isRay()) {
        if (edge_samples != 3) t += ":edge=" + std::to_string(edge_samples);
        if (edge_subdivision != 2) t += ":sub=" + std::to_string(edge_subdivision);
        if (exact) t += ":exact";
    } else {
        t += std::string(":") + roundingName(rounding);
    }
    if (inputs > 0) t += ":inputs=" + std::to_string(inputs);
    return t;
}

Setting parseSetting(const std::string& text) {
    const std::vector<std::string> parts = cli::splitList(text, ':');
    if (parts.empty() || (parts[0] != "ray" && parts[0] != "warp")) {
        throw Error("", "setting", text, "expected ray or warp first");
    }
    Setting s;
    s.method = parts[0];
    if (parts.size() > 1) s.falloff = parseFalloff(parts[1]);
    if (parts.size() > 2 && parts[2] != "auto") {
        const std::string& r = parts[2];
        if (!r.empty() && r.back() == 'x') {
            s.radius_factor = parsePositive(r.substr(0, r.size() - 1), "setting radius", text);
        } else {
            s.radius_metres = parsePositive(r, "setting radius", text);
        }
    }
    for (std::size_t k = 3; k < parts.size(); ++k) {
        const std::string& o = parts[k];
        if (o == "nearest" || o == "four" || o == "hybrid") {
            s.rounding = parseRounding(o);
        } else if (o.rfind("edge=", 0) == 0) {
            s.edge_samples = int(parsePositive(o.substr(5), "setting edge", text));
        } else if (o.rfind("sub=", 0) == 0) {
            s.edge_subdivision = int(parsePositive(o.substr(4), "setting sub", text));
        } else if (o == "exact") {
            s.exact = true;
        } else if (o.rfind("inputs=", 0) == 0) {
            s.inputs = std::size_t(parsePositive(o.substr(7), "setting inputs", text));
        } else {
            throw Error("", "setting", text, "unknown option '" + o + "'");
        }
    }
    return s;
}

RadiusChoice resolveRadius(const Setting& setting, const std::vector<Camera>& inputs,
                           const std::vector<Camera>& views) {
    if (setting.autoRadius()) return chooseAutoRadius(inputs, views, setting.falloff);
    RadiusChoice choice;
    choice.spacing = medianNeighbourSpacing(inputs);
    choice.base = baseRadiusFactor(setting.falloff) * choice.spacing;
    choice.radius =
        setting.radius_factor > 0 ? setting.radius_factor * choice.spacing : setting.radius_metres;
    return choice;
}

RenderOptions renderOptionsOf(const Setting& setting, double radius, std::size_t max_memory_bytes) {
    RenderOptions options;
    options.method = setting.isRay() ? Method::Ray : Method::Warp;
    options.blend.window.falloff = setting.falloff;
    options.blend.window.radius = radius;
    options.edge_samples_per_axis = setting.edge_samples;
    options.edge_subdivision = setting.edge_subdivision;
    options.exact = setting.exact;
    options.rounding = setting.rounding;
    options.max_memory_bytes = max_memory_bytes;
    return options;
}

}  // namespace odibr::bench
