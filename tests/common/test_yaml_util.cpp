#include <gtest/gtest.h>

#include "common/yaml_util.hpp"

using namespace pinnpc;

namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(ConfigNode, ReadsTypedValues) {
  auto c = ConfigNode::from_string("a: 1.5\nb: 3\nc: true\nd: hello\ne: [1, 2, 3]\nf: {g: 2}\n", "x.yaml");
  EXPECT_DOUBLE_EQ(c.get_double("a"), 1.5);
  EXPECT_EQ(c.get_int("b"), 3);
  EXPECT_TRUE(c.get_bool("c"));
  EXPECT_EQ(c.get_string("d"), "hello");
  EXPECT_EQ(c.get_vec3("e"), Vec3(1, 2, 3));
  EXPECT_DOUBLE_EQ(c.child("f").get_double("g"), 2.0);
  EXPECT_DOUBLE_EQ(c.get_double("missing", 7.0), 7.0);
  EXPECT_NO_THROW(c.finish());
}

TEST(ConfigNode, ErrorsNameFileAndKey) {
  auto c = ConfigNode::from_string("a: abc\nf: {g: [1, 2]}\nq: 300\n", "s.yaml");
  EXPECT_EQ(error_of([&] { c.get_double("a"); }), "s.yaml: a: expected a number, got 'abc'");
  EXPECT_EQ(error_of([&] { c.get_double("zz"); }), "s.yaml: zz: required key is missing");
  EXPECT_EQ(error_of([&] { c.child("f").get_vec3("g"); }),
            "s.yaml: f.g: expected a list of 3 numbers, got a list of 2");
  EXPECT_EQ(error_of([&] { c.get_double_in("q", 0, 225); }), "s.yaml: q: expected a number in [0, 225], got 300");
}

TEST(ConfigNode, UnknownKeysRejected) {
  auto c = ConfigNode::from_string("a: 1\nbogus: 2\n", "s.yaml");
  c.get_double("a");
  EXPECT_EQ(error_of([&] { c.finish(); }), "s.yaml: bogus: unknown key");
}

TEST(ConfigNode, KeysInFileOrderMarkNothingRead) {
  auto c = ConfigNode::from_string("z: 1\na: {k: 2}\nm: [3]\n", "k.yaml");
  EXPECT_EQ(c.keys(), (std::vector<std::string>{"z", "a", "m"}));
  c.get_double("z");
  EXPECT_EQ(error_of([&] { c.finish(); }), "k.yaml: a: unknown key");
  auto d = ConfigNode::from_string("a: {k: 2}\nm: [3]\n", "k.yaml");
  EXPECT_TRUE(d.child("a").node("k").keys().empty());  // a scalar
  EXPECT_TRUE(d.node("m").keys().empty());             // a list
}

TEST(ConfigNode, DuplicateKeysRejectedAtEveryDepth) {
  EXPECT_EQ(error_of([] { ConfigNode::from_string("a: 1\nb: 2\na: 3\n", "x.yaml"); }),
            "x.yaml: a: expected each key once, got it twice (lines 1 and 3)");
  EXPECT_EQ(error_of([] { ConfigNode::from_string("f: {g: 1, h: 2, g: 3}\n", "x.yaml"); }),
            "x.yaml: f.g: expected each key once, got it twice (line 1)");
  EXPECT_EQ(error_of([] { ConfigNode::from_string("e:\n  - {t: 1}\n  - {t: 2,\n     t: 3}\n", "x.yaml"); }),
            "x.yaml: e[1].t: expected each key once, got it twice (lines 3 and 4)");
  // The same key in different mappings, and equal values under different keys, are fine.
  EXPECT_NO_THROW(ConfigNode::from_string("a: {k: 1}\nb: {k: 1}\nc: [{k: 1}, {k: 2}]\n", "x.yaml"));
}

TEST(InputErrorText, ControlBytesAreEscapedAndUtf8Kept) {
  EXPECT_EQ(printable("a\x1b[31mb"), "a\\x1b[31mb");
  EXPECT_EQ(printable("bell\x07 tab\t del\x7f"), "bell\\x07 tab\\x09 del\\x7f");
  EXPECT_EQ(printable("two\nlines\r"), "two lines ");
  EXPECT_EQ(printable("≥ 0 kg, θ, …"), "≥ 0 kg, θ, …");      // printable UTF-8 passes
  EXPECT_EQ(printable("\xc2\x9b" "2J"), "\\xc2\\x9b2J");       // C1 CSI (U+009B) escaped
  EXPECT_EQ(printable("bad \xff\xfe end \xe2\x89"), "bad \\xff\\xfe end \\xe2\\x89");  // not UTF-8
  EXPECT_EQ(printable("\xc0\xaf"), "\\xc0\\xaf");              // overlong '/'
  // Every InputError goes through it, file and field included.
  EXPECT_STREQ(InputError("f\x1b.yaml", "k\x1b", "got '\x1b'").what(), "f\\x1b.yaml: k\\x1b: got '\\x1b'");
}

// Issue 25: the one loader refuses cycles, alias blow-ups, a second document and complex keys.
TEST(ConfigNodeLoader, RefusesASelfReferencingAlias) {
  EXPECT_EQ(error_of([] { ConfigNode::from_string("a: 1\nx: &a [*a]\n", "c.yaml"); }),
            "c.yaml: line 2: expected an alias to a node defined before it, got an alias inside the node it names (a cycle)");
  EXPECT_NE(error_of([] { ConfigNode::from_string("m: &m {k: {j: *m}}\n", "c.yaml"); }).find("(a cycle)"), std::string::npos);
}

TEST(ConfigNodeLoader, RefusesAnAliasBlowUpAndKeepsOrdinaryAliases) {
  std::string text = "a: &a [x, x, x, x, x, x, x, x, x, x]\n";  // 10^6 nodes expanded from 6 lines
  for (char k = 'b'; k <= 'f'; ++k) {
    text += std::string(1, k) + ": &" + k + " [";
    for (int i = 0; i < 10; ++i) text += std::string(i ? ", *" : "*") + char(k - 1);
    text += "]\n";
  }
  EXPECT_NE(error_of([&] { ConfigNode::from_string(text, "l.yaml"); }).find("expected at most 100000 YAML nodes"),
            std::string::npos);
  const auto c = ConfigNode::from_string("base: &b {x: 1.5}\nuse: *b\n", "ok.yaml");
  EXPECT_DOUBLE_EQ(c.child("use").get_double("x"), 1.5);
}

TEST(ConfigNodeLoader, RefusesASecondDocumentAndComplexKeys) {
  EXPECT_EQ(error_of([] { ConfigNode::from_string("a: 1\n---\na: 2\n", "d.yaml"); }),
            "d.yaml: line 2: expected one YAML document, got a second one (after '---')");
  EXPECT_EQ(error_of([] { ConfigNode::from_string("a: 1\n? [x, y]\n: 2\n", "k.yaml"); }),
            "k.yaml: line 2: expected a scalar key, got a list");
  EXPECT_EQ(error_of([] { ConfigNode::from_string("m: {~: 1}\n", "k.yaml"); }), "k.yaml: m (line 1): expected a scalar key, got nothing");
  EXPECT_NO_THROW(ConfigNode::from_string("", "empty.yaml"));
}

TEST(ConfigNodeLoader, RefusesNonFiniteNumbersNamingTheElement) {
  const auto c = ConfigNode::from_string("v: [0, .nan, 1]\nd: .inf\n", "n.yaml");
  EXPECT_EQ(error_of([&] { c.get_vec3("v"); }), "n.yaml: v[1]: expected a finite number, got '.nan'");
  EXPECT_EQ(error_of([&] { c.get_double("d"); }), "n.yaml: d: expected a finite number, got '.inf'");
}

TEST(FormatValue, PrintsTheShortestTextThatReadsBackTheSameDouble) {
  EXPECT_EQ(format_value(225.0001), "225.0001");
  EXPECT_EQ(format_value(225.0), "225");
  EXPECT_EQ(format_value(0.1), "0.1");
  EXPECT_EQ(format_value(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(format_value(std::nan("")), "nan");
  EXPECT_EQ(format_value(-INFINITY), "-inf");
  const auto c = ConfigNode::from_string("m: 225.0001\n", "r.yaml");
  EXPECT_EQ(error_of([&] { c.get_double_in("m", 0.0, 225.0); }), "r.yaml: m: expected a number in [0, 225], got 225.0001");
}
