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

enum class Mode { kFast, kSafe };
constexpr std::array<EnumName<Mode>, 2> kModeNames{{{Mode::kFast, "fast"}, {Mode::kSafe, "safe"}}};

struct Sample {
  double mass = 1.5;
  double sign = 1.0;
  Mode mode = Mode::kSafe;
  int count = 3;
  std::uint64_t seed = 7;
  bool enabled = false;
  std::string name = "q450";
  Inner inner;
  std::vector<Event> events;
};
void visit_config(Visitor& v, Sample& c) {
  field(v, "mass", c.mass, {.unit = "kg", .min = 0.1, .max = 10.0, .description = "vehicle mass"});
  field(v, "sign", c.sign, {.unit = "-", .description = "a sign", .allowed = kSigns});
  choice(v, "mode", c.mode, kModeNames, "how");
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
  const auto s = load_file<Sample>(
      write("mass: 2.5\nseed: 42\ninner: {gain: 3}\nevents:\n  - {t: 2.0, kind: wind}\n  - {t: 3.0}\n"));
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

TEST_F(ConfigTest, ASetConstraintAcceptsOnlyItsValues) {
  EXPECT_EQ(load_file<Sample>(write("sign: -1\n")).sign, -1.0);
  EXPECT_EQ(load_file<Sample>(write("sign: 1.0\n")).sign, 1.0);
  EXPECT_EQ(error_of("sign: 0.5\n"), (dir_ / "c.yaml").string() + ": key 'sign': value '0.5': expected one of {-1, 1}");
  EXPECT_NE(error_of("sign: 0\n").find("expected one of {-1, 1}"), std::string::npos);
  Sample s;
  s.sign = 0.0;
  EXPECT_THROW(validate(s, "code"), ConfigError);
}

TEST_F(ConfigTest, AnEnumOptionIsConvertedAtLoadAndUnknownNamesRejected) {
  EXPECT_EQ(load_file<Sample>(write("mode: fast\n")).mode, Mode::kFast);
  EXPECT_EQ(load_file<Sample>(write("mass: 2\n")).mode, Mode::kSafe);
  EXPECT_EQ(error_of("mode: quick\n"),
            (dir_ / "c.yaml").string() + ": key 'mode': value 'quick': expected one of {fast, safe}");
  EXPECT_EQ(name_of(Mode::kFast, kModeNames), "fast");
  Sample s;
  s.mode = Mode::kFast;
  std::ostringstream doc;
  write_markdown<Sample>(doc);
  EXPECT_NE(doc.str().find("| `mode` | string | safe | - | fast, safe | how |"), std::string::npos) << doc.str();
  EXPECT_NE(doc.str().find("| `sign` | number | 1 | - | {-1, 1} | a sign |"), std::string::npos) << doc.str();
}

TEST_F(ConfigTest, ADirectoryIsAnError) {
  try {
    (void)load_file<Sample>(dir_);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              dir_.string() + ": key '<file>': value '" + dir_.string() + "': expected a YAML file, not a directory");
  }
}

TEST_F(ConfigTest, ARepeatedKeyIsAnError) {
  EXPECT_EQ(error_of("mass: 2\ncount: 4\nmass: 3\n"),
            (dir_ / "c.yaml").string() + ": key 'mass': value '3': expected each key once (repeated at line 3)");
  EXPECT_NE(error_of("inner: {gain: 1, gain: 2}\n").find("key 'inner.gain': value '2': expected each key once"),
            std::string::npos);
  EXPECT_NE(error_of("events:\n  - {t: 1, t: 2}\n").find("key 'events[0].t'"), std::string::npos);
}

TEST_F(ConfigTest, AnEmptyOrCommentOnlyFileIsAnErrorAndBracesMeanDefaults) {
  for (const char* text : {"", "\n\n", "# only a comment\n  # and another\n", "---\n"}) {
    const std::string e = error_of(text);
    EXPECT_NE(e.find("key '<root>': value '<empty>': expected a map of keys (the file is empty or only comments; "
                     "write {} for all defaults)"),
              std::string::npos)
        << "[" << text << "] " << e;
  }
  const auto s = load_file<Sample>(write("{}  # every key at its default\n"));
  EXPECT_DOUBLE_EQ(s.mass, 1.5);
}

TEST_F(ConfigTest, ABaseFileIsLoadedFirstAndTheFileOverridesItsKeys) {
  std::filesystem::create_directories(dir_ / "sub");
  std::ofstream(dir_ / "root.yaml") << "mass: 2.0\ncount: 5\ninner: {gain: 4, diag: [5, 6, 7]}\nevents: [{t: 1}]\n";
  std::ofstream(dir_ / "sub" / "mid.yaml") << "base: ../root.yaml\ncount: 6\n";
  std::ofstream(dir_ / "sub" / "leaf.yaml") << "base: mid.yaml  # relative to this file\ninner: {gain: 9}\n";
  const auto s = load_file<Sample>(dir_ / "sub" / "leaf.yaml");
  EXPECT_DOUBLE_EQ(s.mass, 2.0);           // from root
  EXPECT_EQ(s.count, 6);                   // from mid
  EXPECT_DOUBLE_EQ(s.inner.gain, 9.0);     // from leaf
  EXPECT_DOUBLE_EQ(s.inner.diag[1], 6.0);  // a section is merged key by key
  ASSERT_EQ(s.events.size(), 1u);
}

TEST_F(ConfigTest, ABaseErrorNamesTheFileOfTheKey) {
  std::ofstream(dir_ / "base.yaml") << "mass: 20\n";
  std::ofstream(dir_ / "a.yaml") << "base: base.yaml\ncount: 2\n";
  try {
    (void)load_file<Sample>(dir_ / "a.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind((dir_ / "base.yaml").string() + ": key 'mass'", 0), 0u) << e.what();
  }
  std::ofstream(dir_ / "b.yaml") << "base: nope.yaml\n";
  EXPECT_NE(error_of("base: nope.yaml\n").find("key 'base': value 'nope.yaml': expected an existing base file"),
            std::string::npos);
  std::ofstream(dir_ / "x.yaml") << "base: y.yaml\n";
  std::ofstream(dir_ / "y.yaml") << "base: x.yaml\n";
  try {
    (void)load_file<Sample>(dir_ / "x.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("expected a chain of bases without a cycle"), std::string::npos) << e.what();
  }
  EXPECT_NE(error_of("base: [a, b]\n").find("expected the path of a base file"), std::string::npos);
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
