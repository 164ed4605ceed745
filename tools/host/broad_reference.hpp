// The reference figures of the eight shipped BROAD trials: the VQF orientation filter (Laidig
// and Seel 2023, 6D, default parameters), inclination RMSE in degrees, as data/broad/README.md
// ("Reference figures") gives them, in both conditions (the recording as it is, and as the
// device would record it: device_like at 100 Hz). `emu tune` measures its loss against them.
#pragma once

#include <optional>
#include <string>

namespace emu::host {

struct BroadReference {
    double recorded_deg;  // the recording as it is
    double device_deg;    // device_like(imu, 100 Hz)
};

// By a shipped trial's name (broad_trials()) or its number ("03"); none for any other trial.
std::optional<BroadReference> broad_reference(const std::string& trial);

}  // namespace emu::host
