#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "antiswing/config/doc_writer.hpp"
#include "antiswing/config/yaml_loader.hpp"
#include "antiswing/config/yaml_writer.hpp"

namespace antiswing::config {
namespace {

struct Inner {
  double gain = 1.0;
  std::array<double, 3> diag{1.0, 2.0, 3.0};
};
void visit_config(Visitor& v, Inner& c) {
  field(v, "gain", c.gain, {.unit = "1/s", .min = 0.0, .max = 10.0, .description = "a gain"});
  field(v, "diag", c.diag, {.unit = "-", .min = 0.0, .max = 100.0, .description = "diagonal"});
}

struct Event {
  double t = 0.0;
  std::string kind = "push";
};
void visit_config(Visitor& v, Event& c) {
  field(v, "t", c.t, {.unit = "s", .min = 0.0, .max = 1000.0, .description = "when"});
  v.choice("kind", c.kind, {"push", "wind"}, "what");
}

struct Sample {
  double mass = 1.5;
  int count = 3;
  std::uint64_t seed = 7;
  bool enabled = false;
  std::string name = "q450";
  Inner inner;
  std::vector<Event> events;
};
void visit_config(Visitor& v, Sample& c) {
  field(v, "mass", c.mass, {.unit = "kg", .min = 0.1, .max = 10.0, .description = "vehicle mass"});
  field(v, "count", c.count, {.min = 1, .max = 10, .description = "a count"});
  field(v, "seed", c.seed, {.description = "seed"});
  field(v, "enabled", c.enabled, "switch");
  field(v, "name", c.name, "name");
  field(v, "inner", c.inner, "nested");
  list(v, "events", c.events, "timeline");
}

class ConfigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("antiswing_config_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path write(const std::string& text) {
    auto p = dir_ / "c.yaml";
    std::ofstream(p) << text;
    return p;
  }
  std::string error_of(const std::string& text) {
    const auto p = write(text);
    try {
      (void)load_file<Sample>(p);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }
  std::filesystem::path dir_;
};

TEST_F(ConfigTest, LoadsValuesAndKeepsDefaults) {
  const auto s = load_file<Sample>(write(
      "mass: 2.5\nseed: 42\ninner: {gain: 3}\nevents:\n  - {t: 2.0, kind: wind}\n  - {t: 3.0}\n"));
  EXPECT_DOUBLE_EQ(s.mass, 2.5);
  EXPECT_EQ(s.count, 3);
  EXPECT_EQ(s.seed, 42u);
  EXPECT_DOUBLE_EQ(s.inner.gain, 3.0);
  EXPECT_DOUBLE_EQ(s.inner.diag[2], 3.0);
  ASSERT_EQ(s.events.size(), 2u);
  EXPECT_EQ(s.events[0].kind, "wind");
  EXPECT_EQ(s.events[1].kind, "push");
  EXPECT_DOUBLE_EQ(s.events[1].t, 3.0);
}

TEST_F(ConfigTest, MissingFileNamesTheFile) {
  try {
    (void)load_file<Sample>(dir_ / "nope.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected a readable YAML file"), std::string::npos) << e.what();
  }
}

TEST_F(ConfigTest, SyntaxErrorNamesLine) {
  const std::string e = error_of("mass: 1.0\ninner: {gain: [1, 2\n");
  EXPECT_NE(e.find("c.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("expected valid YAML"), std::string::npos) << e;
  EXPECT_NE(e.find("line "), std::string::npos) << e;
}

TEST_F(ConfigTest, UnknownKeyIsRejectedWithPath) {
  const std::string e = error_of("inner: {gian: 2}\n");
  EXPECT_NE(e.find("key 'inner.gian'"), std::string::npos) << e;
  EXPECT_NE(e.find("expected a known key"), std::string::npos) << e;
}

TEST_F(ConfigTest, WrongTypeIsRejected) {
  EXPECT_NE(error_of("mass: heavy\n").find("key 'mass': value 'heavy': expected a number"), std::string::npos);
  EXPECT_NE(error_of("count: 2.5\n").find("key 'count': value '2.5': expected an integer"), std::string::npos);
  EXPECT_NE(error_of("enabled: 3\n").find("expected true or false"), std::string::npos);
  EXPECT_NE(error_of("inner: 3\n").find("key 'inner': value '3': expected a map"), std::string::npos);
  EXPECT_NE(error_of("inner: {diag: [1, 2]}\n").find("expected a list of exactly 3 numbers"), std::string::npos);
  EXPECT_NE(error_of("events: [{kind: fan}]\n").find("key 'events[0].kind': value 'fan': expected one of {push, wind}"),
            std::string::npos);
}

TEST_F(ConfigTest, OutOfRangeIsRejectedWithUnit) {
  const std::string e = error_of("mass: 20\n");
  EXPECT_EQ(e, (dir_ / "c.yaml").string() + ": key 'mass': value '20': expected a number in [0.1, 10] kg");
  EXPECT_NE(error_of("inner: {diag: [1, -2, 3]}\n").find("key 'inner.diag[1]'"), std::string::npos);
  EXPECT_NE(error_of("seed: -1\n").find("key 'seed'"), std::string::npos);
  EXPECT_NE(error_of("mass: .nan\n").find("key 'mass'"), std::string::npos);
}

TEST_F(ConfigTest, ErrorIsOneLine) {
  for (const char* text : {"mass: 20\n", "x: 1\n", "mass: [\n", "mass: a\n"}) {
    const std::string e = error_of(text);
    ASSERT_FALSE(e.empty()) << text;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
}

TEST_F(ConfigTest, ValidateChecksValuesBuiltInCode) {
  Sample s;
  EXPECT_NO_THROW(validate(s, "code"));
  s.inner.gain = 11.0;
  EXPECT_THROW(validate(s, "code"), ConfigError);
}

TEST_F(ConfigTest, YamlWriterRoundTripsEveryKindOfKey) {
  Sample s;
  s.mass = 2.345678901;
  s.count = 9;
  s.seed = 123456789012345ULL;
  s.enabled = true;
  s.name = "a \"quoted\": name # not a comment\\ with\nnewline, 'single', [brackets], {braces}";
  s.inner.diag = {0.5, 1e-05, 99.0};
  s.events = {{.t = 1.5, .kind = "wind"}, {.t = 2.0, .kind = "push"}};
  const auto p = dir_ / "out.yaml";
  {
    std::ofstream os(p);
    write_yaml(os, s);
  }
  const auto back = load_file<Sample>(p);
  EXPECT_DOUBLE_EQ(back.mass, 2.345678901);
  EXPECT_EQ(back.count, 9);
  EXPECT_EQ(back.seed, 123456789012345ULL);
  EXPECT_TRUE(back.enabled);
  EXPECT_EQ(back.name, s.name);
  EXPECT_EQ(back.inner.diag, s.inner.diag);
  ASSERT_EQ(back.events.size(), 2u);
  EXPECT_EQ(back.events[0].kind, "wind");
  EXPECT_DOUBLE_EQ(back.events[1].t, 2.0);
}

TEST_F(ConfigTest, YamlWriterWritesAnEmptyListThatLoadsAsEmpty) {
  Sample s;
  std::ostringstream os;
  write_yaml(os, s);
  EXPECT_NE(os.str().find("events: []"), std::string::npos) << os.str();
  EXPECT_NE(os.str().find("diag: [1, 2, 3]"), std::string::npos) << os.str();
  const auto back = load_file<Sample>(write(os.str()));
  EXPECT_TRUE(back.events.empty());
}

TEST(DocWriter, ListsEveryKeyWithUnitAndRange) {
  std::ostringstream os;
  write_markdown<Sample>(os);
  const std::string doc = os.str();
  EXPECT_NE(doc.find("| `mass` | number | 1.5 | kg | [0.1, 10] | vehicle mass |"), std::string::npos) << doc;
  EXPECT_NE(doc.find("`inner.gain`"), std::string::npos);
  EXPECT_NE(doc.find("`events[].t`"), std::string::npos);
}

}  // namespace
}  // namespace antiswing::config
