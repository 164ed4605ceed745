#include "yaml_tree.hpp"

#include <filesystem>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "tools/host/input_file.hpp"

namespace emu::cli {

namespace {

Where where_of(const std::string& file, const YAML::Mark& m) {
    // yaml-cpp marks are 0-based; editors count from 1.
    return {file, m.line + 1, m.column + 1};
}

// A scenario is a few hundred nodes; YAML aliases can make a 1 KB file name billions (each
// *alias is a copy here). Past this many the file is refused before it is expanded.
constexpr std::size_t kMaxNodes = 100000;

struct Converter {
    std::string file;
    std::size_t nodes = 0;
    Node convert(const YAML::Node& y);
};

Node Converter::convert(const YAML::Node& y) {
    if (++nodes > kMaxNodes)
        fail_at(where_of(file, y.Mark()),
                fmt::format("the YAML expands to more than {} values (aliases that repeat aliases?): a scenario "
                            "needs a few hundred",
                            kMaxNodes));
    Node n;
    n.where = where_of(file, y.Mark());
    switch (y.Type()) {
        case YAML::NodeType::Scalar:
            n.kind = Node::Kind::scalar;
            n.scalar = y.Scalar();
            break;
        case YAML::NodeType::Map:
            n.kind = Node::Kind::map;
            for (const auto& kv : y) {
                if (!kv.first.IsScalar()) fail_at(where_of(file, kv.first.Mark()), "map keys must be plain words");
                const std::string key = kv.first.Scalar();
                for (const auto& existing : n.map)
                    if (existing.first == key)
                        fail_at(where_of(file, kv.first.Mark()), fmt::format("key '{}' appears twice", key));
                Node child = convert(kv.second);
                child.key_where = where_of(file, kv.first.Mark());
                n.map.emplace_back(key, std::move(child));
            }
            break;
        case YAML::NodeType::Sequence:
            n.kind = Node::Kind::list;
            for (const auto& item : y) n.list.push_back(convert(item));
            break;
        default: n.kind = Node::Kind::null; break;
    }
    return n;
}

}  // namespace

std::string Where::str() const {
    if (line == 0) return file;
    return fmt::format("{}:{}:{}", file, line, column);
}

void fail_at(const Where& w, const std::string& what) { throw ScenarioError(fmt::format("{}: error: {}", w.str(), what)); }

const Node* Node::find(const std::string& key) const {
    for (const auto& kv : map)
        if (kv.first == key) return &kv.second;
    return nullptr;
}

Node* Node::find(const std::string& key) {
    for (auto& kv : map)
        if (kv.first == key) return &kv.second;
    return nullptr;
}

Node parse_yaml_file(const std::string& path) {
    try {
        host::check_input_file(path, kMaxScenarioBytes, "a scenario file (YAML, a few KB)");
    } catch (const host::InputFileError& e) {
        throw ScenarioError(fmt::format("{}: error: {}", e.shown_path, e.reason));
    }
    YAML::Node y;
    try {
        y = YAML::LoadFile(path);
    } catch (const YAML::ParserException& e) {
        fail_at(where_of(path, e.mark), fmt::format("not valid YAML: {}", e.msg));
    } catch (const YAML::BadFile&) {
        throw ScenarioError(fmt::format("{}: error: cannot read the file", path));
    }
    return Converter{path}.convert(y);
}

Node parse_yaml_value(const std::string& text, const Where& where) {
    YAML::Node y;
    try {
        y = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
        fail_at(where, fmt::format("value '{}' is not valid YAML: {}", text, e.msg));
    }
    Node n = Converter{where.file}.convert(y);
    // Every node of a --set value is at the --set.
    struct Fix {
        static void run(Node& n, const Where& w) {
            n.where = w;
            n.key_where = w;
            for (auto& kv : n.map) run(kv.second, w);
            for (auto& item : n.list) run(item, w);
        }
    };
    Fix::run(n, where);
    return n;
}

void merge_into(Node& base, const Node& over) {
    if (base.is_map() && over.is_map()) {
        for (const auto& kv : over.map) {
            if (Node* b = base.find(kv.first)) merge_into(*b, kv.second);
            else base.map.emplace_back(kv.first, kv.second);
        }
        return;
    }
    const Where key_where = base.key_where;
    base = over;
    if (over.key_where.line == 0 && over.key_where.file.empty()) base.key_where = key_where;
}

void set_path(Node& root, const std::string& dotted, const Node& value) {
    Node* n = &root;
    std::size_t from = 0;
    for (;;) {
        const std::size_t dot = dotted.find('.', from);
        const std::string key = dotted.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
        if (key.empty()) fail_at(value.where, fmt::format("'{}': empty key in the path", dotted));
        if (!n->is_map()) {
            n->kind = Node::Kind::map;
            n->map.clear();
        }
        Node* child = n->find(key);
        if (!child) {
            n->map.emplace_back(key, Node{});
            child = &n->map.back().second;
            child->key_where = value.where;
        }
        if (dot == std::string::npos) {
            merge_into(*child, value);
            child->key_where = value.where;
            return;
        }
        n = child;
        from = dot + 1;
    }
}

}  // namespace emu::cli
