#pragma once
/// Loading a config struct from a YAML file through its schema (schema.hpp).
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "antiswing/config/schema.hpp"

namespace antiswing::config {

/// Fills `out` (which holds the defaults) from the YAML map `root` read from `file`.
/// Throws ConfigError on a wrong type, an out-of-range value or an unknown key.
void load_node(const YAML::Node& root, const std::string& file, const std::function<void(Visitor&)>& body);

/// Where a file named by key `key` of a config file is: absolute as is; relative:
/// <dir of node_config_file>/file if it exists, else <repo_root>/file. Throws ConfigError
/// (naming `key` and the candidates tried) if neither exists. `node_config_file` may be empty
/// (defaults in use).
std::string resolve_relative_file(const std::string& key, const std::string& file, const std::string& node_config_file,
                                  const std::string& repo_root);

/// Parses `file` as YAML. Throws ConfigError for a missing or unreadable file, a directory,
/// a syntax error, an empty or comment-only file (`{}` is the explicit "all defaults"), a
/// root that is not a map, or a key repeated in one map.
YAML::Node parse_file(const std::filesystem::path& file);

/// The key of a config file that names its base file (docs/config.md): `base: other.yaml`,
/// relative to the directory of the file that names it.
inline constexpr std::string_view kBaseKey = "base";

/// `file` and the chain of base files it names, parsed, the root-most base first, each with
/// its `base` key removed and paired with its file name. Throws ConfigError (as parse_file;
/// a missing base file; a cycle).
std::vector<std::pair<YAML::Node, std::string>> parse_with_bases(const std::filesystem::path& file);

/// Loads a config struct T from `file`: defaults from T{}, then the keys of its base file
/// (recursively, if it names one with `base:`), then every key of the file itself, each file
/// checked against visit_config(Visitor&, T&) and named in the error of its own keys.
template <class T>
T load_file(const std::filesystem::path& file);

/// Runs T's cross-key rules (`check_config(const T&)`, if T has one) and reports a broken
/// one as a ConfigError naming `origin`.
template <class T>
void check_rules(const T& value, const std::string& origin) {
  if constexpr (requires(const T& t) { check_config(t); }) {
    try {
      check_config(value);
    } catch (const RuleViolation& r) {
      throw ConfigError(origin + ": key '" + r.key() + "': value '" + r.value() + "': expected " + r.expected());
    }
  }
}

template <class T>
T load_file(const std::filesystem::path& file) {
  T out{};
  for (const auto& [root, name] : parse_with_bases(file))
    load_node(root, name, [&out](Visitor& v) { visit_config(v, out); });
  check_rules(out, file.string());
  return out;
}

/// Checks `value` against T's schema as if it had been loaded (used for structs
/// built in code, e.g. by tuning). Throws ConfigError naming `origin`.
template <class T>
void validate(T& value, const std::string& origin);

}  // namespace antiswing::config

namespace antiswing::config {
template <class T>
void validate(T& value, const std::string& origin) {
  // Round-trip through an empty map: every key keeps its value, ranges are checked.
  YAML::Node empty(YAML::NodeType::Map);
  load_node(empty, origin, [&value](Visitor& v) { visit_config(v, value); });
  check_rules(value, origin);
}
}  // namespace antiswing::config
