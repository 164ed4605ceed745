#include "tools/host/broad_reference.hpp"

#include <map>

#include "tools/host/broad.hpp"

namespace emu::host {

std::optional<BroadReference> broad_reference(const std::string& trial) {
    // data/broad/README.md, "Reference figures".
    static const std::map<std::string, BroadReference> by_number = {
        {"03", {0.420, 0.672}}, {"07", {1.023, 31.0}},  {"09", {0.874, 31.7}}, {"10", {0.299, 0.292}},
        {"12", {0.254, 0.247}}, {"15", {0.470, 3.61}}, {"25", {0.382, 0.412}}, {"27", {0.370, 0.766}}};
    for (const auto& name : broad_trials()) {
        const std::string number = name.substr(0, name.find('_'));
        if (trial == name || trial == number) return by_number.at(number);
    }
    return std::nullopt;
}

}  // namespace emu::host
