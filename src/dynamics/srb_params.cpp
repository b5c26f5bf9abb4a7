#include "dynamics/srb_params.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>

#include "common/error.hpp"

namespace pinnpc::dynamics {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

std::string mat(const Mat3& m) {
  std::ostringstream s;
  s.precision(9);
  s << "[";
  for (int r = 0; r < 3; ++r) {
    s << (r ? "; " : "");
    for (int c = 0; c < 3; ++c) s << (c ? ", " : "") << m(r, c);
  }
  s << "]";
  return s.str();
}

}  // namespace

void SrbParams::validate(const std::string& source) const {
  if (!std::isfinite(mass) || mass <= 0.0)
    throw InputError(source, "mass", "expected a finite mass > 0 kg, got " + num(mass));
  if (!inertia_B.allFinite())
    throw InputError(source, "inertia_B", "expected finite entries, got " + mat(inertia_B));
  const double scale = inertia_B.cwiseAbs().maxCoeff();
  if ((inertia_B - inertia_B.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
    throw InputError(source, "inertia_B", "expected a symmetric matrix, got " + mat(inertia_B));
  const Vec3 moments = Eigen::SelfAdjointEigenSolver<Mat3>(inertia_B, Eigen::EigenvaluesOnly).eigenvalues();
  if (!(moments.minCoeff() > 0.0))
    throw InputError(source, "inertia_B",
                     "expected a positive definite matrix, got smallest principal moment " +
                         num(moments.minCoeff()) + " kg·m²");
  // Principal moments of a rigid body satisfy I_a ≤ I_b + I_c (the largest is the one to check).
  if (moments(2) > (moments(0) + moments(1)) * (1.0 + 1e-9))
    throw InputError(source, "inertia_B",
                     "expected principal moments satisfying the triangle inequality, got " +
                         num(moments(0)) + ", " + num(moments(1)) + ", " + num(moments(2)) + " kg·m²");
  if (!com_B.allFinite())
    throw InputError(source, "com_B", "expected finite entries, got a non-finite offset");
  if (!std::isfinite(gravity) || gravity < 0.0)
    throw InputError(source, "gravity", "expected a finite value >= 0 m/s², got " + num(gravity));
}

SrbParams srb_params_from_robot(const RobotDescription& robot) {
  SrbParams p;
  p.mass = robot.mass_total;
  p.inertia_B = robot.inertia_B;
  p.com_B = robot.com_B;
  p.validate(robot.model_file.empty() ? "RobotDescription" : robot.model_file);
  return p;
}

}  // namespace pinnpc::dynamics
