#pragma once
// A setting's run as odibr_render_bench writes it: setting, radius, timings, figures and
// every view.

#include <nlohmann/json.hpp>

#include "setting_run.h"

namespace odibr::bench {

[[nodiscard]] nlohmann::json toJson(const SettingRun& run);

}  // namespace odibr::bench
