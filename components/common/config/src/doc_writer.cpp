#include "antiswing/config/doc_writer.hpp"

#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace antiswing::config {
namespace {

std::string range(const Meta& m) {
  if (!m.allowed.empty()) return fmt::format("{{{}}}", fmt::join(m.allowed, ", "));
  const bool lo = std::isfinite(m.min), hi = std::isfinite(m.max);
  if (lo && hi) return fmt::format("[{}, {}]", m.min, m.max);
  if (lo) return fmt::format(">= {}", m.min);
  if (hi) return fmt::format("<= {}", m.max);
  return "any";
}

class DocWriter final : public Visitor {
 public:
  DocWriter(std::ostream& os, std::string prefix) : os_(os), prefix_(std::move(prefix)) {}

  void number(std::string_view key, double& v, const Meta& m) override {
    row(key, "number", fmt::format("{}", v), m.unit, range(m), m.description);
  }
  void integer(std::string_view key, std::int64_t& v, const Meta& m) override {
    row(key, "integer", fmt::format("{}", v), m.unit, range(m), m.description);
  }
  void boolean(std::string_view key, bool& v, std::string_view d) override {
    row(key, "bool", v ? "true" : "false", "", "true, false", d);
  }
  void text(std::string_view key, std::string& v, std::string_view d) override {
    row(key, "string", v.empty() ? "\"\"" : v, "", "any", d);
  }
  void choice(std::string_view key, std::string& v, const std::vector<std::string>& allowed,
              std::string_view d) override {
    row(key, "string", v, "", fmt::format("{}", fmt::join(allowed, ", ")), d);
  }
  void numbers(std::string_view key, std::vector<double>& v, std::size_t n, const Meta& m) override {
    row(key, n ? fmt::format("{} numbers", n) : "list of numbers", fmt::format("[{}]", fmt::join(v, ", ")), m.unit,
        range(m), m.description);
  }
  void section(std::string_view key, std::string_view, const std::function<void(Visitor&)>& body) override {
    DocWriter inner(os_, path(key));
    body(inner);
  }
  void list(std::string_view key, std::string_view d, const std::function<std::size_t()>&,
            const std::function<void(std::size_t)>& resize,
            const std::function<void(Visitor&, std::size_t)>& element) override {
    row(key, "list of maps", "", "", "", d);
    resize(1);  // document the element schema from one default element
    DocWriter inner(os_, path(key) + "[]");
    element(inner, 0);
  }

 private:
  std::string path(std::string_view key) const {
    return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
  }
  void row(std::string_view key, std::string_view type, const std::string& def, std::string_view unit,
           const std::string& rng, std::string_view desc) {
    os_ << fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", path(key), type, def, unit.empty() ? "-" : unit, rng,
                       desc);
  }
  std::ostream& os_;
  std::string prefix_;
};

}  // namespace

void write_markdown(std::ostream& os, const std::function<void(Visitor&)>& body) {
  os << "| key | type | default | unit | range | description |\n|---|---|---|---|---|---|\n";
  DocWriter w(os, "");
  body(w);
}

}  // namespace antiswing::config
