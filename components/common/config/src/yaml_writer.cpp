#include "antiswing/config/yaml_writer.hpp"

#include <string>

#include <yaml-cpp/yaml.h>

namespace antiswing::config {
namespace {

/// Significant digits of a number in the written file.
constexpr int kDigits = 10;

/// Emits the keys it visits into one open YAML map.
class YamlWriter final : public Visitor {
 public:
  explicit YamlWriter(YAML::Emitter& out) : out_(out) {}
  void number(std::string_view key, double& v, const Meta&) override {
    out_ << YAML::Key << std::string(key) << YAML::Value << v;
  }
  void integer(std::string_view key, std::int64_t& v, const Meta&) override {
    out_ << YAML::Key << std::string(key) << YAML::Value << v;
  }
  void boolean(std::string_view key, bool& v, std::string_view) override {
    out_ << YAML::Key << std::string(key) << YAML::Value << YAML::TrueFalseBool << v;
  }
  void text(std::string_view key, std::string& v, std::string_view) override {
    out_ << YAML::Key << std::string(key) << YAML::Value << YAML::DoubleQuoted << v;
  }
  void choice(std::string_view key, std::string& v, const std::vector<std::string>&, std::string_view) override {
    out_ << YAML::Key << std::string(key) << YAML::Value << v;
  }
  void numbers(std::string_view key, std::vector<double>& v, std::size_t, const Meta&) override {
    out_ << YAML::Key << std::string(key) << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (double d : v) out_ << d;
    out_ << YAML::EndSeq;
  }
  void texts(std::string_view key, std::vector<std::string>& v, std::string_view) override {
    out_ << YAML::Key << std::string(key) << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& t : v) out_ << YAML::DoubleQuoted << t;
    out_ << YAML::EndSeq;
  }
  void section(std::string_view key, std::string_view, const std::function<void(Visitor&)>& body) override {
    out_ << YAML::Key << std::string(key) << YAML::Value << YAML::BeginMap;
    YamlWriter inner(out_);
    body(inner);
    out_ << YAML::EndMap;
  }
  void list(std::string_view key, std::string_view, const std::function<std::size_t()>& size,
            const std::function<void(std::size_t)>&,
            const std::function<void(Visitor&, std::size_t)>& element) override {
    const std::size_t n = size();
    out_ << YAML::Key << std::string(key) << YAML::Value;
    if (n == 0) {
      out_ << YAML::Flow << YAML::BeginSeq << YAML::EndSeq;
      return;
    }
    out_ << YAML::BeginSeq;
    for (std::size_t i = 0; i < n; ++i) {
      out_ << YAML::BeginMap;
      YamlWriter inner(out_);
      element(inner, i);
      out_ << YAML::EndMap;
    }
    out_ << YAML::EndSeq;
  }

 private:
  YAML::Emitter& out_;
};

}  // namespace

void write_yaml(std::ostream& os, const std::function<void(Visitor&)>& body) {
  YAML::Emitter out(os);
  out.SetDoublePrecision(kDigits);
  out << YAML::BeginMap;
  YamlWriter w(out);
  body(w);
  out << YAML::EndMap;
  os << "\n";
}

}  // namespace antiswing::config
