#include "sweep_spec.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <set>
#include <stdexcept>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

namespace emu::cli {

namespace fs = std::filesystem;

namespace {

std::string shown(const Node& n) {
    if (n.is_scalar()) return "'" + n.scalar + "'";
    return n.is_map() ? "a map" : n.is_list() ? "a list" : "nothing";
}

std::string join(const std::vector<std::string>& v) {
    std::string out;
    for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
    return out;
}

void only_keys(const Node& n, const std::string& where, const std::vector<std::string>& keys) {
    for (const auto& kv : n.map)
        if (std::find(keys.begin(), keys.end(), kv.first) == keys.end())
            fail_at(kv.second.key_where, fmt::format("unknown key '{}{}' (valid keys{}: {})", where.empty() ? "" : where + ".",
                                                     kv.first, where.empty() ? "" : " here", join(keys)));
}

double number(const Node& n, const std::string& key) {
    double v = 0;
    bool ok = n.is_scalar();
    if (ok) try {
            v = YAML::Node(n.scalar).as<double>();
        } catch (const YAML::Exception&) {
            ok = false;
        }
    if (!ok || !std::isfinite(v)) fail_at(n.where, fmt::format("key '{}': expected a number, got {}", key, shown(n)));
    return v;
}

std::uint64_t whole(const Node& n, const std::string& key, std::uint64_t lo, std::uint64_t hi) {
    const double v = number(n, key);
    if (v != std::floor(v) || v < static_cast<double>(lo) || v > static_cast<double>(hi))
        fail_at(n.where, fmt::format("key '{}': expected a whole number from {} to {}, got {}", key, lo, hi, n.scalar));
    return static_cast<std::uint64_t>(v);
}

bool flag(const Node& n, const std::string& key) {
    if (n.is_scalar() && (n.scalar == "true" || n.scalar == "false")) return n.scalar == "true";
    fail_at(n.where, fmt::format("key '{}': expected true or false, got {}", key, shown(n)));
}

// A scenario key as --set takes it: dotted words.
std::string scenario_key(const Node& n, const std::string& key) {
    if (!n.is_scalar() || n.scalar.empty() || n.scalar.front() == '.' || n.scalar.back() == '.' ||
        n.scalar.find("..") != std::string::npos || n.scalar.find('=') != std::string::npos)
        fail_at(n.where, fmt::format("key '{}': expected a scenario key as --set takes it (e.g. device.accel.odr_hz), got {}",
                                     key, shown(n)));
    if (n.scalar == "include")
        fail_at(n.where, fmt::format("key '{}': 'include' cannot be swept (includes are merged before overrides apply)", key));
    return n.scalar;
}

SweepAxis read_axis(const Node& n, std::size_t i, bool random) {
    const std::string at = fmt::format("axes[{}]", i);
    if (!n.is_map()) fail_at(n.where, fmt::format("key '{}': expected a map {{key: K, values: [...]}} or {{key: K, range: [lo, hi]}}", at));
    only_keys(n, at, {"key", "values", "range", "steps", "int"});
    SweepAxis a;
    a.where = n.where;
    const Node* k = n.find("key");
    if (!k) fail_at(n.where, fmt::format("key '{}': missing 'key' (the scenario key to sweep, e.g. duration_s)", at));
    a.key = scenario_key(*k, at + ".key");
    const Node* values = n.find("values");
    const Node* range = n.find("range");
    if (!values == !range)
        fail_at(n.where, fmt::format("key '{}' ({}): give exactly one of 'values' (a list) and 'range' ([lo, hi])", at, a.key));
    const Node* steps = n.find("steps");
    const Node* integer = n.find("int");
    if (values) {
        if (steps) fail_at(steps->key_where, fmt::format("key '{}.steps': only with 'range'", at));
        if (integer) fail_at(integer->key_where, fmt::format("key '{}.int': only with 'range'", at));
        if (!values->is_list() || values->list.empty())
            fail_at(values->where, fmt::format("key '{}.values': expected a non-empty list of values, got {}", at, shown(*values)));
        for (const auto& v : values->list) {
            if (v.kind == Node::Kind::null)
                fail_at(v.where, fmt::format("key '{}.values': an empty value (a scenario key needs one)", at));
            a.values.push_back(to_yaml_text(v));
        }
        std::set<std::string> seen;
        for (std::size_t j = 0; j < a.values.size(); ++j)
            if (!seen.insert(a.values[j]).second)
                fail_at(values->list[j].where, fmt::format("key '{}.values': {} appears twice (the point would run twice)", at, a.values[j]));
        return a;
    }
    if (!range->is_list() || range->list.size() != 2)
        fail_at(range->where, fmt::format("key '{}.range': expected [lo, hi], got {}", at, shown(*range)));
    a.is_range = true;
    a.lo = number(range->list[0], at + ".range[0]");
    a.hi = number(range->list[1], at + ".range[1]");
    if (!(a.lo < a.hi)) fail_at(range->where, fmt::format("key '{}.range': expected lo < hi, got [{}, {}]", at, a.lo, a.hi));
    if (random) {
        if (steps) fail_at(steps->key_where, fmt::format("key '{}.steps': a random sweep draws values; steps is for a grid", at));
        a.integer = integer && flag(*integer, at + ".int");
        if (a.integer && (a.lo != std::floor(a.lo) || a.hi != std::floor(a.hi)))
            fail_at(range->where, fmt::format("key '{}.range': with int: true, lo and hi must be whole numbers", at));
    } else {
        if (integer) fail_at(integer->key_where, fmt::format("key '{}.int': only in a random sweep (random: {{samples, seed}})", at));
        if (!steps)
            fail_at(range->where, fmt::format("key '{}.range': a grid needs 'steps' (how many values from lo to hi), or use "
                                              "random: {{samples: N, seed: S}} for random samples", at));
        a.steps = static_cast<int>(whole(*steps, at + ".steps", 2, 100000));
        for (int s = 0; s < a.steps; ++s) {
            const double v = s == a.steps - 1 ? a.hi : a.lo + (a.hi - a.lo) * s / (a.steps - 1);
            a.values.push_back(fmt::format("{:.6g}", v));
        }
    }
    return a;
}

}  // namespace

std::string to_yaml_text(const Node& n) {
    struct Emit {
        static void run(YAML::Emitter& e, const Node& n) {
            switch (n.kind) {
                case Node::Kind::null: e << YAML::Null; break;
                case Node::Kind::scalar: e << n.scalar; break;
                case Node::Kind::list:
                    e << YAML::Flow << YAML::BeginSeq;
                    for (const auto& i : n.list) run(e, i);
                    e << YAML::EndSeq;
                    break;
                case Node::Kind::map:
                    e << YAML::Flow << YAML::BeginMap;
                    for (const auto& kv : n.map) {
                        e << YAML::Key << kv.first << YAML::Value;
                        run(e, kv.second);
                    }
                    e << YAML::EndMap;
                    break;
            }
        }
    };
    YAML::Emitter e;
    e.SetMapFormat(YAML::Flow);
    e.SetSeqFormat(YAML::Flow);
    Emit::run(e, n);
    return e.c_str();
}

std::string canonical_text(const Node& n) {
    // Lengths before every string: no scalar can be mistaken for structure.
    switch (n.kind) {
        case Node::Kind::null: return "~";
        case Node::Kind::scalar: return fmt::format("s{}:{}", n.scalar.size(), n.scalar);
        case Node::Kind::list: {
            std::string s = fmt::format("l{}[", n.list.size());
            for (const auto& i : n.list) s += canonical_text(i);
            return s + "]";
        }
        case Node::Kind::map: {
            std::string s = fmt::format("m{}{{", n.map.size());
            for (const auto& kv : n.map) s += fmt::format("k{}:{}", kv.first.size(), kv.first) + canonical_text(kv.second);
            return s + "}";
        }
    }
    return "";
}

std::uint64_t fnv1a(const std::string& bytes, std::uint64_t h) {
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

SweepSpec load_sweep(const std::string& path, const std::vector<std::string>& known_figures) {
    const Node root = parse_yaml_file(path);
    if (!root.is_map()) fail_at(root.where, "a sweep file is a map of keys (scenario:, axes:, ...): docs/sweeps.md");
    only_keys(root, "", {"scenario", "set", "axes", "random", "figures", "out"});
    SweepSpec s;
    s.path = path;
    const fs::path dir = fs::path(path).parent_path();
    const auto relative = [&](const fs::path& p) { return (p.is_relative() ? dir / p : p).lexically_normal().string(); };

    const Node* sc = root.find("scenario");
    if (!sc) fail_at(root.where, "missing key 'scenario' (the base scenario file, relative to this file)");
    if (!sc->is_scalar() || sc->scalar.empty())
        fail_at(sc->where, fmt::format("key 'scenario': expected the path of a scenario file, got {}", shown(*sc)));
    s.scenario = relative(sc->scalar);

    if (const Node* r = root.find("random")) {
        if (!r->is_map()) fail_at(r->where, fmt::format("key 'random': expected {{samples: N, seed: S}}, got {}", shown(*r)));
        only_keys(*r, "random", {"samples", "seed"});
        const Node* n = r->find("samples");
        const Node* seed = r->find("seed");
        if (!n || !seed) fail_at(r->where, "key 'random': needs both 'samples' (how many points) and 'seed' (a whole number)");
        s.random = true;
        s.samples = whole(*n, "random.samples", 1, 1000000);
        s.seed = whole(*seed, "random.seed", 0, 1ull << 53);
    }

    std::set<std::string> keys;
    if (const Node* set = root.find("set")) {
        if (!set->is_map()) fail_at(set->where, fmt::format("key 'set': expected a map of scenario keys to values, got {}", shown(*set)));
        for (const auto& kv : set->map) {
            Node k;
            k.kind = Node::Kind::scalar;
            k.scalar = kv.first;
            k.where = kv.second.key_where;
            s.fixed.emplace_back(scenario_key(k, "set"), to_yaml_text(kv.second));
            keys.insert(kv.first);
        }
    }

    const Node* axes = root.find("axes");
    if (!axes) fail_at(root.where, "missing key 'axes' (a list of {key: K, values: [...]} or {key: K, range: [lo, hi]})");
    if (!axes->is_list() || axes->list.empty())
        fail_at(axes->where, fmt::format("key 'axes': expected a non-empty list of axes, got {}", shown(*axes)));
    for (std::size_t i = 0; i < axes->list.size(); ++i) {
        SweepAxis a = read_axis(axes->list[i], i, s.random);
        if (!keys.insert(a.key).second)
            fail_at(axes->list[i].where, fmt::format("key 'axes[{}]': '{}' is already set (in set: or another axis)", i, a.key));
        s.axes.push_back(std::move(a));
    }
    if (!s.random) {
        double n = 1;
        for (const auto& a : s.axes) n *= static_cast<double>(a.values.size());
        if (n > 1e6) fail_at(axes->where, fmt::format("key 'axes': the grid has {:.0f} points (more than 1000000)", n));
    }

    if (const Node* f = root.find("figures")) {
        if (!f->is_list() || f->list.empty())
            fail_at(f->where, fmt::format("key 'figures': expected a non-empty list of figure names ({})", join(known_figures)));
        for (const auto& name : f->list) {
            if (!name.is_scalar() || std::find(known_figures.begin(), known_figures.end(), name.scalar) == known_figures.end())
                fail_at(name.where, fmt::format("key 'figures': unknown figure {} (figures: {})", shown(name), join(known_figures)));
            if (std::find(s.figures.begin(), s.figures.end(), name.scalar) != s.figures.end())
                fail_at(name.where, fmt::format("key 'figures': '{}' appears twice", name.scalar));
            s.figures.push_back(name.scalar);
        }
    } else {
        s.figures = known_figures;
    }

    if (const Node* o = root.find("out")) {
        if (!o->is_scalar() || o->scalar.empty())
            fail_at(o->where, fmt::format("key 'out': expected a folder (relative to this file), got {}", shown(*o)));
        s.out = relative(o->scalar);
    }
    return s;
}

std::vector<SweepPoint> expand_points(const SweepSpec& spec) {
    std::vector<SweepPoint> points;
    if (spec.random) {
        std::mt19937_64 gen(spec.seed);  // its sequence is fixed by the standard ([rand.predef])
        // A double in [0, 1) from the top 53 bits: std::uniform_real_distribution is not the
        // same on every standard library, this is.
        const auto unit = [&] { return static_cast<double>(gen() >> 11) * 0x1.0p-53; };
        for (std::uint64_t i = 0; i < spec.samples; ++i) {
            SweepPoint p;
            p.index = i;
            for (const auto& a : spec.axes) {
                const double u = unit();
                if (!a.is_range) {
                    p.values.push_back(a.values[std::min(a.values.size() - 1, static_cast<std::size_t>(u * a.values.size()))]);
                } else if (a.integer) {
                    const double span = a.hi - a.lo + 1;
                    p.values.push_back(fmt::format("{:.0f}", a.lo + std::min(span - 1, std::floor(u * span))));
                } else {
                    p.values.push_back(fmt::format("{:.6g}", a.lo + u * (a.hi - a.lo)));
                }
            }
            points.push_back(std::move(p));
        }
        return points;
    }
    std::size_t n = 1;
    for (const auto& a : spec.axes) n *= a.values.size();
    for (std::size_t i = 0; i < n; ++i) {
        SweepPoint p;
        p.index = i;
        p.values.resize(spec.axes.size());
        std::size_t rest = i;
        for (std::size_t k = spec.axes.size(); k-- > 0;) {  // the last axis varies fastest
            p.values[k] = spec.axes[k].values[rest % spec.axes[k].values.size()];
            rest /= spec.axes[k].values.size();
        }
        points.push_back(std::move(p));
    }
    return points;
}

std::vector<std::string> point_sets(const SweepSpec& spec, const SweepPoint& p) {
    std::vector<std::pair<std::string, std::string>> kv = spec.fixed;
    for (std::size_t i = 0; i < spec.axes.size(); ++i) kv.emplace_back(spec.axes[i].key, p.values[i]);
    std::sort(kv.begin(), kv.end());
    std::vector<std::string> sets;
    for (const auto& [k, v] : kv) sets.push_back(k + "=" + v);
    return sets;
}

std::pair<std::size_t, std::size_t> parse_shard(const std::string& text) {
    const auto slash = text.find('/');
    std::size_t k = 0, n = 0;
    const auto digits = [](const std::string& s) { return !s.empty() && s.size() < 10 && std::all_of(s.begin(), s.end(), ::isdigit); };
    if (slash != std::string::npos && digits(text.substr(0, slash)) && digits(text.substr(slash + 1))) {
        k = std::stoul(text.substr(0, slash));
        n = std::stoul(text.substr(slash + 1));
    }
    if (n == 0 || k == 0 || k > n)
        throw std::invalid_argument(fmt::format("--shard '{}': expected K/N with 1 <= K <= N (shard K of N, e.g. 2/4), or env", text));
    return {k, n};
}

bool in_shard(std::size_t index, std::pair<std::size_t, std::size_t> shard) { return index % shard.second == shard.first - 1; }

}  // namespace emu::cli
