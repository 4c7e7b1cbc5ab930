#include "monitor_common/options.h"

#include <gtest/gtest.h>

namespace monitor_common {
namespace {

struct Inner {
  double gain = 1.5;  // [-]
  std::vector<double> xyz = {0, 0, 0};
  template <class V>
  void Visit(V& v) {
    v("gain", gain);
    v("xyz", xyz);
  }
  std::string Validate() const {
    return Check().Positive("gain", gain).Size("xyz", xyz.size(), 3).error();
  }
};

struct Outer {
  double radius_m = 0.25;
  int count = 3;
  bool enabled = true;
  std::string mode = "rotating";
  Inner inner;
  template <class V>
  void Visit(V& v) {
    v("radius_m", radius_m);
    v("count", count);
    v("enabled", enabled);
    v("mode", mode);
    v("inner", inner);
  }
  std::string Validate() const {
    return Check()
        .Positive("radius_m", radius_m)
        .InRange("count", count, 1, 10)
        .OneOf("mode", mode, {"rotating", "fixed"})
        .Nested("inner", inner.Validate())
        .error();
  }
};

std::string ErrorOf(const std::string& yaml) {
  try {
    OptionsFromYaml<Outer>(YAML::Load(yaml), "test.yaml");
  } catch (const OptionsError& e) {
    return e.what();
  }
  return "";
}

TEST(OptionsTest, DefaultsWhenEmpty) {
  const Outer o = OptionsFromYaml<Outer>(YAML::Load("{}"), "test.yaml");
  EXPECT_DOUBLE_EQ(o.radius_m, 0.25);
  EXPECT_EQ(o.count, 3);
  EXPECT_DOUBLE_EQ(o.inner.gain, 1.5);
}

TEST(OptionsTest, ReadsValuesAndNested) {
  const Outer o = OptionsFromYaml<Outer>(
      YAML::Load(
          "radius_m: 0.5\ncount: 4\nenabled: false\nmode: fixed\ninner: {gain: 2, xyz: [1, 2, 3]}"),
      "test.yaml");
  EXPECT_DOUBLE_EQ(o.radius_m, 0.5);
  EXPECT_EQ(o.count, 4);
  EXPECT_FALSE(o.enabled);
  EXPECT_EQ(o.mode, "fixed");
  EXPECT_DOUBLE_EQ(o.inner.gain, 2.0);
  EXPECT_DOUBLE_EQ(o.inner.xyz[2], 3.0);
}

TEST(OptionsTest, UnknownKeyIsAnErrorNamingTheKeyPath) {
  EXPECT_NE(ErrorOf("radius: 0.5").find("unknown key 'radius'"), std::string::npos);
  EXPECT_NE(ErrorOf("inner: {gian: 2}").find("unknown key 'inner.gian'"), std::string::npos);
}

TEST(OptionsTest, WrongTypeIsAnError) {
  EXPECT_NE(ErrorOf("radius_m: abc").find("radius_m: expected a number"), std::string::npos);
  EXPECT_NE(ErrorOf("count: 2.5").find("count: expected an integer"), std::string::npos);
  EXPECT_NE(ErrorOf("enabled: maybe").find("enabled: expected a boolean"), std::string::npos);
  EXPECT_NE(ErrorOf("inner: 3").find("inner: expected a map"), std::string::npos);
  EXPECT_NE(ErrorOf("inner: {xyz: 1}").find("inner.xyz: expected a list"), std::string::npos);
}

TEST(OptionsTest, InvalidValueNamesKeyAndRange) {
  EXPECT_EQ(ErrorOf("radius_m: -1"), "test.yaml: radius_m: must be > 0 (got -1)");
  EXPECT_EQ(ErrorOf("count: 0"), "test.yaml: count: must be in [1, 10] (got 0)");
  EXPECT_EQ(ErrorOf("mode: spinning"),
            "test.yaml: mode: must be one of rotating|fixed (got 'spinning')");
  EXPECT_EQ(ErrorOf("inner: {gain: 0}"), "test.yaml: inner.gain: must be > 0 (got 0)");
  EXPECT_EQ(ErrorOf("inner: {xyz: [1, 2]}"), "test.yaml: inner.xyz: must have 3 values (got 2)");
}

TEST(OptionsTest, NanIsRejected) {
  EXPECT_NE(ErrorOf("radius_m: .nan").find("radius_m: must be > 0"), std::string::npos);
}

TEST(OptionsTest, ListsKeysAndRoundTripsThroughYaml) {
  const std::vector<std::string> keys = ListKeys<Outer>();
  const std::vector<std::string> expected = {"radius_m", "count",      "enabled",
                                             "mode",     "inner.gain", "inner.xyz"};
  EXPECT_EQ(keys, expected);
  Outer o;
  o.radius_m = 0.75;
  o.inner.xyz = {4, 5, 6};
  const Outer back = OptionsFromYaml<Outer>(YAML::Load(OptionsToYaml(o)), "roundtrip");
  EXPECT_DOUBLE_EQ(back.radius_m, 0.75);
  EXPECT_DOUBLE_EQ(back.inner.xyz[1], 5.0);
}

TEST(OptionsTest, FileErrors) {
  try {
    LoadYamlFile("/nonexistent/x.yaml");
    FAIL();
  } catch (const OptionsError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/x.yaml: cannot open file");
  }
}

}  // namespace
}  // namespace monitor_common
