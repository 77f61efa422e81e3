#include "odibr/disk_window.h"

namespace odibr {

std::optional<Falloff> falloffFromName(const std::string& name) {
    if (name == "gaussian") return Falloff::Gaussian;
    if (name == "linear") return Falloff::Linear;
    return std::nullopt;
}

const char* falloffName(Falloff falloff) {
    return falloff == Falloff::Gaussian ? "gaussian" : "linear";
}

}  // namespace odibr
