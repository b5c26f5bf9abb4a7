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
