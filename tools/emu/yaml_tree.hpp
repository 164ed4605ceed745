// A scenario's YAML as a tree that remembers, for every node, the file, line and column it came
// from, so that after `include:` merges and `--set` overrides an error still names the right
// place (docs/scenarios.md, Errors). yaml-cpp parses; this keeps the provenance.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace emu::cli {

class ScenarioError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct Where {
    std::string file;  // a path, or "--set"
    int line = 0, column = 0;  // 1-based; 0 = no position (a --set value)
    std::string str() const;   // "walk.yaml:12:5" or "--set"
};

struct Node {
    enum class Kind { null, scalar, map, list };
    Kind kind = Kind::null;
    std::string scalar;
    std::vector<std::pair<std::string, Node>> map;  // in file order
    std::vector<Node> list;
    Where where;      // of the value
    Where key_where;  // of the key that names it (for "unknown key" errors)

    bool is_map() const { return kind == Kind::map; }
    bool is_list() const { return kind == Kind::list; }
    bool is_scalar() const { return kind == Kind::scalar; }
    const Node* find(const std::string& key) const;
    Node* find(const std::string& key);
};

// A scenario file is a few KB; anything near this is not one (/dev/zero, a log, a binary).
inline constexpr std::uintmax_t kMaxScenarioBytes = 1 << 20;
// Parses a YAML file (throws ScenarioError "FILE:LINE:COL: error: not valid YAML: ..."), at most
// 1 MiB and 100 000 values once aliases are expanded.
Node parse_yaml_file(const std::string& path);
// Parses a YAML value given on the command line (--set key=value).
Node parse_yaml_value(const std::string& text, const Where& where);

// Deep merge: maps merge key by key, anything else in `over` replaces `base`.
void merge_into(Node& base, const Node& over);
// Sets the value at a dotted path ("device.accel.clock_ppm"), creating maps on the way.
void set_path(Node& root, const std::string& dotted, const Node& value);

// "FILE:LINE:COL: error: what"
[[noreturn]] void fail_at(const Where& w, const std::string& what);

}  // namespace emu::cli
