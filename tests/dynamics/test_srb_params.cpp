#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/error.hpp"
#include "dynamics/srb_model.hpp"
#include "dynamics/srb_params.hpp"

using namespace pinnpc;
using namespace pinnpc::dynamics;

namespace {

// The message of the InputError `fn` throws, or "" if it does not throw one.
template <class Fn>
std::string error_of(Fn fn) {
  try {
    fn();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    return e.what();
  }
  return "";
}

TEST(SrbParams, DefaultsAreValidAndMatchThePaperModel) {
  const SrbParams p;
  EXPECT_NO_THROW(p.validate());
  EXPECT_FALSE(p.gyroscopic);
  EXPECT_EQ(p.com_B, Vec3::Zero());
  EXPECT_DOUBLE_EQ(p.gravity, 9.81);
}

TEST(SrbParams, BadFieldsNameFileFieldAndValue) {
  SrbParams p;
  p.mass = -2.0;
  EXPECT_EQ(error_of([&] { p.validate("robot.yaml"); }), "robot.yaml: mass: expected a finite mass > 0 kg, got -2");
  p = SrbParams{};
  p.mass = std::nan("");
  EXPECT_NE(error_of([&] { p.validate(); }).find("SrbParams: mass: expected"), std::string::npos);

  p = SrbParams{};
  p.inertia_B(0, 1) = 0.5;  // not symmetric
  EXPECT_NE(error_of([&] { p.validate("m.xml"); }).find("m.xml: inertia_B: expected a symmetric matrix, got ["),
            std::string::npos);
  p = SrbParams{};
  p.inertia_B(0, 0) = -1.0;
  EXPECT_NE(error_of([&] { p.validate(); }).find("inertia_B: expected a positive definite matrix"), std::string::npos);
  p = SrbParams{};
  p.inertia_B = Vec3(0.5, 0.5, 3.0).asDiagonal();  // 3 > 0.5 + 0.5
  EXPECT_NE(error_of([&] { p.validate(); }).find("inertia_B: expected principal moments satisfying the triangle"),
            std::string::npos);
  p = SrbParams{};
  p.com_B.x() = INFINITY;
  EXPECT_NE(error_of([&] { p.validate(); }).find("com_B: expected finite"), std::string::npos);
  p = SrbParams{};
  p.gravity = -9.81;
  EXPECT_NE(error_of([&] { p.validate(); }).find("gravity: expected a finite value >= 0 m/s², got -9.81"),
            std::string::npos);
}

TEST(SrbParams, ModelConstructorValidates) {
  SrbParams p;
  p.mass = 0.0;
  EXPECT_NE(error_of([&] { SrbModel m(p, "cfg.yaml"); }).find("cfg.yaml: mass:"), std::string::npos);
}

TEST(SrbParams, FromRobotDescription) {
  RobotDescription d;
  d.model_file = "models/kirin/kirin.xml";
  d.mass_total = 51.5;
  d.inertia_B << 1.2, 0.01, -0.02,
                 0.01, 2.6, 0.03,
                 -0.02, 0.03, 3.1;
  d.com_B = Vec3(0.01, 0.0, -0.04);
  const SrbParams p = srb_params_from_robot(d);
  EXPECT_EQ(p.mass, 51.5);
  EXPECT_EQ(p.inertia_B, d.inertia_B);
  EXPECT_EQ(p.com_B, d.com_B);
  EXPECT_FALSE(p.gyroscopic);
  d.mass_total = 0.0;
  EXPECT_EQ(error_of([&] { srb_params_from_robot(d); }),
            "models/kirin/kirin.xml: mass: expected a finite mass > 0 kg, got 0");
}

}  // namespace
