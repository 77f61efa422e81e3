// The rig spec text form (grammar in rig.h): parsing with errors that name the part at fault,
// and the canonical text of a spec.

#include <charconv>
#include <cmath>
#include <cstdint>
#include <sstream>

#include "odibr/error.h"
#include "odibr/rig.h"

namespace odibr {
namespace {

// More cameras than this is a typo, not a rig.
constexpr std::int64_t kMaxRigCameras = 1000000;

class SpecReader {
  public:
    SpecReader(std::string text, std::string field)
        : m_text(std::move(text)), m_field(std::move(field)) {
        std::stringstream in(m_text);
        std::string part;
        while (std::getline(in, part, ':')) m_parts.push_back(part);
        if (!m_text.empty() && m_text.back() == ':') m_parts.emplace_back();
    }

    [[nodiscard]] const std::vector<std::string>& parts() const { return m_parts; }
    void setUsage(std::string usage) { m_usage = std::move(usage); }

    [[nodiscard]] Error error(const std::string& reason) const {
        std::string text = reason;
        if (!m_usage.empty()) text += " (expected " + m_usage + ")";
        return Error("", m_field, m_text, text);
    }

    [[nodiscard]] int integer(std::size_t index, const char* name, int lo, int hi) const {
        const std::string& s = m_parts[index];
        int value = 0;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
        if (s.empty() || ec != std::errc() || end != s.data() + s.size()) {
            throw error(std::string(name) + " '" + s + "' is not an integer");
        }
        if (value < lo || value > hi) {
            throw error(std::string(name) + " " + s + " is outside [" + std::to_string(lo) + ", " +
                        std::to_string(hi) + "]");
        }
        return value;
    }

    // A finite number of metres, > 0 (or ≥ 0 where zero means "off").
    [[nodiscard]] double length(const std::string& s, const char* name, bool zero_allowed) const {
        double value = 0;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
        if (s.empty() || ec != std::errc() || end != s.data() + s.size() || !std::isfinite(value)) {
            throw error(std::string(name) + " '" + s + "' is not a number");
        }
        if (value < 0 || (value == 0 && !zero_allowed)) {
            throw error(std::string(name) + " " + s + " must be " +
                        (zero_allowed ? ">= 0" : "> 0") + " metres");
        }
        return value;
    }

  private:
    std::string m_text, m_field, m_usage;
    std::vector<std::string> m_parts;
};

struct Options {
    Facing facing = Facing::Outward;
    PlanePattern pattern = PlanePattern::Grid;
    double curve = 0, round = 0;
};

// Options after the positional values; `type` decides which are allowed.
Options readOptions(const SpecReader& r, std::size_t first, const std::string& type) {
    Options o;
    for (std::size_t i = first; i < r.parts().size(); ++i) {
        const std::string& part = r.parts()[i];
        if (part == "out" || part == "in") {
            o.facing = part == "out" ? Facing::Outward : Facing::Inward;
        } else if (type == "plane" && (part == "grid" || part == "hex")) {
            o.pattern = part == "grid" ? PlanePattern::Grid : PlanePattern::Hexagonal;
        } else if (type == "plane" && part.rfind("curve=", 0) == 0) {
            o.curve = r.length(part.substr(6), "curve", true);
        } else if (type == "cube" && part.rfind("round=", 0) == 0) {
            o.round = r.length(part.substr(6), "round", true);
        } else {
            throw r.error("unknown option '" + part + "' for " + type);
        }
    }
    return o;
}

void requireParts(const SpecReader& r, std::size_t count) {
    if (r.parts().size() < count) throw r.error("too few values");
}

void checkCount(const SpecReader& r, std::int64_t cameras) {
    if (cameras > kMaxRigCameras) {
        throw r.error(std::to_string(cameras) + " cameras is more than the " +
                      std::to_string(kMaxRigCameras) + " a rig may have");
    }
}

std::string number(double value) {
    char text[64];
    const auto result = std::to_chars(text, text + sizeof text, value);  // shortest round trip
    return std::string(text, result.ptr);
}

std::string facingText(Facing facing) {
    return facing == Facing::Inward ? ":in" : "";
}

}  // namespace

RigSpec parseRigSpec(const std::string& text, const std::string& field) {
    SpecReader r(text, field);
    const std::string type = r.parts().empty() ? "" : r.parts()[0];
    if (type == "icosphere") {
        r.setUsage("icosphere:SUBDIV:RADIUS[:in|out]");
        requireParts(r, 3);
        IcosphereRig rig;
        rig.subdivisions = r.integer(1, "SUBDIV", 1, 9);  // 9 levels: 655362 cameras
        rig.radius = r.length(r.parts()[2], "RADIUS", false);
        rig.facing = readOptions(r, 3, type).facing;
        return rig;
    }
    if (type == "uvsphere") {
        r.setUsage("uvsphere:RINGS:SEGMENTS:RADIUS[:in|out]");
        requireParts(r, 4);
        UvSphereRig rig;
        rig.rings = r.integer(1, "RINGS", 2, 100000);
        rig.segments = r.integer(2, "SEGMENTS", 3, 100000);
        checkCount(r, std::int64_t(rig.rings) * rig.segments);
        rig.radius = r.length(r.parts()[3], "RADIUS", false);
        rig.facing = readOptions(r, 4, type).facing;
        return rig;
    }
    if (type == "plane") {
        r.setUsage("plane:NX:NY:SPACING[:grid|hex][:curve=R][:in|out]");
        requireParts(r, 4);
        PlaneRig rig;
        rig.nx = r.integer(1, "NX", 1, 1000000);
        rig.ny = r.integer(2, "NY", 1, 1000000);
        checkCount(r, std::int64_t(rig.nx) * rig.ny);
        rig.spacing = r.length(r.parts()[3], "SPACING", false);
        const Options o = readOptions(r, 4, type);
        rig.pattern = o.pattern;
        rig.curvature_radius = o.curve;
        rig.facing = o.facing;
        return rig;
    }
    if (type == "cube") {
        r.setUsage("cube:N:SIZE[:round=R][:in|out]");
        requireParts(r, 3);
        CubeRig rig;
        rig.n = r.integer(1, "N", 1, 400);  // 6·400² = 960000 cameras
        rig.size = r.length(r.parts()[2], "SIZE", false);
        const Options o = readOptions(r, 3, type);
        if (o.round > rig.size / 2) throw r.error("round must be at most SIZE/2");
        rig.rounding = o.round;
        rig.facing = o.facing;
        return rig;
    }
    r.setUsage("icosphere:..., uvsphere:..., plane:... or cube:...");
    throw r.error("unknown rig type '" + type + "'");
}

std::string rigSpecText(const RigSpec& spec) {
    struct Text {
        std::string operator()(const IcosphereRig& r) const {
            return "icosphere:" + std::to_string(r.subdivisions) + ":" + number(r.radius) +
                   facingText(r.facing);
        }
        std::string operator()(const UvSphereRig& r) const {
            return "uvsphere:" + std::to_string(r.rings) + ":" + std::to_string(r.segments) + ":" +
                   number(r.radius) + facingText(r.facing);
        }
        std::string operator()(const PlaneRig& r) const {
            std::string text = "plane:" + std::to_string(r.nx) + ":" + std::to_string(r.ny) + ":" +
                               number(r.spacing);
            if (r.pattern == PlanePattern::Hexagonal) text += ":hex";
            if (r.curvature_radius > 0) text += ":curve=" + number(r.curvature_radius);
            return text + facingText(r.facing);
        }
        std::string operator()(const CubeRig& r) const {
            std::string text = "cube:" + std::to_string(r.n) + ":" + number(r.size);
            if (r.rounding > 0) text += ":round=" + number(r.rounding);
            return text + facingText(r.facing);
        }
    };
    return std::visit(Text{}, spec);
}

}  // namespace odibr
