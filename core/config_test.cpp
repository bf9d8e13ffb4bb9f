#include "core/config.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/test_support.hpp"

namespace mcvo {
namespace {

struct Opts {
  double speed = 10;
  int count = 3;
  bool flag = false;
  std::string mode = "a";
  std::vector<double> v = {1, 2};
  double inner = 0.5;
};

void read_opts(ConfigReader& r, Opts& o) {
  r.read("speed", o.speed, "speed in m/s", 0, 50);
  r.read("count", o.count, "how many", 1, 10);
  r.read("flag", o.flag, "a switch");
  r.read("mode", o.mode, "the mode", {"a", "b"});
  r.read("v", o.v, "two numbers", 2, 2);
  ConfigReader c = r.child("sub", "a nested map");
  c.read("inner", o.inner, "inner value", 0, 1);
  c.finish();
  r.finish();
}

Opts parse(const std::string& text, const std::vector<std::string>& sets = {}) {
  YAML::Node n = parse_yaml_string(text, "test.yaml");
  apply_overrides(n, sets);
  ConfigReader r(n, "test.yaml");
  Opts o;
  read_opts(r, o);
  return o;
}

TEST(Config, ReadsValuesAndKeepsDefaults) {
  const Opts o = parse("speed: 12.5\nmode: b\nsub:\n  inner: 0.25\n");
  EXPECT_EQ(o.speed, 12.5);
  EXPECT_EQ(o.count, 3);
  EXPECT_EQ(o.mode, "b");
  EXPECT_EQ(o.inner, 0.25);
}

TEST(Config, OverridesWinAndCreateMaps) {
  const Opts o = parse("speed: 12.5\n", {"speed=3", "sub.inner=0.75", "v=[4, 5]"});
  EXPECT_EQ(o.speed, 3);
  EXPECT_EQ(o.inner, 0.75);
  EXPECT_EQ(o.v, (std::vector<double>{4, 5}));
  test::expect_input_error([] { parse("", {"speed"}); }, {"--set", "key.path=value"});
  test::expect_input_error([] { parse("", {"sub.bogus=1"}); }, {"sub.bogus", "unknown key"});
}

TEST(Config, ErrorsNameFileLineKeyAndExpectation) {
  test::expect_input_error([] { parse("count: 2\nspeed: 99\n"); }, {"test.yaml:2", "speed", "[0, 50]"});
  test::expect_input_error([] { parse("speed: fast\n"); }, {"test.yaml:1", "speed", "number"});
  test::expect_input_error([] { parse("count: 2.5\n"); }, {"count", "integer"});
  test::expect_input_error([] { parse("mode: c\n"); }, {"mode", "a|b"});
  test::expect_input_error([] { parse("v: [1]\n"); }, {"v", "expected 2"});
  test::expect_input_error([] { parse("speed: .nan\n"); }, {"speed", "finite"});
  test::expect_input_error([] { parse("speed: 1\nsped: 2\n"); }, {"test.yaml:2", "sped", "unknown key"});
  test::expect_input_error([] { parse("sub:\n  inner: 3\n"); }, {"test.yaml:2", "sub.inner"});
  test::expect_input_error([] { parse("sub: 3\n"); }, {"sub", "map"});
  test::expect_input_error([] { parse_yaml_string("a: [1, 2\n", "broken.yaml"); }, {"broken.yaml", "syntax"});
  test::expect_input_error([] { load_yaml_file("/nonexistent/x.yaml"); }, {"/nonexistent/x.yaml", "not found"});
}

TEST(Config, DuplicateKeyIsRefusedNamingFileLineAndKey) {
  test::expect_input_error([] { parse_yaml_string("speed: 1\ncount: 2\nspeed: 3\n", "dup.yaml"); },
                           {"dup.yaml:3", "key 'speed'", "duplicate", "line 1"});
}

TEST(Config, DuplicateKeyInsideNestedMapsAndListsNamesItsPath) {
  test::expect_input_error([] { parse_yaml_string("sub:\n  inner: 1\n  inner: 2\n", "n.yaml"); },
                           {"n.yaml:3", "sub.inner", "duplicate"});
  test::expect_input_error([] { parse_yaml_string("l:\n  - {a: 1, a: 2}\n", "l.yaml"); },
                           {"l.yaml:2", "l[0].a", "duplicate"});
}

TEST(Config, TabInIndentationIsNamedAsATab) {
  test::expect_input_error([] { parse_yaml_string("a: 1\nb:\n\tc: 2\n", "tab.yaml"); },
                           {"tab.yaml:3", "tab is not allowed for indentation"});
  // A tab after the indentation is only white space.
  EXPECT_NO_THROW(parse_yaml_string("a:\t1\nb: [1,\t2]\n", "ok.yaml"));
}

TEST(Config, DirectoryGivenAsAFileIsNamed) {
  test::TempDir tmp;
  test::expect_input_error([&] { load_yaml_file(tmp.str()); }, {tmp.str(), "is a directory"});
}

TEST(Config, EmptyFileIsAnEmptyMap) {
  test::TempDir tmp;
  test::write_text(tmp.path() / "e.yaml", "");
  const YAML::Node n = load_yaml_file((tmp.path() / "e.yaml").string());
  EXPECT_TRUE(n.IsMap());
  EXPECT_EQ(n.size(), 0u);
}

TEST(Config, KeyFromSetIsNotNamedTwiceAsSet) {
  YAML::Node n = parse_yaml_string("", "--set");
  apply_overrides(n, {"speed=99"});
  ConfigReader r(n, "--set");
  Opts o;
  try {
    read_opts(r, o);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find("(or --set)"), std::string::npos) << e.what();
  }
}

TEST(Config, DocsRecordEveryKeyWithDefaultAndRange) {
  std::vector<KeyDoc> docs;
  ConfigReader r(YAML::Node(), "<defaults>", "", &docs);
  Opts o;
  read_opts(r, o);
  ASSERT_EQ(docs.size(), 6u);
  EXPECT_EQ(docs[0].key, "speed");
  EXPECT_EQ(docs[0].default_value, "10");
  EXPECT_EQ(docs[0].range, "[0, 50]");
  EXPECT_EQ(docs[1].type, "int");
  EXPECT_EQ(docs[5].key, "sub.inner");
  const std::string table = markdown_key_table(docs);
  EXPECT_NE(table.find("| `mode` | string | `a` | one of a\\|b | the mode |"), std::string::npos);
}

}  // namespace
}  // namespace mcvo

namespace mcvo {
namespace {

TEST(Config, KeyDocsToYamlNestsKeysAndKeepsTypes) {
  const std::vector<KeyDoc> docs = {{"a.b", "float", "1.5", "", ""},
                                    {"a.c", "string", "yes", "", ""},
                                    {"a.d.e", "int", "7", "", ""},
                                    {"f", "list of float", "[1, 2]", "", ""},
                                    {"g", "bool", "true", "", ""}};
  const YAML::Node n = key_docs_to_yaml(docs);
  EXPECT_EQ(n["a"]["b"].as<double>(), 1.5);
  EXPECT_TRUE(n["a"]["c"].IsScalar());
  EXPECT_EQ(n["a"]["c"].as<std::string>(), "yes");
  EXPECT_EQ(n["a"]["d"]["e"].as<int>(), 7);
  ASSERT_TRUE(n["f"].IsSequence());
  EXPECT_EQ(n["f"].size(), 2u);
  EXPECT_TRUE(n["g"].as<bool>());
  EXPECT_EQ(n.size(), 3u);
  EXPECT_EQ(n["a"].size(), 3u);
}

}  // namespace
}  // namespace mcvo

// Regressions found by fuzzing (tests/fuzz/regressions/fuzz_scenario-*): aliases that make the
// document a cycle overflowed the stack of every walk over it; aliases of aliases multiplied it.
namespace mcvo {
namespace {

TEST(Config, FuzzRegressionAliasCycleIsAnInputError) {
  test::expect_input_error([] { parse_yaml_string("a: &x [*x]\n", "cycle.yaml"); }, {"cycle.yaml:1", "a[0]", "cycle"});
  test::expect_input_error([] { parse_yaml_string("scene: &x {a: *x}\n", "cycle.yaml"); }, {"scene.a", "cycle"});
  YAML::Node root = parse_yaml_string("lighting: day\n", "s.yaml");
  test::expect_input_error([&] { apply_overrides(root, {"scene=&x [*x]"}); }, {"--set", "scene[0]", "cycle"});
  // An alias used twice without a cycle stays valid.
  EXPECT_NO_THROW(parse_yaml_string("a: &x [1, 2]\nb: *x\nc: [*x, *x]\n", "dag.yaml"));
}

// tests/fuzz/regressions/fuzz_sweep-map_as_key: a key that is a map or a list threw
// YAML::TypedBadConversion from ConfigReader::finish (sweep and scenario files, sensor.yaml).
TEST(Config, FuzzRegressionMapAsKeyIsAnInputError) {
  test::expect_input_error([] { parse_yaml_string("? [a]\n: 1\n", "k.yaml"); }, {"k.yaml:1", "plain names"});
  test::expect_input_error([] { parse_yaml_string("cameras: [2, {name: st, {a: 1}: [0, 1]}]\n", "k.yaml"); },
                           {"k.yaml:1", "cameras[1]", "plain names"});
  YAML::Node root = parse_yaml_string("lighting: day\n", "s.yaml");
  test::expect_input_error([&] { apply_overrides(root, {"scene={[1]: 2}"}); }, {"--set", "plain names"});
}

TEST(Config, FuzzRegressionAliasExpansionIsBounded) {
  std::string text = "scene:\n  l0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int i = 1; i < 9; ++i) {
    text += "  l" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) text += (k ? ", *a" : "*a") + std::to_string(i - 1);
    text += "]\n";
  }
  test::expect_input_error([&] { parse_yaml_string(text, "laughs.yaml"); }, {"laughs.yaml", "aliases expanded"});
}

}  // namespace
}  // namespace mcvo
