#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "pinn/h5.hpp"

using namespace pinnpc;

namespace {
std::string tmp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("pinnpc_test_" + name + "_" + std::to_string(::getpid()))).string();
}
}  // namespace

TEST(H5, RoundTripsDatasetsAndAttributes) {
  const std::string path = tmp_path("h5.h5");
  {
    auto f = h5::File::create(path);
    auto g = f.create_group("instance_000");
    const std::vector<double> m = {1, 2, 3, 4, 5, 6};
    g.write_matrix("x", m.data(), 2, 3);
    g.set_dataset_attr("x", "units", "m");
    g.write_vector("t", {0.0, 0.01});
    g.write_int_vector("flags", {1, 0, -3});
    g.set_attr("mass", 42.5);
    g.set_attr("seed", std::int64_t{7});
    g.set_attr("name", std::string("kirin"));
    g.set_attr("offset", std::vector<double>{0.1, -0.2, 0.0});
    f.close();
  }
  auto f = h5::File::open(path);
  EXPECT_EQ(f.children(), std::vector<std::string>{"instance_000"});
  auto g = f.open_group("instance_000");
  std::size_t r = 0, c = 0;
  EXPECT_EQ(g.read_matrix("x", r, c), (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(r, 2u);
  EXPECT_EQ(c, 3u);
  EXPECT_EQ(g.dataset_attr_string("x", "units"), "m");
  EXPECT_EQ(g.read_vector("t"), (std::vector<double>{0.0, 0.01}));
  EXPECT_EQ(g.read_int_vector("flags"), (std::vector<std::int64_t>{1, 0, -3}));
  EXPECT_DOUBLE_EQ(g.attr_double("mass"), 42.5);
  EXPECT_EQ(g.attr_int("seed"), 7);
  EXPECT_EQ(g.attr_string("name"), "kirin");
  EXPECT_EQ(g.attr_doubles("offset"), (std::vector<double>{0.1, -0.2, 0.0}));
  std::filesystem::remove(path);
}

TEST(H5, ErrorsNameTheFileAndObject) {
  const std::string path = tmp_path("h5err.h5");
  {
    auto f = h5::File::create(path);
    f.create_group("a");
    f.close();
  }
  auto f = h5::File::open(path);
  try {
    f.open_group("a").read_vector("x");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": /a/x: expected a dataset, got nothing");
  }
  try {
    f.attr_double("version");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": /: expected attribute 'version', got nothing");
  }
  std::filesystem::remove(path);
  const std::string text = tmp_path("not.h5");
  std::ofstream(text) << "hello";
  EXPECT_THROW(h5::File::open(text), InputError);
  EXPECT_THROW(h5::File::open(text + ".missing"), InputError);
  std::filesystem::remove(text);
}
