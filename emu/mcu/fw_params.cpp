#include "fw_params.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "emu_host_api.h"
#include "firmware_module.hpp"

namespace emu::mcu {

namespace {

// Values as a scenario writes them ("12.5", not "12.500000").
std::string number(double v) { return fmt::format("{:g}", v); }

bool whole(double v) { return std::isfinite(v) && v == std::floor(v); }

// Choices are compared as written in the firmware's table (a double literal), with room for a
// value that went through a decimal text and back.
bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); }

}  // namespace

const char* FwParam::kind_name() const {
    switch (kind) {
    case Kind::integer: return "int";
    case Kind::real: return "real";
    case Kind::boolean: return "bool";
    default: return "word";
    }
}

bool FwParam::accepts(double v) const {
    if (!std::isfinite(v)) return false;
    switch (kind) {
    case Kind::boolean: return v == 0 || v == 1;
    case Kind::word: return whole(v) && v >= 0 && v < static_cast<double>(words.size());
    case Kind::integer:
        if (!whole(v) || std::abs(v) > 2147483647.0) return false;
        break;
    case Kind::real: break;
    }
    if (!choices.empty()) {
        for (double c : choices)
            if (same(v, c)) return true;
        return false;
    }
    return v >= min && v <= max;
}

std::string FwParam::allowed() const {
    const std::string u = unit.empty() ? "" : " " + unit;
    if (kind == Kind::boolean) return "true or false";
    if (kind == Kind::word) return fmt::format("one of {}", fmt::join(words, ", "));
    if (!choices.empty()) {
        std::vector<std::string> c;
        for (double v : choices) c.push_back(number(v));
        return fmt::format("one of {}{}", fmt::join(c, ", "), u);
    }
    return fmt::format("{} from {} to {}{}", kind == Kind::integer ? "a whole number" : "a number", number(min),
                       number(max), u);
}

std::string FwParam::text(double v) const {
    if (kind == Kind::boolean) return v != 0 ? "true" : "false";
    if (kind == Kind::word && whole(v) && v >= 0 && v < static_cast<double>(words.size()))
        return words[static_cast<std::size_t>(v)];
    return number(v);
}

std::vector<FwParam> read_fw_params(const FirmwareModule& fw) {
    const auto* table = static_cast<const emu_fw_param*>(fw.symbol("emu_fw_params"));
    const auto* count = static_cast<const std::uint32_t*>(fw.symbol("emu_fw_param_count"));
    std::vector<FwParam> out;
    if (!table || !count) return out;
    for (std::uint32_t i = 0; i < *count; ++i) {
        const emu_fw_param& e = table[i];
        FwParam p;
        p.name = e.name ? e.name : "";
        if (p.name.empty() || !e.address || e.kind > EMU_FW_PARAM_WORD)
            throw FirmwareError(fmt::format("{}: emu_fw_params[{}] is not a parameter (no name, no address or kind {}): "
                                            "declare parameters with fw_param.h's FW_PARAMS_DEFINE",
                                            fw.path(), i, e.kind));
        p.kind = e.kind == EMU_FW_PARAM_INT    ? FwParam::Kind::integer
                 : e.kind == EMU_FW_PARAM_REAL ? FwParam::Kind::real
                 : e.kind == EMU_FW_PARAM_BOOL ? FwParam::Kind::boolean
                                               : FwParam::Kind::word;
        p.default_value = e.default_value;
        if (e.choices) p.choices.assign(e.choices, e.choices + e.n_choices);
        p.min = e.min;
        p.max = e.max;
        for (std::uint32_t w = 0; e.words && w < e.n_words; ++w) p.words.emplace_back(e.words[w] ? e.words[w] : "");
        p.unit = e.unit ? e.unit : "";
        p.doc = e.doc ? e.doc : "";
        p.address = e.address;
        out.push_back(std::move(p));
    }
    return out;
}

void apply_fw_params(const FirmwareModule& fw, const FwParamValues& values) {
    const std::vector<FwParam> table = read_fw_params(fw);
    for (const auto& [name, v] : values) {
        const FwParam* p = nullptr;
        for (const auto& q : table)
            if (q.name == name) p = &q;
        if (!p) {
            std::vector<std::string> names;
            for (const auto& q : table) names.push_back(q.name);
            throw FwParamError(table.empty() ? fmt::format("{} declares no parameters, so it has no '{}'", fw.path(), name)
                                             : fmt::format("{} has no parameter '{}'; its parameters: {}", fw.path(),
                                                           name, fmt::join(names, ", ")),
                               name, "unknown");
        }
        if (!p->accepts(v))
            throw FwParamError(fmt::format("{}: parameter {} = {}: expected {}", fw.path(), name, p->text(v), p->allowed()),
                               name, "expected " + p->allowed());
        if (p->kind == FwParam::Kind::real) *static_cast<double*>(p->address) = v;
        else *static_cast<std::int32_t*>(p->address) = static_cast<std::int32_t>(v);
    }
    using Check = const char* (*)(void);
    if (auto check = reinterpret_cast<Check>(fw.symbol("emu_fw_params_check"))) {
        if (const char* why = check()) {
            std::vector<std::string> set;
            for (const auto& p : table) {
                const double v = p.kind == FwParam::Kind::real ? *static_cast<const double*>(p.address)
                                                               : *static_cast<const std::int32_t*>(p.address);
                set.push_back(fmt::format("{} = {}", p.name, p.text(v)));
            }
            const std::string w(why);
            const auto colon = w.find(':');
            std::string named = colon == std::string::npos ? std::string() : w.substr(0, colon);
            bool known = false;
            for (const auto& p : table) known = known || p.name == named;
            throw FwParamError(fmt::format("{} refuses its parameters: {} (the values: {})", fw.path(), w, fmt::join(set, ", ")),
                               known ? named : std::string(), w);
        }
    }
}

}  // namespace emu::mcu
