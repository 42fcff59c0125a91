// Options read from YAML, near-miss errors, overrides and round trips.
#include "core/config.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

namespace g2dp {
namespace {

struct InnerOptions {
  double scale = 0.5;
  std::vector<int> window = {8, 9};
  bool enabled = true;
  std::string mode = "grid";
  template <typename V>
  void Visit(V& v) {
    v("scale", scale, "guidance scale lambda");
    v("window", window, "solver steps with guidance");
    v("enabled", enabled, "apply guidance");
    v("mode", mode, "guidance mode");
  }
  bool IsValid(std::string* error) const {
    if (scale < 0.0) {
      *error = "scale must be >= 0, got " + std::to_string(scale);
      return false;
    }
    return true;
  }
};

struct OuterOptions {
  int steps = 10;
  InnerOptions guidance;
  template <typename V>
  void Visit(V& v) {
    v("steps", steps, "solver steps");
    v("guidance", guidance, "guidance options");
  }
};

std::string ErrorOf(const std::string& yaml) {
  try {
    ReadOptions<OuterOptions>(ConfigNode::FromString(yaml, "test.yaml"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

bool HasText(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

TEST(ConfigTest, ReadsNestedOptionsOverDefaults) {
  const OuterOptions o = ReadOptions<OuterOptions>(ConfigNode::FromString(
      "steps: 5\nguidance:\n  scale: 0.25\n  window: [7]\n  mode: sparse\n"));
  EXPECT_EQ(o.steps, 5);
  EXPECT_DOUBLE_EQ(o.guidance.scale, 0.25);
  EXPECT_EQ(o.guidance.window, std::vector<int>({7}));
  EXPECT_EQ(o.guidance.mode, "sparse");
  EXPECT_TRUE(o.guidance.enabled);  // default kept
  const OuterOptions defaults = ReadOptions<OuterOptions>(ConfigNode::FromString(""));
  EXPECT_EQ(defaults.steps, 10);
  EXPECT_EQ(defaults.guidance.window, std::vector<int>({8, 9}));
}

TEST(ConfigTest, UnknownKeySuggestsNearMiss) {
  const std::string error = ErrorOf("guidance:\n  scael: 0.3\n");
  EXPECT_TRUE(HasText(error, "did you mean 'scale'")) << error;
  EXPECT_TRUE(HasText(error, "guidance.scael")) << error;
  EXPECT_TRUE(HasText(error, "test.yaml")) << error;
  EXPECT_TRUE(HasText(error, "known: enabled, mode, scale, window")) << error;
  EXPECT_FALSE(HasText(ErrorOf("zzzzzzzz: 1\n"), "did you mean"));
  EXPECT_FALSE(ErrorOf("zzzzzzzz: 1\n").empty());
}

TEST(ConfigTest, WrongTypeNamesPathAndValue) {
  const std::string error = ErrorOf("steps: abc\n");
  EXPECT_TRUE(HasText(error, "field 'steps'")) << error;
  EXPECT_TRUE(HasText(error, "abc")) << error;
  const std::string nested = ErrorOf("guidance:\n  window: [1, x]\n");
  EXPECT_TRUE(HasText(nested, "guidance.window")) << nested;
  EXPECT_FALSE(ErrorOf("guidance: 3\n").empty());
}

TEST(ConfigTest, IsValidFailureIsRaised) {
  const std::string error = ErrorOf("guidance:\n  scale: -1\n");
  EXPECT_TRUE(HasText(error, "scale must be >= 0")) << error;
  EXPECT_TRUE(HasText(error, "guidance")) << error;
}

TEST(ConfigTest, WriteOptionsRoundTrip) {
  OuterOptions o;
  o.steps = 3;
  o.guidance.scale = 0.125;
  o.guidance.window = {1, 2, 3};
  o.guidance.enabled = false;
  o.guidance.mode = "sparse";
  const std::string yaml = YAML::Dump(WriteOptions(o));
  const OuterOptions back = ReadOptions<OuterOptions>(ConfigNode::FromString(yaml));
  EXPECT_EQ(back.steps, 3);
  EXPECT_DOUBLE_EQ(back.guidance.scale, 0.125);
  EXPECT_EQ(back.guidance.window, std::vector<int>({1, 2, 3}));
  EXPECT_FALSE(back.guidance.enabled);
  EXPECT_EQ(back.guidance.mode, "sparse");
}

TEST(ConfigTest, DescribeOptionsListsDefaults) {
  const std::vector<std::string> lines = DescribeOptions(OuterOptions());
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_TRUE(HasText(lines[0], "steps = 10")) << lines[0];
  EXPECT_TRUE(HasText(lines[1], "guidance.scale = 0.5")) << lines[1];
  EXPECT_TRUE(HasText(lines[1], "guidance scale lambda")) << lines[1];
  EXPECT_TRUE(HasText(lines[2], "guidance.window = [8, 9]")) << lines[2];
}

TEST(ConfigTest, OverridesParseYamlValuesAndCreateMaps) {
  ConfigNode node = ConfigNode::FromString("guidance:\n  scale: 0.5\n", "base.yaml");
  node.ApplyOverrides({"guidance.scale=0.75", "guidance.window=[1,2]", "guidance.enabled=false",
                       "guidance.mode=sparse", "steps=4"});
  const OuterOptions o = ReadOptions<OuterOptions>(node);
  EXPECT_DOUBLE_EQ(o.guidance.scale, 0.75);
  EXPECT_EQ(o.guidance.window, std::vector<int>({1, 2}));
  EXPECT_FALSE(o.guidance.enabled);
  EXPECT_EQ(o.guidance.mode, "sparse");
  EXPECT_EQ(o.steps, 4);
  node.ApplyOverride("a.b.c=grid");
  ASSERT_TRUE(node.Has("a"));
  ASSERT_TRUE(node.Child("a").Child("b").Has("c"));
  EXPECT_EQ(node.Child("a").Child("b").yaml()["c"].as<std::string>(), "grid");
  EXPECT_EQ(node.Child("a").Child("b").path(), "a.b");
  ConfigNode empty;
  empty.ApplyOverride("x.y=1");
  EXPECT_EQ(empty.Child("x").yaml()["y"].as<int>(), 1);
}

TEST(ConfigTest, BadOverridesAreErrors) {
  ConfigNode node = ConfigNode::FromString("steps: 3\n");
  EXPECT_THROW(node.ApplyOverride("guidance.scale"), ConfigError);
  EXPECT_THROW(node.ApplyOverride("=3"), ConfigError);
  EXPECT_THROW(node.ApplyOverride("a..b=3"), ConfigError);
  try {
    node.ApplyOverride("steps.inner=1");  // steps is a scalar
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(HasText(e.what(), "steps")) << e.what();
  }
  try {
    node.ApplyOverride("no_equals_sign");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(HasText(e.what(), "no_equals_sign")) << e.what();
  }
}

TEST(ConfigTest, NodeAccessors) {
  const ConfigNode node = ConfigNode::FromString("zeta: 1\nalpha:\n  x: 2\nmid: 3\n", "f.yaml");
  EXPECT_EQ(node.Keys(), std::vector<std::string>({"zeta", "alpha", "mid"}));
  EXPECT_TRUE(node.Has("alpha"));
  EXPECT_FALSE(node.Has("beta"));
  const ConfigNode absent = node.Child("beta");
  EXPECT_TRUE(absent.IsMap());
  EXPECT_TRUE(absent.Keys().empty());
  EXPECT_EQ(absent.path(), "beta");
  // Where names the key's line (1-based).
  EXPECT_EQ(node.Child("alpha").Where("x"), "f.yaml:3: field 'alpha.x'");
  EXPECT_EQ(node.Where("mid"), "f.yaml:4: field 'mid'");
  EXPECT_EQ(node.LineOf("zeta"), 1);
  EXPECT_EQ(absent.Where("x"), "f.yaml: field 'beta.x'");  // not in the text: no line
  EXPECT_EQ(node.Child("alpha").source(), "f.yaml");
  EXPECT_FALSE(node.Child("zeta").Has("anything"));  // a scalar has no children
}

TEST(ConfigTest, FileErrorsNameTheFile) {
  try {
    ConfigNode::FromFile("/nonexistent/dir/missing.yaml");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(HasText(e.what(), "/nonexistent/dir/missing.yaml")) << e.what();
  }
  const std::string path = testing::TempDir() + "g2dp_bad_config.yaml";
  {
    std::ofstream out(path);
    out << "a: [1, 2\nb: {\n";
  }
  try {
    ConfigNode::FromFile(path);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(HasText(e.what(), path)) << e.what();
    EXPECT_TRUE(HasText(e.what(), "malformed")) << e.what();
  }
  {
    std::ofstream out(path);
    out << "steps: 7\n";
  }
  const ConfigNode good = ConfigNode::FromFile(path);
  EXPECT_EQ(good.source(), path);
  EXPECT_EQ(ReadOptions<OuterOptions>(good).steps, 7);
  std::remove(path.c_str());
  // A non-map document loads, but cannot be read as options.
  const ConfigNode list = ConfigNode::FromString("- 1\n- 2\n", "list.yaml");
  EXPECT_FALSE(list.IsMap());
  EXPECT_THROW(ReadOptions<OuterOptions>(list), ConfigError);
}

}  // namespace
}  // namespace g2dp
