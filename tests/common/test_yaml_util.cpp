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
