#include <gtest/gtest.h>

#include <limits>

#include <filesystem>
#include <fstream>

#include "core/common/yaml_params.h"

namespace parallax {
namespace {

enum class Mode { kA, kB };

struct Inner {
  double gain = 2.0;
  std::vector<double> axis = {1, 0, 0};
  void visit(ParamVisitor& v) {
    v.value("gain", gain);
    v.value("axis", axis);
  }
  void validate() const {
    checkPositive("gain", gain);
    checkSize("axis", axis.size(), 3);
  }
};

struct Item {
  std::string file;
  void visit(ParamVisitor& v) { v.value("file", file); }
  void validate() const {}
};

struct Outer {
  int count = 3;
  bool enabled = true;
  std::string name = "x";
  Mode mode = Mode::kA;
  Inner inner;
  std::vector<Item> items;
  void visit(ParamVisitor& v) {
    v.value("count", count);
    v.value("enabled", enabled);
    v.value("name", name);
    visitEnum(v, "mode", mode, {{"a", Mode::kA}, {"b", Mode::kB}});
    visitGroup(v, "inner", inner);
    visitList(v, "items", items);
  }
  void validate() const {
    checkRange("count", count, 0, 10);
    inner.validate();
  }
};

TEST(ParamsTest, MissingKeysKeepTheirDefaults) {
  const auto p = readParams<Outer>(ParamDocument::fromString("count: 5\n"));
  EXPECT_EQ(p.count, 5);
  EXPECT_TRUE(p.enabled);
  EXPECT_DOUBLE_EQ(p.inner.gain, 2.0);
}

TEST(ParamsTest, ReadsNestedGroupsListsAndEnums) {
  const auto p = readParams<Outer>(ParamDocument::fromString(
      "mode: b\ninner: {gain: 4.5, axis: [0, 1, 0]}\nitems:\n  - file: a.obj\n  - file: b.obj\n"));
  EXPECT_EQ(p.mode, Mode::kB);
  EXPECT_DOUBLE_EQ(p.inner.gain, 4.5);
  EXPECT_EQ(p.inner.axis, (std::vector<double>{0, 1, 0}));
  ASSERT_EQ(p.items.size(), 2u);
  EXPECT_EQ(p.items[1].file, "b.obj");
}

TEST(ParamsTest, UnknownKeyIsAnErrorNamingItsFullPath) {
  try {
    readParams<Outer>(ParamDocument::fromString("inner: {gian: 1}\n", "test.yaml"));
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("test.yaml: inner.gian: unknown key"), std::string::npos) << e.what();
  }
}

TEST(ParamsTest, UnknownKeyInsideAListElementIsAnError) {
  EXPECT_THROW(readParams<Outer>(ParamDocument::fromString("items:\n  - {file: a, up: z}\n")), ConfigError);
}

TEST(ParamsTest, WrongTypeIsAnError) {
  try {
    readParams<Outer>(ParamDocument::fromString("count: many\n"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("count: 'many' is not an integer"), std::string::npos) << e.what();
  }
}

TEST(ParamsTest, OutOfRangeValueIsAnErrorFromValidate) {
  try {
    readParams<Outer>(ParamDocument::fromString("count: 11\n"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("count = 11"), std::string::npos) << e.what();
  }
}

TEST(ParamsTest, UnknownEnumNameListsTheAcceptedOnes) {
  try {
    readParams<Outer>(ParamDocument::fromString("mode: c\n"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("expected one of 'a' 'b'"), std::string::npos) << e.what();
  }
}

TEST(ParamsTest, MalformedYamlIsAnErrorWithTheLine) {
  try {
    ParamDocument::fromString("a: [1, 2\nb: 3\n", "bad.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml: invalid YAML at line"), std::string::npos) << e.what();
  }
}

TEST(ParamsTest, OverridesReplaceNestedValues) {
  ParamDocument doc = ParamDocument::fromString("inner: {gain: 1}\n");
  doc.set("inner.gain=7.5");
  doc.set("count=2");
  const auto p = readParams<Outer>(doc);
  EXPECT_DOUBLE_EQ(p.inner.gain, 7.5);
  EXPECT_EQ(p.count, 2);
}

TEST(ParamsTest, MalformedOverrideIsAnError) {
  ParamDocument doc;
  EXPECT_THROW(doc.set("no_equals_sign"), ConfigError);
  EXPECT_THROW(doc.set("=3"), ConfigError);
  doc.set("inner.nope=3");
  EXPECT_THROW(readParams<Outer>(doc), ConfigError);
}

TEST(ParamsTest, WrittenParamsReadBackEqual) {
  Outer p;
  p.count = 7;
  p.mode = Mode::kB;
  p.inner.gain = 0.25;
  p.items = {{"x.obj"}, {"y.ply"}};
  const Outer q = readParams<Outer>(ParamDocument::fromString(writeParams(p)));
  EXPECT_EQ(q.count, 7);
  EXPECT_EQ(q.mode, Mode::kB);
  EXPECT_DOUBLE_EQ(q.inner.gain, 0.25);
  ASSERT_EQ(q.items.size(), 2u);
  EXPECT_EQ(q.items[0].file, "x.obj");
}

// Ranges declared once, beside the names: a nested group, a list and a bound set by another
// field (the only thing validate() still says).
struct Limb {
  double length_m = 1.0;
  void visit(ParamVisitor& v) { v.value("length_m", length_m, ParamRange::positive()); }
  void validate() const {}
};
struct Body {
  int legs = 4;
  double min_speed_mps = 0.1, max_speed_mps = 1.0;
  std::uint64_t seed = 3;
  Limb tail;
  std::vector<Limb> arms{Limb{}, Limb{}};
  void visit(ParamVisitor& v) {
    v.value("legs", legs, ParamRange::between(0, 8));
    v.value("min_speed_mps", min_speed_mps, ParamRange::nonNegative());
    v.value("max_speed_mps", max_speed_mps, ParamRange::positive());
    v.value("seed", seed, ParamRange::between(1, 100));
    visitGroup(v, "tail", tail);
    visitList(v, "arms", arms);
  }
  void validate() const { checkThat(min_speed_mps <= max_speed_mps, "min_speed_mps", "must not exceed max_speed_mps"); }
};

std::string validationError(const Body& b) {
  try {
    validateParams(b);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return {};
}

TEST(ParamsTest, DeclaredRangesAreCheckedWithTheirFullPath) {
  EXPECT_EQ(validationError(Body{}), "");
  Body b;
  b.legs = 9;
  EXPECT_EQ(validationError(b), "legs = 9: must be within [0, 8]");
  b = Body{};
  b.tail.length_m = 0.0;
  EXPECT_EQ(validationError(b), "tail.length_m = 0: must be positive");
  b = Body{};
  b.arms[1].length_m = -1.0;
  EXPECT_EQ(validationError(b), "arms[1].length_m = -1: must be positive");
  b = Body{};
  b.max_speed_mps = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(validationError(b).find("max_speed_mps"), std::string::npos) << "NaN is outside every range";
  b = Body{};
  b.seed = 0;
  EXPECT_EQ(validationError(b), "seed = 0: must be within [1, 100]");
  b = Body{};
  b.min_speed_mps = 2.0;
  EXPECT_EQ(validationError(b), "min_speed_mps: must not exceed max_speed_mps") << "validate() after the ranges";
  // Loading holds the ranges too; writing and reading do not see them.
  EXPECT_THROW(readParams<Body>(ParamDocument::fromString("tail: {length_m: -2}\n")), ConfigError);
  EXPECT_EQ(readParams<Body>(ParamDocument::fromString(writeParams(Body{}))).legs, 4);
}

TEST(ParamsTest, MissingFileIsAFileError) {
  EXPECT_THROW(ParamDocument::fromFile("/nonexistent/config.yaml"), FileError);
}

}  // namespace
}  // namespace parallax
