// A number for the JSON outputs: NaN (not measured) and infinities are not JSON, so they are
// written as null. One helper for every report (decode, pipeline, scores).
#pragma once

#include <cmath>

#include <nlohmann/json.hpp>

namespace emu::host {

inline nlohmann::ordered_json number_or_null(double v) {
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

}  // namespace emu::host
