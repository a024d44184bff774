#pragma once
/// Writes a config struct as YAML through its visit_config schema (the inverse of
/// load_file in yaml_loader.hpp), so that a struct built in code (e.g. tuned gains) can be
/// saved and loaded again. Emitted with yaml-cpp's YAML::Emitter: strings are quoted and
/// escaped as YAML needs, numbers keep 10 significant digits, lists of numbers are one
/// flow sequence per key.
#include <functional>
#include <ostream>

#include "antiswing/config/schema.hpp"

namespace antiswing::config {

/// Writes every key visited by `body` as block YAML.
void write_yaml(std::ostream& os, const std::function<void(Visitor&)>& body);

template <class T>
void write_yaml(std::ostream& os, T& value) {
  write_yaml(os, [&value](Visitor& v) { visit_config(v, value); });
}

}  // namespace antiswing::config
