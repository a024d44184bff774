#include "antiswing/config/yaml_loader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

namespace antiswing::config {
namespace {

std::string join_key(const std::string& prefix, std::string_view key) {
  return prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
}

std::string scalar_text(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  if (node.IsSequence()) return "<list>";
  if (node.IsMap()) return "<map>";
  return "<null>";
}

std::string range_text(const Meta& m) {
  const bool lo = std::isfinite(m.min), hi = std::isfinite(m.max);
  std::string unit = m.unit.empty() ? "" : fmt::format(" {}", m.unit);
  if (lo && hi) return fmt::format("in [{}, {}]{}", m.min, m.max, unit);
  if (lo) return fmt::format(">= {}{}", m.min, unit);
  if (hi) return fmt::format("<= {}{}", m.max, unit);
  return "finite";
}

/// Loads values from one YAML map, remembering which keys it was asked for.
class YamlLoader final : public Visitor {
 public:
  YamlLoader(const YAML::Node& map, std::string file, std::string prefix)
      : map_(map), file_(std::move(file)), prefix_(std::move(prefix)) {}

  void number(std::string_view key, double& value, const Meta& meta) override {
    if (auto n = take(key)) value = parse_double(key, n);
    check_range(key, value, meta);
  }

  void integer(std::string_view key, std::int64_t& value, const Meta& meta) override {
    if (auto n = take(key)) {
      if (!n.IsScalar()) fail(key, scalar_text(n), "an integer");
      try {
        std::size_t pos = 0;
        const std::string& s = n.Scalar();
        const long long v = std::stoll(s, &pos, 0);
        if (pos != s.size()) throw std::invalid_argument("trailing");
        value = v;
      } catch (const std::exception&) {
        fail(key, n.Scalar(), "an integer");
      }
    }
    if (static_cast<double>(value) < meta.min || static_cast<double>(value) > meta.max) {
      fail(key, std::to_string(value), "an integer " + range_text(meta));
    }
  }

  void boolean(std::string_view key, bool& value, std::string_view) override {
    if (auto n = take(key)) {
      const std::string s = n.IsScalar() ? n.Scalar() : scalar_text(n);
      if (s == "true") value = true;
      else if (s == "false") value = false;
      else fail(key, s, "true or false");
    }
  }

  void text(std::string_view key, std::string& value, std::string_view) override {
    if (auto n = take(key)) {
      if (!n.IsScalar()) fail(key, scalar_text(n), "a string");
      value = n.Scalar();
    }
  }

  void choice(std::string_view key, std::string& value, const std::vector<std::string>& allowed,
              std::string_view) override {
    if (auto n = take(key)) {
      if (!n.IsScalar()) fail(key, scalar_text(n), "a string");
      value = n.Scalar();
    }
    for (const auto& a : allowed) {
      if (a == value) return;
    }
    fail(key, value, fmt::format("one of {{{}}}", fmt::join(allowed, ", ")));
  }

  void numbers(std::string_view key, std::vector<double>& value, std::size_t size, const Meta& meta) override {
    if (auto n = take(key)) {
      if (!n.IsSequence())
        fail(key, scalar_text(n), size ? fmt::format("a list of {} numbers", size) : "a list of numbers");
      std::vector<double> out;
      for (std::size_t i = 0; i < n.size(); ++i) out.push_back(parse_double(fmt::format("{}[{}]", key, i), n[i]));
      value = std::move(out);
    }
    if (size != 0 && value.size() != size) {
      fail(key, fmt::format("<list of {}>", value.size()), fmt::format("a list of exactly {} numbers", size));
    }
    for (std::size_t i = 0; i < value.size(); ++i) check_range(fmt::format("{}[{}]", key, i), value[i], meta);
  }

  void texts(std::string_view key, std::vector<std::string>& value, std::string_view) override {
    if (auto n = take(key)) {
      if (!n.IsSequence()) fail(key, scalar_text(n), "a list of strings");
      std::vector<std::string> out;
      for (std::size_t i = 0; i < n.size(); ++i) {
        if (!n[i].IsScalar()) fail(fmt::format("{}[{}]", key, i), scalar_text(n[i]), "a string");
        out.push_back(n[i].Scalar());
      }
      value = std::move(out);
    }
  }

  void section(std::string_view key, std::string_view, const std::function<void(Visitor&)>& body) override {
    YAML::Node n = take(key);
    if (n && !n.IsMap()) fail(key, scalar_text(n), "a map of keys");
    YamlLoader inner(n ? n : YAML::Node(YAML::NodeType::Map), file_, join_key(prefix_, key));
    body(inner);
    inner.finish();
  }

  void list(std::string_view key, std::string_view, const std::function<std::size_t()>& size,
            const std::function<void(std::size_t)>& resize,
            const std::function<void(Visitor&, std::size_t)>& element) override {
    YAML::Node n = take(key);
    if (n) {
      if (!n.IsSequence()) fail(key, scalar_text(n), "a list of maps");
      resize(n.size());
      for (std::size_t i = 0; i < n.size(); ++i) {
        if (!n[i].IsMap()) fail(fmt::format("{}[{}]", key, i), scalar_text(n[i]), "a map of keys");
        YamlLoader inner(n[i], file_, fmt::format("{}[{}]", join_key(prefix_, key), i));
        element(inner, i);
        inner.finish();
      }
    } else {
      // Keep the defaults, but still check them.
      const std::size_t count = size();
      for (std::size_t i = 0; i < count; ++i) {
        YamlLoader inner(YAML::Node(YAML::NodeType::Map), file_, fmt::format("{}[{}]", join_key(prefix_, key), i));
        element(inner, i);
      }
    }
  }

  /// Rejects keys of the map that no schema entry asked for.
  void finish() const {
    if (!map_ || !map_.IsMap()) return;
    for (const auto& kv : map_) {
      const std::string k = kv.first.as<std::string>();
      if (!seen_.contains(k)) {
        std::vector<std::string> known(seen_.begin(), seen_.end());
        throw ConfigError(fmt::format("{}: key '{}': value '{}': expected a known key (one of: {})", file_,
                                      join_key(prefix_, k), scalar_text(kv.second), fmt::join(known, ", ")));
      }
    }
  }

 private:
  YAML::Node take(std::string_view key) {
    seen_.insert(std::string(key));
    if (!map_ || !map_.IsMap()) return YAML::Node();
    YAML::Node n = map_[std::string(key)];
    if (n && n.IsNull()) fail(key, "<null>", "a value");
    return n;
  }

  double parse_double(std::string_view key, const YAML::Node& n) const {
    if (!n.IsScalar()) fail(key, scalar_text(n), "a number");
    const std::string& s = n.Scalar();
    try {
      std::size_t pos = 0;
      const double v = std::stod(s, &pos);
      if (pos != s.size()) throw std::invalid_argument("trailing");
      return v;
    } catch (const std::exception&) {
      fail(key, s, "a number");
    }
  }

  void check_range(std::string_view key, double value, const Meta& meta) const {
    if (!std::isfinite(value) || value < meta.min || value > meta.max) {
      fail(key, fmt::format("{}", value), "a number " + range_text(meta));
    }
    if (!meta.allowed.empty() && std::find(meta.allowed.begin(), meta.allowed.end(), value) == meta.allowed.end()) {
      fail(key, fmt::format("{}", value), fmt::format("one of {{{}}}", fmt::join(meta.allowed, ", ")));
    }
  }

  [[noreturn]] void fail(std::string_view key, const std::string& value, const std::string& expected) const {
    throw ConfigError(
        fmt::format("{}: key '{}': value '{}': expected {}", file_, join_key(prefix_, key), value, expected));
  }

  YAML::Node map_;
  std::string file_;
  std::string prefix_;
  std::set<std::string> seen_;
};

}  // namespace

void Visitor::texts(std::string_view key, std::vector<std::string>&, std::string_view) {
  throw std::logic_error(fmt::format("config visitor: key '{}': lists of strings are not supported here", key));
}

namespace {

/// Rejects a map that names a key twice (yaml-cpp keeps both; a lookup would see the first).
void check_unique_keys(const YAML::Node& node, const std::string& file, const std::string& prefix) {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) check_unique_keys(node[i], file, fmt::format("{}[{}]", prefix, i));
    return;
  }
  if (!node.IsMap()) return;
  std::set<std::string> keys;
  for (const auto& kv : node) {
    const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : scalar_text(kv.first);
    const std::string path = join_key(prefix, k);
    if (!keys.insert(k).second) {
      throw ConfigError(fmt::format("{}: key '{}': value '{}': expected each key once (repeated at line {})", file,
                                    path, scalar_text(kv.second), kv.first.Mark().line + 1));
    }
    check_unique_keys(kv.second, file, path);
  }
}

}  // namespace

std::string resolve_relative_file(const std::string& key, const std::string& file, const std::string& node_config_file,
                                  const std::string& repo_root) {
  namespace fs = std::filesystem;
  const std::string origin = node_config_file.empty() ? std::string("<defaults>") : node_config_file;
  const fs::path p(file);
  std::vector<fs::path> candidates;
  if (p.is_absolute()) {
    candidates.push_back(p);
  } else {
    if (!node_config_file.empty()) candidates.push_back(fs::path(node_config_file).parent_path() / p);
    if (!repo_root.empty()) candidates.push_back(fs::path(repo_root) / p);
  }
  std::error_code ec;
  for (const auto& c : candidates) {
    if (fs::is_regular_file(c, ec)) return fs::weakly_canonical(c, ec).string();
  }
  std::string tried;
  for (const auto& c : candidates) tried += (tried.empty() ? "" : ", ") + c.string();
  throw ConfigError(origin + ": key '" + key + "': value '" + file + "': expected an existing file (tried " +
                    (tried.empty() ? "nothing" : tried) + ")");
}

YAML::Node parse_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) {
    throw ConfigError(fmt::format("{}: key '<file>': value '{}': expected a YAML file, not a directory", file.string(),
                                  file.string()));
  }
  std::ifstream in(file);
  if (!in) {
    throw ConfigError(
        fmt::format("{}: key '<file>': value '{}': expected a readable YAML file", file.string(), file.string()));
  }
  std::stringstream buf;
  buf << in.rdbuf();
  YAML::Node root;
  try {
    root = YAML::Load(buf.str());
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("{}: key '<file>': value 'line {}, column {}': expected valid YAML ({})",
                                  file.string(), e.mark.line + 1, e.mark.column + 1, e.msg));
  }
  if (!root.IsDefined() || root.IsNull()) {
    // An empty or comment-only file is most likely a truncated or wrong file: `{}` says
    // "every key at its default" explicitly (docs/config.md).
    throw ConfigError(
        fmt::format("{}: key '<root>': value '<empty>': expected a map of keys (the file is empty or "
                    "only comments; write {{}} for all defaults)",
                    file.string()));
  }
  if (!root.IsMap()) {
    throw ConfigError(
        fmt::format("{}: key '<root>': value '{}': expected a map of keys", file.string(), scalar_text(root)));
  }
  check_unique_keys(root, file.string(), "");
  return root;
}

std::vector<std::pair<YAML::Node, std::string>> parse_with_bases(const std::filesystem::path& file) {
  std::vector<std::pair<YAML::Node, std::string>> chain;
  std::vector<std::filesystem::path> seen;
  std::filesystem::path current = file;
  for (;;) {
    YAML::Node root = YAML::Clone(parse_file(current));
    std::error_code ec;
    const auto canonical = std::filesystem::weakly_canonical(current, ec);
    for (const auto& s : seen) {
      if (s == canonical) {
        throw ConfigError(fmt::format("{}: key '{}': value '{}': expected a chain of bases without a cycle",
                                      chain.back().second, kBaseKey, current.string()));
      }
    }
    seen.push_back(canonical);
    const YAML::Node base = static_cast<const YAML::Node&>(root)[std::string(kBaseKey)];  // const: no insertion
    std::filesystem::path next;
    if (base) {
      if (!base.IsScalar() || base.Scalar().empty()) {
        throw ConfigError(fmt::format("{}: key '{}': value '{}': expected the path of a base file", current.string(),
                                      kBaseKey, scalar_text(base)));
      }
      next = base.Scalar();
      if (next.is_relative()) next = current.parent_path() / next;
      root.remove(std::string(kBaseKey));
    }
    chain.emplace_back(root, current.string());
    if (!base) break;
    if (!std::filesystem::exists(next)) {
      throw ConfigError(fmt::format("{}: key '{}': value '{}': expected an existing base file ({})", current.string(),
                                    kBaseKey, base.Scalar(), next.string()));
    }
    current = next;
  }
  return {chain.rbegin(), chain.rend()};
}

void load_node(const YAML::Node& root, const std::string& file, const std::function<void(Visitor&)>& body) {
  YamlLoader loader(root, file, "");
  body(loader);
  loader.finish();
}

}  // namespace antiswing::config
